// Stress-controlled tests on a small disk packing (issue 11): the biaxial
// friction angle against the inter-particle friction (seed 004 protocol),
// the servo's hold of a target stress (oedometer creep hold, biaxial side
// walls), and the oedometer's unload-reload branch.
#include "core/biaxial.hpp"
#include "core/oedometer.hpp"
#include "core/servo_accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

namespace sg {
namespace {
namespace fs = std::filesystem;

constexpr double kDeg = 180 / std::numbers::pi;

// 80 rigid disks, mean d = 4 cm in 8 sizes from 3.2 to 4.8 cm (equal disks
// dropped from a grid stack into columns), settled in a 0.4 m box; deposited
// once per test process, in a directory of the test's own (ctest runs the
// tests of this file side by side: a shared directory would be rewritten
// under a running test).
const std::string& packing() {
  static const std::string dir = [] {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::string d = (fs::temp_directory_path() / ("softgrain_stress_control_packing_" + test)).string();
    DepositionConfig c;
    c.count = 80;
    c.disk_fraction = 1;
    c.disk_size_ratio = 1.5;
    c.box_width = 0.4;
    c.box_height = 0.8;
    c.max_time = 3;
    run_deposition(c, {d, true, false});
    return d;
  }();
  return dir;
}

BiaxialResult shear_at(double mu, const std::string& name) {
  BiaxialConfig c;
  c.confining = 10e3;     // [Pa]: the deepest disk overlap stays near 2% of d
  c.strain_rate = 0.02;   // [1/s]: I = 0.02 x 0.04 x sqrt(2650 / 1e4) = 4e-4
  c.max_strain = 0.2;
  c.steady_from = 0.1;
  c.friction = mu;
  c.wall_friction = 0;    // seed 004: frictionless platens and sides
  c.max_speed = 0.02;     // [m/s] cap, above the platen speed (0.02 x 0.33 / 2 = 3 mm/s)
  return run_biaxial(c, packing(), {(fs::temp_directory_path() / name).string(), true, false});
}

// Seed 004's claim in its simplest form: the steady-state (large-strain)
// friction angle of a granular sample grows with the inter-particle
// friction. Disks without rolling resistance roll instead of sliding, so the
// growth saturates early (2D disk assemblies: q/p ~ 0.1 at mu = 0, ~0.25 for
// mu >= 0.3, Estrada, Taboada & Radjai 2008): mu = 0, 0.1, 0.5 are asserted
// against mu = 0 only, with 0.1 vs 0.5 printed (within the scatter of 80 grains).
TEST(Biaxial, SteadyStateFrictionAngleGrowsWithInterParticleFriction) {
  std::vector<BiaxialResult> r;
  const std::vector<double> mus{0.0, 0.1, 0.5};
  for (double mu : mus) r.push_back(shear_at(mu, "softgrain_biaxial_mu" + std::to_string(mu)));
  for (std::size_t k = 0; k < r.size(); ++k) {
    const BiaxialResult& b = r[k];
    std::cout << "biaxial mu " << mus[k] << ": phi_ss " << b.phi_steady * kDeg << " deg (sin " << b.sin_phi_steady
              << " +- " << b.sin_phi_steady_std << ", " << b.steady_points << " rows), peak " << b.phi_peak * kDeg
              << " deg at " << b.peak_strain << ", eps_v end " << b.volumetric_strain_end << ", e0 " << b.e0
              << ", lateral servo mean " << b.lateral_mean_error << " max " << b.lateral_max_error << " capped "
              << b.capped_fraction << ", I_max " << b.max_inertial << ", depth " << b.max_depth_run / 0.04 * 100
              << "% d, " << b.steps << " steps, " << b.wall_seconds << " s\n";
    EXPECT_EQ(b.stop_reason, "max_strain");
    EXPECT_GE(b.steady_points, 500);
    EXPECT_LT(b.max_inertial, 1e-3);                   // quasi-static by the inertial number
    EXPECT_LT(std::abs(b.lateral_mean_error), 0.01);  // servo: the time-averaged lateral stress within 1%
    EXPECT_LT(b.capped_fraction, 0.05);  // side walls at the cap only while a force chain buckles
    // The deepest overlap (3-4% of d at force-chain peaks) is printed; the blow-up check stops at 5%.
  }
  EXPECT_GT(r[0].phi_steady, 0);
  EXPECT_GT(r[1].phi_steady * kDeg, r[0].phi_steady * kDeg + 3);
  EXPECT_GT(r[2].phi_steady * kDeg, r[0].phi_steady * kDeg + 5);
}

OedometerResult oedometer(const OedometerConfig& base, const std::string& name) {
  OedometerConfig c = base;
  c.max_strain = 0.2;
  c.output_interval = 0.001;  // [s]
  return run_oedometer(c, packing(), {(fs::temp_directory_path() / name).string(), true, false});
}

// Creep hold: the piston, loading at 1 cm/s (I ~ 5e-3 at the hold, the
// packing near equilibrium), is servoed at 10 kPa for 0.5 s (proportional
// law: a creeping sample needs little speed). The time average over every
// step of the hold is within 1% of the target; single steps stray further
// when a force chain buckles (the largest is printed and bounded at 10%).
TEST(OedometerHold, ServoHoldsTheStressWithinOnePercentOnAverage) {
  OedometerConfig c;
  c.velocity = 0.01;      // [m/s]
  c.hold_stress = 10e3;   // [Pa]
  c.hold_duration = 0.5;  // [s]
  c.max_stress = 10e3;    // the run ends with the hold
  const OedometerResult r = oedometer(c, "softgrain_oedometer_hold");
  const HoldResult& h = r.hold;
  std::cout << "hold: " << h.start << " to " << h.end << " s, mean error " << h.mean_error << ", max error "
            << h.max_error << ", e " << h.e_start << " -> " << h.e_end << ", creep strain " << h.creep_strain
            << ", stop " << r.stop_reason << ", " << r.wall_seconds << " s\n";
  ASSERT_TRUE(h.done);
  EXPECT_NEAR(h.end - h.start, 0.5, 1e-3);
  EXPECT_LT(std::abs(h.mean_error), 0.01);  // time average over every step of the hold
  EXPECT_LT(h.max_error, 0.1);              // the largest single-step excursion
  EXPECT_GE(h.creep_strain, 0);             // a hold can only compact
  EXPECT_LE(h.e_end, h.e_start);
  EXPECT_EQ(r.stop_reason, "max_stress");   // the stop waits for the end of the hold
  int holds = 0;
  for (const OedometerRecord& q : r.records) holds += q.branch == OedometerBranch::hold;
  EXPECT_GE(holds, 450);  // 0.5 s / 1 ms
}

// The criterion of "holds the target within 1%" (docs/biaxial.md "Holding a
// stress"): the wall stress averaged over the inertial time
// t_i = d sqrt(rho / target) (the shortest time a quasi-static stress is
// defined on: a grain's rearrangement; 20.5 ms = 160 steps here) stays within
// 1% of the target at all times, and every excursion of a single step beyond
// 1% (a force chain buckling) is removed within t_i.
void expect_holds(const ServoAccuracy& a, double t_i, const std::string& what) {
  const double dt = a.dt;
  std::cout << what << ": window " << window_seconds(a) << " s (" << a.windows << " windows), windowed max "
            << a.max_window << ", per-step max " << a.max_step << ", steps outside 1% "
            << static_cast<double>(a.outside) / static_cast<double>(a.steps) << ", longest excursion "
            << a.longest_excursion * dt << " s\n";
  EXPECT_NEAR(window_seconds(a), t_i, 0.05 * t_i) << what;  // the window is the inertial time
  EXPECT_GT(a.windows, 100) << what;
  EXPECT_LT(a.max_window, 0.01) << what;
  EXPECT_LT(a.longest_excursion * dt, t_i) << what;
}

// The hold of the test above, quasi-static (the piston speed in the hold is
// that of creep, I ~ 1e-5; loading before it at I ~ 5e-3). Measured: windowed
// max 0.024%, longest excursion 0.13 ms (1 step) (the servo before issue 11's
// fix: 0.88%, 7.9 ms).
TEST(OedometerHold, WindowedStressWithinOnePercentOfTheTarget) {
  OedometerConfig c;
  c.velocity = 0.01;      // [m/s]
  c.hold_stress = 10e3;   // [Pa]
  c.hold_duration = 0.5;  // [s]
  c.max_stress = 10e3;
  const OedometerResult r = oedometer(c, "softgrain_oedometer_hold_window");
  ASSERT_TRUE(r.hold.done);
  const double t_i = inertial_time(0.04, 2650, c.hold_stress);  // [s] d = 4 cm, rigid disks 2650 kg/m^3
  expect_holds(r.hold.accuracy, t_i, "oedometer hold");
}

// The side walls of the biaxial shear (I < 6e-4) by the same criterion. When
// a force chain buckles the grains at a side wall move at up to 0.1 m/s; the
// servo follows them (v_hold, servo.hpp) instead of chasing them with its
// error. Measured (mu = 0 / 0.5, left / right): windowed max 0.33 / 0.44% and
// 0.17 / 0.29%, steps outside 1% 0.2-0.3% / 0.1%, longest excursion 1.7-2.8 ms
// (the earlier law: 21% / 13% windowed, 48% / 34% of the steps outside, 0.15 /
// 0.21 s).
TEST(Biaxial, SideWallsHoldTheConfiningStressOverTheInertialTime) {
  for (double mu : {0.0, 0.5}) {
    const BiaxialResult b = shear_at(mu, "softgrain_biaxial_window_mu" + std::to_string(mu));
    EXPECT_LT(b.max_inertial, 1e-3);
    const double t_i = inertial_time(0.04, 2650, 10e3);
    expect_holds(b.left_accuracy, t_i, "biaxial left wall, mu " + std::to_string(mu));
    expect_holds(b.right_accuracy, t_i, "biaxial right wall, mu " + std::to_string(mu));
  }
}

// Unload-reload: unloading a granular packing is elastic (contacts relax,
// few grains slide back), loading compacts it: the unload branch is much
// stiffer than the virgin curve over the same stress range.
TEST(OedometerCycle, UnloadBranchIsStifferThanVirginLoading) {
  OedometerConfig c;
  c.unload_at = 12e3;  // [Pa]
  c.unload_to = 3e3;   // [Pa]
  c.max_stress = 16e3;
  const OedometerResult r = oedometer(c, "softgrain_oedometer_cycle");
  std::cout << "cycle: M virgin " << r.virgin.modulus << " Pa (" << r.virgin.points << " rows), unload "
            << r.unload.modulus << " Pa (" << r.unload.points << "), reload " << r.reload.modulus << " Pa ("
            << r.reload.points << "), stop " << r.stop_reason << "\n";
  ASSERT_GE(r.virgin.points, 5);
  ASSERT_GE(r.unload.points, 5);
  ASSERT_GE(r.reload.points, 5);
  EXPECT_GT(r.virgin.modulus, 0);
  EXPECT_GT(r.unload.modulus, 2 * r.virgin.modulus);
  EXPECT_GT(r.reload.modulus, r.virgin.modulus);
  EXPECT_EQ(r.stop_reason, "max_stress");  // virgin loading resumed past the cycle
}

}  // namespace
}  // namespace sg
