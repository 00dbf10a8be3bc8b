// Two-body contact against analytic results (issue 2 acceptance):
// resting penetration, restitution of a damped head-on impact, and Coulomb
// friction on an incline.
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sg {
namespace {
using test::add_base;
using test::make_world;

constexpr double g = 9.81;

TEST(RestingContact, DiskOnWallPenetrationIsWeightOverStiffness) {
  const ContactParams p{1e9, 1e9, 0.5, 0.7};
  World w = make_world(p, {0, -g});
  add_base(w);
  const double r = 0.02;
  const int disk = w.add_disk_shape(r);
  w.add_body(disk, 0, {0, r + 1e-3}, 0);
  test::run_for(w, 1.0);
  const double m = w.bodies().mass[0];
  // Disk contacts are Hookean with stiffness k_n * disk_contact_length
  // (default: the node spacing, one node's share of a contour).
  const double expected = m * g / (p.kn * w.settings().disk_contact_length);
  const double depth = r - w.bodies().x[0].y();
  EXPECT_NEAR(depth, expected, 0.02 * expected);
  EXPECT_LT(w.bodies().v[0].norm(), 1e-6);
}

TEST(RestingContact, SquareFlatOnWallPenetrationIsWeightOverStiffnessTimesLength) {
  const ContactParams p{1e9, 1e9, 0.5, 0.7};
  for (double h : {0.0025, 0.004, 0.007}) {  // result must not depend on node spacing
    World w = make_world(p, {0, -g}, 0.8, h);
    add_base(w);
    const double a = 0.04;
    const int sq = w.add_polygon_shape("square", test::square(a));
    w.add_body(sq, 0, {0, a / 2 + 1e-4}, 0);
    test::run_for(w, 1.0);
    const double m = w.bodies().mass[0];
    const double expected = m * g / (p.kn * a);
    double lowest = INFINITY;
    for (int k = 0; k < w.node_count(0); ++k) lowest = std::min(lowest, w.nodes(0)[k].y());
    EXPECT_NEAR(-lowest, expected, 0.02 * expected) << "node spacing " << h;
    EXPECT_NEAR(w.bodies().theta[0], 0.0, 1e-9);
  }
}

double restitution(double zeta) {
  const ContactParams p{1e9, 1e9, 0.0, zeta};
  // A small step fraction: the test is about the contact law, not the step.
  World w = make_world(p, {0, 0}, 0.01);
  const double r = 0.02, v0 = 0.5;
  const int disk = w.add_disk_shape(r);
  w.add_body(disk, 0, {-r - 1e-4, 0}, 0);
  w.add_body(disk, 0, {r + 1e-4, 0}, 0);
  w.bodies().v[0] = {v0, 0};
  w.bodies().v[1] = {-v0, 0};
  w.initialise();
  bool touched = false;
  for (int i = 0; i < 2000000; ++i) {
    w.step();
    if (w.stats().contact_points > 0) touched = true;
    else if (touched) break;
  }
  EXPECT_TRUE(touched);
  return (w.bodies().v[1].x() - w.bodies().v[0].x()) / (2 * v0);
}

TEST(Restitution, HeadOnDiskImpactMatchesDampingRatio) {
  for (double zeta : {0.05, 0.2, 0.4, 0.7}) {
    const double expected = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(restitution(zeta), expected, 0.02 * expected) << "zeta " << zeta;
  }
}

// Gravity tilted by alpha is the same as a wall inclined by alpha.
World block_on_incline(double alpha, double mu) {
  const ContactParams p{1e9, 1e9, mu, 0.7};
  World w = make_world(p, {g * std::sin(alpha), -g * std::cos(alpha)});
  add_base(w, 5.0);
  const double a = 0.04;
  const int sq = w.add_polygon_shape("square", test::square(a));
  const double m = 2650 * a * a;
  w.add_body(sq, 0, {0, a / 2 - m * g * std::cos(alpha) / (1e9 * a)}, 0);  // resting depth
  w.initialise();
  return w;
}

TEST(Friction, BlockSticksBelowFrictionAngle) {
  const double mu = 0.5;
  for (double alpha_deg : {10.0, 20.0, 25.0}) {
    World w = block_on_incline(alpha_deg * std::numbers::pi / 180, mu);
    while (w.time() < 0.2) w.step();
    const double x0 = w.bodies().x[0].x();
    while (w.time() < 1.2) w.step();
    // Only the elastic creep of the tangential spring may remain (< 1 um).
    EXPECT_LT(std::abs(w.bodies().x[0].x() - x0), 1e-6) << alpha_deg << " deg";
    EXPECT_LT(w.bodies().v[0].norm(), 1e-5) << alpha_deg << " deg";
  }
}

TEST(Friction, BlockSlidesAboveFrictionAngleWithCoulombAcceleration) {
  const double mu = 0.5;
  for (double alpha_deg : {30.0, 35.0, 45.0}) {
    const double alpha = alpha_deg * std::numbers::pi / 180;
    World w = block_on_incline(alpha, mu);
    while (w.time() < 0.1) w.step();
    const double t0 = w.time(), v0 = w.bodies().v[0].x();
    while (w.time() < 0.6) w.step();
    const double acc = (w.bodies().v[0].x() - v0) / (w.time() - t0);
    const double expected = g * (std::sin(alpha) - mu * std::cos(alpha));
    EXPECT_NEAR(acc, expected, 0.01 * expected) << alpha_deg << " deg";
  }
}

}  // namespace
}  // namespace sg
