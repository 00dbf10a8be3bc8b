// The linear stability ratio of the step (core/step_stability.hpp): its
// value for one disk on a wall, and that it marks where leapfrog with
// lagged dashpots turns unstable.
#include "support/scenes.hpp"

#include "core/step_stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace sg {
namespace {

constexpr double kR = 0.01;  // [m]

// A disk resting on the base wall at its static overlap (gravity on).
World disk_on_wall(double mu) {
  World w = test::make_world(ContactParams{1e9, 1e9, mu, 0.7}, {0, -9.81});
  test::add_base(w);
  const int s = w.add_disk_shape(kR);
  const double m = 2650 * M_PI * kR * kR, K = 1e9 * 0.0025;  // kg/m, N/m per m (L = node spacing)
  w.add_body(s, 0, Vec2(0, kR - m * 9.81 / K), 0);
  w.initialise();
  w.step();
  return w;
}

// lambda = dt^2/4 K/m + dt/2 c/m with c = 2 zeta sqrt(m K): the exact
// stability bound of the one-degree-of-freedom oscillator.
TEST(StepStability, DiskOnFrictionlessWallIsTheOscillatorBound) {
  World w = disk_on_wall(0.0);
  const double m = w.bodies().mass[0], K = 1e9 * 0.0025, dt = w.dt();
  const double expected = dt * dt / 4 * K / m + dt / 2 * 2 * 0.7 * std::sqrt(m * K) / m;
  const StepStability s = step_stability(w);
  EXPECT_NEAR(s.ratio / expected, 1.0, 1e-9);
  EXPECT_EQ(s.body, 0);
}

// With friction the tangential spring and dashpot act at the lever arm r of
// the contact point (r = R less half the overlap; I = m R^2 / 2): the
// slip-and-roll mode, 1/m + r^2/I = (1 + 2 r^2/R^2)/m, about 3/m.
TEST(StepStability, StickingDiskAddsTheRollingMode) {
  World w = disk_on_wall(0.5);
  const double m = w.bodies().mass[0], K = 1e9 * 0.0025, dt = w.dt();
  const double coef = dt * dt / 4 * K + dt / 2 * 2 * 0.7 * std::sqrt(m * K);
  double r = 0;
  for (const PairState& p : w.pairs())
    for (const ContactPoint& c : p.points) r = (c.point - w.bodies().x[0]).norm();
  ASSERT_GT(r, 0.99 * kR);
  EXPECT_NEAR(step_stability(w).ratio / (coef / m * (1 + 2 * r * r / (kR * kR))), 1.0, 1e-9);
}

// Above 1 the step is unstable: a small push grows; below 1 it dies out.
// The dashpot is raised after the step was fixed (set_contact keeps dt).
double growth(double target_ratio) {
  World w = disk_on_wall(0.0);
  const double m = w.bodies().mass[0], K = 1e9 * 0.0025, dt = w.dt();
  const double a = dt * dt / 4 * K / m, b = dt * std::sqrt(K / m);  // lambda = a + zeta b
  w.set_contact(0, 0, ContactParams{1e9, 1e9, 0.0, (target_ratio - a) / b});
  EXPECT_NEAR(step_stability(w).ratio, target_ratio, 1e-9);
  const double v0 = 1e-6;  // [m/s], far below opening the contact
  w.bodies().v[0] = Vec2(0, -v0);
  double vmax = 0;
  for (int i = 0; i < 400; ++i) {
    w.step();
    if (i >= 300) vmax = std::max(vmax, std::abs(w.bodies().v[0].y()));
  }
  std::printf("[stability] ratio %.2f: max |v| over steps 300-400 / push %.3g\n", target_ratio, vmax / v0);
  return vmax / v0;
}

TEST(StepStability, RatioOneSeparatesDecayFromGrowth) {
  EXPECT_LT(growth(0.95), 1e-2);
  EXPECT_GT(growth(1.05), 1e3);
}

}  // namespace
}  // namespace sg
