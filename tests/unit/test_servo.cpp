// Servo walls (core/servo.hpp): the gain law on the single-spring system it
// is derived for, and a stress-controlled lid on a column of disks in a World.
#include "core/servo.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace sg {
namespace {

// A wall pressing a fixed linear spring F = K x (no inertia): the discrete
// map of the law is e_{n+1} = (1 - alpha) e_n exactly (servo.hpp).
TEST(Servo, ErrorShrinksByOneMinusAlphaPerStepOnASpring) {
  const double K = 2.5e6, L = 0.4, dt = 1e-4, target = 2e4;  // [Pa], [m], [s], [Pa]
  for (double alpha : {0.25, 0.5, 1.0}) {
    double x = 0;  // [m] spring compression
    double e_prev = target;
    for (int n = 0; n < 20; ++n) {
      const double sigma = K * x / L;
      const double e = target - sigma;
      if (n > 0) EXPECT_NEAR(e, (1 - alpha) * e_prev, 1e-9 * target) << "alpha " << alpha << " step " << n;
      e_prev = e;
      double vi = 0;
      x += dt * servo_speed(sigma, target, L, {K, 0}, dt, {alpha, 1e9, 0}, vi);
    }
  }
  // The cap: no contact stiffness (K = 0) closes at the cap, an excess opens at it.
  double vi = 0;
  EXPECT_DOUBLE_EQ(servo_speed(0, 1e3, L, {0, 0}, dt, {0.5, 0.01, 10}, vi), 0.01);
  EXPECT_DOUBLE_EQ(servo_speed(5e3, 1e3, L, {0, 0}, dt, {0.5, 0.01, 10}, vi), -0.01);
  EXPECT_DOUBLE_EQ(servo_speed(0, 1e9, L, {K, 0}, dt, {0.5, 0.02, 10}, vi), 0.02);
  EXPECT_LE(vi, 0.02);  // the integral part is clamped to the cap
  // The cap bounds the approach to the grains, not the speed of a wall that follows
  // them: grains receding at 5 cm/s, the wall closes at 5 + 2 cm/s.
  vi = 0;
  EXPECT_DOUBLE_EQ(servo_speed(0, 1e9, L, {K, 0, 0.05, 0.05}, dt, {0.5, 0.02, 0}, vi), 0.07);
}

// The response of a spring and dashpot in parallel to the wall, whose far end
// (the grain) moves away from the wall at u: F_{n+1} - F_n = K dt w_n +
// C (w_n - w_{n-1}), w = v - u (servo.hpp). `follow`: the servo knows u
// (wall_response's u and v_hold); otherwise it sees a grain held still.
WallResponse spring_dashpot(double K, double C, double dt, double u, double v_prev, bool follow) {
  const double u_seen = follow ? u : 0;
  return {K, C, u_seen, (K * dt * u_seen + C * (u_seen + v_prev - u)) / (K * dt + C)};
}

// A contact with damping on a grain held still: F_{n+1} = K x_{n+1} + C v_n.
// With the dashpot's memory (v_hold) the error shrinks by exactly (1 - alpha)
// per step whatever C / (K dt) is; without v_hold, with C in the gain only
// (the earlier law), it decays as the roots of z^2 - (1 - alpha) z - b;
// leaving C out altogether (a gain from the stiffness alone) chatters and
// grows when C / (K dt) is that of a damped disk contact at the default step.
TEST(Servo, DashpotInTheLawKeepsASpringDashpotStable) {
  const double K = 2.5e6, m = 3.33, zeta = 0.7, L = 0.04, target = 2e4;  // [Pa], [kg/m], [-], [m], [Pa]
  const double C = 2 * zeta * std::sqrt(m * K);                          // [Pa s]
  const double dt = 0.3 / std::sqrt(K / m);                              // [s] omega dt = 0.3
  enum class Law { full, gain_only, stiffness_only };
  auto run = [&](Law law, int steps, double ratio, bool check_map = false) {
    double x = 0, v = 0, vi = 0, worst_late = 0, e_prev = target;
    for (int n = 0; n < steps; ++n) {
      const double sigma = (K * x + C * v) / L;
      const double e = target - sigma;
      if (check_map && n > 0 && n < 30) EXPECT_NEAR(e, 0.5 * e_prev, 1e-9 * target) << "step " << n;
      e_prev = e;
      if (n >= steps - 10) worst_late = std::max(worst_late, std::abs(e) / target);
      const WallResponse seen = law == Law::full ? spring_dashpot(K, C, dt, 0, v, false)
                                : law == Law::gain_only ? WallResponse{K, C} : WallResponse{K, 0};
      v = servo_speed(sigma, target, L, seen, dt, {0.5, 1e9, ratio}, vi);
      x += v * dt;
    }
    return worst_late;
  };
  const double full = run(Law::full, 200, 0, true), gain_only = run(Law::gain_only, 200, 0);
  const double stiffness_only = run(Law::stiffness_only, 200, 0);
  std::cout << "spring-dashpot, C/(K dt) = " << C / (K * dt) << ": error after 200 steps " << full
            << " (law), " << gain_only << " (C in the gain only), " << stiffness_only << " (K only)\n";
  EXPECT_LT(full, 1e-12);
  EXPECT_LT(gain_only, 1e-4);       // from 1 at the start
  EXPECT_GT(stiffness_only, 1.0);   // diverged: the chatter the dashpot term removes
  EXPECT_LT(run(Law::full, 4000, 10), 1e-6);  // the PI law converges as well
}

// Following a receding grain (u = 4 mm/s, the side wall of a dilating biaxial
// sample, the biaxial's K, C, L, dt). Followed (the servo knows u): no lag at
// all, even proportional. Not followed (the servo takes the grain for still,
// as it does the drift of a whole sample, servo.hpp; it sees the dashpot's
// speed v - u): v_hold = C (v - u) / (K dt + C) is 0 at the steady v = u, and
// the proportional law lags by e = u / g, g = alpha L / (K dt + C)
// (analytic); the integral part removes that lag.
TEST(Servo, FollowingTheGrainsRemovesTheLagBehindAMovingSample) {
  const double K = 2e7, C = 2.8e4, L = 0.33, dt = 1.28e-4, target = 1e4, u = 4e-3;
  auto lag = [&](bool follow, double ratio) {
    double x = C * u / K, v = 0, vi = 0, e = 0;  // start: the dashpot force of the moving end
    for (int n = 0; n < 20000; ++n) {
      const double sigma = (K * x + C * (v - u)) / L;
      e = (target - sigma) / target;
      v = servo_speed(sigma, target, L, spring_dashpot(K, C, dt, u, v, follow), dt, {0.5, 1.0, ratio}, vi);
      x += (v - u) * dt;
    }
    return e;
  };
  const double followed = lag(true, 0), p_only = lag(false, 0), pi = lag(false, 10);
  const double analytic = u * (K * dt + C) / (0.5 * L) / target;  // sigma below target
  std::cout << "receding spring: followed " << followed << ", not followed: P lag " << p_only << " (analytic "
            << analytic << "), PI " << pi << "\n";
  EXPECT_LT(std::abs(followed), 1e-9);
  EXPECT_NEAR(p_only, analytic, 1e-3 * std::abs(analytic));
  EXPECT_LT(std::abs(pi), 1e-6);
}

// Five disks stacked on a base, no gravity; a lid in servo at 20 kPa comes
// down at the cap, meets the column and holds the stress. The column is a
// chain of springs with masses: the steady state is F = sigma L on every
// contact, so each overlap is F / (k_n l) (analytic, l = disk contact length).
// Proportional (ratio 0): no overshoot at all. PI (the default ratio 10): the
// integral part, built up while the column compresses, overshoots by a few
// per cent once and decays.
struct ColumnRun {
  double first_touch = -1, peak = 0, mean = 0, worst = 0, overlap_lid = 0;
  std::vector<double> overlaps;
};

ColumnRun press_column(double integral_ratio) {
  const double r = 0.02, L = 0.04, target = 2e4;  // [m], [m] lid length, [Pa]
  World w = test::make_world({1e9, 1e9, 0.0, 0.7}, {0, 0});
  const int disk = w.add_disk_shape(r);
  w.add_wall({"base", {0.5, 0}, {-0.5, 0}, {0, 1}, {0, 0}, 0, {0, 0}});
  for (int k = 0; k < 5; ++k) w.add_body(disk, 0, {0, r + 2 * r * k}, 0);
  Wall lid{"lid", {-0.5, 0.201}, {0.5, 0.201}, {0, -1}, {0, 0}, 0, {0, 0}};
  lid.servo = {true, target, L, 0.5, 0.02, integral_ratio};
  const int top = w.add_wall(lid);
  w.initialise();
  ColumnRun c;
  double sum = 0;
  int held = 0;
  while (w.time() < 0.4) {
    w.step();
    const double sigma = wall_normal_stress(w.walls()[top]);
    if (c.first_touch < 0 && sigma > 0) c.first_touch = w.time();
    if (c.first_touch < 0) continue;
    c.peak = std::max(c.peak, sigma / target);
    if (w.time() > 0.25) {  // the hold: after the column has settled (1.9 mm of overlaps at the cap: 0.1 s)
      sum += sigma;
      ++held;
      c.worst = std::max(c.worst, std::abs(sigma - target) / target);
    }
  }
  c.mean = sum / held / target - 1;
  c.overlap_lid = r - (w.walls()[top].a.y() - w.bodies().x[4].y());
  for (int k = 0; k < 4; ++k) c.overlaps.push_back(2 * r - (w.bodies().x[k + 1].y() - w.bodies().x[k].y()));
  return c;
}

TEST(Servo, LidOnAColumnOfDisksConvergesAndHoldsTheStress) {
  const double overlap = 2e4 * 0.04 / (1e9 * 0.0025);  // [m] sigma L / (k_n l), l = node spacing (default)
  for (double ratio : {0.0, 10.0}) {
    const ColumnRun c = press_column(ratio);
    std::cout << "servo column, integral ratio " << ratio << ": touch at " << c.first_touch << " s, peak " << c.peak
              << " x target, hold mean " << c.mean << ", max dev " << c.worst << ", lid overlap " << c.overlap_lid
              << " m (analytic " << overlap << ")\n";
    ASSERT_GT(c.first_touch, 0);
    EXPECT_LT(std::abs(c.mean), 2e-3);  // time average over the hold
    EXPECT_LT(c.worst, 0.01);           // every step of the hold within 1%
    EXPECT_LT(c.peak, ratio == 0 ? 1.01 : 1.1);
    EXPECT_NEAR(c.overlap_lid, overlap, 0.01 * overlap);
    for (int k = 0; k < 4; ++k)  // every contact of the chain carries the same force
      EXPECT_NEAR(c.overlaps[k], overlap, 0.01 * overlap) << "contact " << k;
  }
}

// The column of the test above after its hold (t = 0.25 s), then changed:
// `base_speed` [m/s]: the base (prescribed) moves away at this speed; or
// `base_servo`: the base in servo at the target too and every disk given
// `kick` [m/s] upwards (a sample between stress boundaries only, drifting).
struct MovedColumn {
  double worst = 0;        // [-] largest |sigma / target - 1| of the lid over t in [0.3, 0.4] s
  double lid_speed = 0;    // [m/s] the lid's speed along its normal at the end
  double drift = 0;        // [m/s] the column's centre-of-mass speed at the end
  double dt = 0;           // [s] the step
};

MovedColumn move_column(double base_speed, bool base_servo, double kick) {
  const double r = 0.02, L = 0.04, target = 2e4;  // [m], [m] lid length, [Pa]
  World w = test::make_world({1e9, 1e9, 0.0, 0.7}, {0, 0});
  const int disk = w.add_disk_shape(r);
  const int base = w.add_wall({"base", {0.5, 0}, {-0.5, 0}, {0, 1}, {0, 0}, 0, {0, 0}});
  for (int k = 0; k < 5; ++k) w.add_body(disk, 0, {0, r + 2 * r * k}, 0);
  Wall lid{"lid", {-0.5, 0.201}, {0.5, 0.201}, {0, -1}, {0, 0}, 0, {0, 0}};
  lid.servo = {true, target, L, 0.5, 0.02, 10};
  const int top = w.add_wall(lid);
  w.initialise();
  while (w.time() < 0.25) w.step();
  if (base_servo) {
    w.walls()[base].servo = {true, target, L, 0.5, 0.02, 10};
    for (Vec2& v : w.bodies().v) v.y() += kick;
  } else {
    w.walls()[base].velocity = {0, -base_speed};
  }
  MovedColumn c;
  while (w.time() < 0.4) {
    w.step();
    if (w.time() > 0.3) c.worst = std::max(c.worst, std::abs(wall_normal_stress(w.walls()[top]) / target - 1));
  }
  c.lid_speed = w.walls()[top].velocity.dot(w.walls()[top].normal);
  c.dt = w.dt();
  for (const Vec2& v : w.bodies().v) c.drift += v.y() / 5;  // five equal disks
  return c;
}

// A base receding at 5 cm/s, above the cap of 2 cm/s: the lid follows its
// grains (the base, a prescribed wall, holds the column's place, so the full
// speed is followed) and keeps every step within 1% of the target; the law
// that reacted to the error alone could not exceed the cap and lost the column.
TEST(Servo, LidFollowsAColumnThatRecedesFasterThanTheCap) {
  const MovedColumn c = move_column(0.05, false, 0);
  std::cout << "receding column: lid speed " << c.lid_speed << " m/s, max dev " << c.worst << "\n";
  EXPECT_LT(c.worst, 0.01);
  EXPECT_NEAR(c.lid_speed, 0.05, 0.01 * 0.05);  // steady: with the base
}

// Stress on both ends fixes the column's shape, not its place: the servos
// follow the grains relative to the column's centre of mass and resist its
// drift (servo.hpp), so a kick of 5 cm/s dies out instead of carrying the
// column and both walls away. Not all of it: with PI servos on both ends a
// steady drift u with zero error is an equilibrium as long as each integral
// part can follow it, u = K dt / (K dt + C) v_I with |v_I| <= v_max (the
// earlier law v = g e + v_I allowed u up to v_max itself). The drift left
// is within that bound (K = k_n l, C = 2 zeta sqrt(m K) of the end disk).
TEST(Servo, ServoWallsOnBothEndsStopTheDriftOfTheSample) {
  const MovedColumn c = move_column(0, true, 0.05);
  const double K = 1e9 * 0.0025, C = 2 * 0.7 * std::sqrt(2650 * 3.14159265358979 * 0.02 * 0.02 * K);
  const double bound = K * c.dt / (K * c.dt + C) * 0.02;  // [m/s]
  std::cout << "kicked column between two servos: drift " << c.drift << " m/s (integral bound " << bound
            << "), lid max dev " << c.worst << "\n";
  EXPECT_LE(std::abs(c.drift), 1.001 * bound);
  EXPECT_LT(c.worst, 0.01);
}

}  // namespace
}  // namespace sg
