// Issue 9 for the oedometer: checkpoints and an exact --resume. An oedometer
// run of 20 grains with a creep hold (servo piston) and an unload-reload
// cycle is stopped twice, in the hold and in the cycle, and resumed each
// time; it must end in the same state as the same run done straight: the
// same t2.h5 bytes, the same timeseries.csv, the same fitted results. The
// hold is where the servo's integral state lives, the cycle where the branch
// state does, so both are carried by the checkpoint or the test fails.
#include "core/checkpoint.hpp"
#include "core/oedometer.hpp"
#include "core/signals.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
namespace fs = std::filesystem;
using namespace sg;

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_oedometer_resume", name); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// 20 grains, in a directory per test (ctest runs them side by side).
std::string packing(const std::string& test) {
  const std::string d = sg::test::settled_packing("softgrain_oedometer_resume", test + "_packing");
  EXPECT_TRUE(fs::exists(d + "/final.h5"));
  return d;
}

// Measured on this packing: the hold starts near step 7500 and lasts 0.05 s
// (~1700 steps), the unload starts near 11000, the run ends near 20800 steps.
OedometerConfig cycle_config() {
  OedometerConfig c;
  c.velocity = 0.01;
  c.max_time = 2;
  c.max_stress = 3000;
  c.output_interval = 0.005;
  c.checkpoint_interval = 0.05;
  c.hold_stress = 800;
  c.hold_duration = 0.05;
  c.unload_at = 1600;
  c.unload_to = 800;
  c.permeability_px_per_d50 = 0;  // not under test here
  return c;
}

struct Outcome {
  OedometerResult r;
  std::string t2, series;
};

Outcome outcome(const OedometerResult& r, const std::string& dir) {
  return {r, slurp(dir + "/snapshots/t2.h5"), slurp(dir + "/timeseries.csv")};
}

// Runs (or resumes) dir, stopping as on SIGTERM once `stop` steps are done.
void stopped_at(const OedometerConfig& c, const std::string& pk, const std::string& dir, std::int64_t stop, bool resume) {
  RunOptions o{dir, false, false};
  o.resume = resume;
  o.stop_after_steps = stop;
  EXPECT_THROW(run_oedometer(c, pk, o), RunInterrupted);
  EXPECT_FALSE(CheckpointStore(dir + "/checkpoints").files().empty());
}

TEST(OedometerResume, StoppedInTheHoldAndInTheCycleEqualsStraightRun) {
  const std::string pk = packing("twice");
  const OedometerConfig c = cycle_config();
  const std::string a = tmp("straight"), b = tmp("resumed");
  fs::remove_all(a), fs::remove_all(b);
  const Outcome ref = outcome(run_oedometer(c, pk, {a, false, false}), a);
  ASSERT_TRUE(ref.r.hold.done);
  ASSERT_GT(ref.r.unload.points, 0);
  ASSERT_EQ(ref.r.stop_reason, "max_stress");
  stopped_at(c, pk, b, 8200, false);   // in the hold: the servo drives the piston
  stopped_at(c, pk, b, 12500, true);   // in the unload-reload cycle
  RunOptions o{b, false, false};
  o.resume = true;
  const Outcome got = outcome(run_oedometer(c, pk, o), b);
  EXPECT_EQ(got.r.steps, ref.r.steps);
  EXPECT_TRUE(got.t2 == ref.t2) << "snapshots/t2.h5 differs";
  EXPECT_TRUE(got.series == ref.series) << "timeseries.csv differs";
  EXPECT_EQ(got.r.records.size(), ref.r.records.size());
  EXPECT_EQ(got.r.hold.mean_error, ref.r.hold.mean_error);
  EXPECT_EQ(got.r.hold.max_error, ref.r.hold.max_error);
  EXPECT_EQ(got.r.hold.creep_strain, ref.r.hold.creep_strain);
  EXPECT_EQ(got.r.hold.accuracy.windows, ref.r.hold.accuracy.windows);
  EXPECT_EQ(got.r.hold.accuracy.max_window, ref.r.hold.accuracy.max_window);
  EXPECT_EQ(got.r.hold.accuracy.longest_excursion, ref.r.hold.accuracy.longest_excursion);
  EXPECT_EQ(got.r.index.slope_log, ref.r.index.slope_log);
  EXPECT_EQ(got.r.unload.modulus, ref.r.unload.modulus);
  EXPECT_EQ(got.r.reload.modulus, ref.r.reload.modulus);
  EXPECT_EQ(got.r.energy_residual, ref.r.energy_residual);
  EXPECT_EQ(got.r.max_depth_run, ref.r.max_depth_run);
}

// Through the command line: a finished run cannot be resumed; a changed
// config.toml (other than stop.max_time) is refused; --resume with a config
// or a packing is a usage error. One line and exit 2 each.
TEST(OedometerResume, RefusesWhatCannotContinueExactly) {
  const std::string pk = packing("refuse");
  const std::string cfg = sg::test::write_temp_file("softgrain_oedometer_resume", "refuse.toml",
                                                    "[stop]\nmax_time = 0.05\n[record]\npermeability_px_per_d50 = 0\n");
  const std::string out = tmp("refuse_run");
  fs::remove_all(out);
  ASSERT_EQ(sg::test::run_cli("oedometer " + cfg + " --packing " + pk + " -o " + out + " -q").code, 0);
  auto expect_refused = [](const std::string& args, const std::string& why) {
    const sg::test::CliResult r = sg::test::run_cli(args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find(why), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  };
  expect_refused("oedometer --resume " + out, "raise stop.max_time");
  expect_refused("oedometer " + cfg + " --resume " + out, "give neither");
  expect_refused("oedometer -o " + out, "--packing");
  // A longer max_time continues; a changed piston speed does not.
  std::string text = slurp(out + "/config.toml");
  const std::string longer = text.replace(text.find("max_time = 0.05"), 15, "max_time = 0.06");
  std::ofstream(out + "/config.toml", std::ios::binary) << longer;
  const sg::test::CliResult more = sg::test::run_cli("oedometer --resume " + out + " -q");
  EXPECT_EQ(more.code, 0) << more.out;
  const std::string faster = longer.substr(0, longer.find("velocity = ")) + "velocity = 0.07" +
                             longer.substr(longer.find('\n', longer.find("velocity = ")));
  std::ofstream(out + "/config.toml", std::ios::binary) << faster;
  expect_refused("oedometer --resume " + out, "differs from the configuration of checkpoint");
}

}  // namespace
