// Invariants of the undamped, frictionless system: total energy (kinetic +
// stored contact energy) is conserved by the symplectic integrator, so its
// drift over many steps is a check of the contact forces being conservative
// (node-to-segment included) and of the step being stable.
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace sg {
namespace {

std::vector<geom::Contour> test_shapes(double d) {
  const double s = d / 2;
  geom::Contour l{{-s, -s}, {s, -s}, {s, 0}, {0, 0}, {0, s}, {-s, s}};  // non-convex
  geom::Contour tri{{-s, -0.8 * s}, {s, -0.8 * s}, {0, s}};
  geom::Contour hex;
  for (int k = 0; k < 6; ++k) hex.emplace_back(s * std::cos(k * std::numbers::pi / 3), s * std::sin(k * std::numbers::pi / 3));
  geom::Contour arrow{{-s, -s}, {s, 0}, {-s, s}, {-0.3 * s, 0}};  // re-entrant notch
  return {l, tri, hex, arrow, test::square(0.9 * d)};
}

// 100 grains in a closed box, shaken by random initial velocities.
World shaking_box(std::uint64_t seed) {
  const ContactParams p{1e9, 1e9, 0.0, 0.0};
  World w = test::make_world(p, {0, 0}, 0.8);
  const double d = 0.04, pitch = 1.25 * d * std::sqrt(2.0);
  const int n = 10;
  test::add_box(w, n * pitch, n * pitch);
  std::vector<int> shapes;
  for (const geom::Contour& c : test_shapes(d)) shapes.push_back(w.add_polygon_shape("s", c));
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < n * n; ++i) {
    const int b = w.add_body(shapes[i % shapes.size()], 0, {(i % n + 0.5) * pitch, (i / n + 0.5) * pitch},
                             2 * std::numbers::pi * u());
    w.bodies().v[b] = {2 * u() - 1, 2 * u() - 1};  // [m/s]
    w.bodies().omega[b] = 20 * (2 * u() - 1);      // [rad/s]
  }
  w.initialise();
  return w;
}

TEST(EnergyConservation, UndampedFrictionlessBoxDriftsLessThanPointOnePercent) {
  World w = shaking_box(7);
  w.step();
  const double e0 = w.energy().total();
  double worst = 0;
  int contacts_seen = 0;
  for (int i = 1; i < 100000; ++i) {
    w.step();
    contacts_seen = std::max(contacts_seen, w.stats().contact_points);
    if (i % 1000 == 0) worst = std::max(worst, std::abs(w.energy().total() - e0) / e0);
  }
  const double drift = std::abs(w.energy().total() - e0) / e0;
  EXPECT_GT(contacts_seen, 10);  // the grains really collide
  EXPECT_LT(drift, 1e-3);
  EXPECT_LT(worst, 1e-3);
  EXPECT_DOUBLE_EQ(w.energy().damping, 0.0);
  EXPECT_DOUBLE_EQ(w.energy().friction, 0.0);
  RecordProperty("energy_drift", std::to_string(drift));
}

TEST(Momentum, PairForcesAreEqualAndOppositeWithoutWalls) {
  // Without walls and gravity, linear and angular momentum are conserved
  // exactly up to round-off (forces act at one point on both bodies).
  const ContactParams p{1e9, 1e9, 0.5, 0.3};
  World w = test::make_world(p, {0, 0});
  const double d = 0.04;
  const std::vector<geom::Contour> shapes = test_shapes(d);
  const int a = w.add_polygon_shape("l", shapes[0]), b = w.add_polygon_shape("arrow", shapes[3]);
  w.add_body(a, 0, {0, 0}, 0.3);
  w.add_body(b, 0, {0.045, 0.01}, 2.0);
  w.bodies().v[0] = {0.5, 0.1};
  w.bodies().v[1] = {-0.5, 0};
  w.bodies().omega[1] = 3;
  auto momentum = [&](Vec2& P, double& L) {
    P = Vec2(0, 0);
    L = 0;
    const Bodies& bd = w.bodies();
    for (std::size_t i = 0; i < bd.size(); ++i) {
      P += bd.mass[i] * bd.v[i];
      L += bd.inertia[i] * bd.omega[i] + bd.mass[i] * (bd.x[i].x() * bd.v[i].y() - bd.x[i].y() * bd.v[i].x());
    }
  };
  w.initialise();
  Vec2 P0;
  double L0;
  momentum(P0, L0);
  int touched = 0;
  for (int i = 0; i < 20000; ++i) {
    w.step();
    touched += w.stats().contact_points > 0;
  }
  Vec2 P1;
  double L1;
  momentum(P1, L1);
  EXPECT_GT(touched, 0);
  EXPECT_NEAR((P1 - P0).norm(), 0, 1e-12 * P0.norm() + 1e-14);
  // Angular momentum about the origin is conserved only for central pair
  // forces acting at a common point; leapfrog's x_{n+1} uses v_{n+1/2}, so
  // L is compared at the same half-step convention up to O(dt) round-off.
  EXPECT_NEAR(L1, L0, 1e-9 * (std::abs(L0) + 1e-3));
}

}  // namespace
}  // namespace sg
