// `softgrain biaxial` from the command line (issue 11): a short run writes its
// directory with the stated columns and summary, `--plot` its figure, and
// bad input ends as one error line naming the file, line and key (exit 2).
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
namespace fs = std::filesystem;

// Every test works in a directory of its own: ctest runs the tests of this
// file side by side, and a shared packing would be removed and rewritten under
// a running test.
std::string own_dir() {
  return "softgrain_biaxial_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name());
}

std::string tmp(const std::string& name) { return sg::test::temp_file(own_dir(), name); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// 30 disks of 8 sizes settled once per test process.
const std::string& packing() {
  static const std::string dir = [] {
    const std::string d = tmp("packing");
    fs::remove_all(d);
    const std::string cfg = sg::test::write_temp_file(
        own_dir(), "pack.toml",
        "[run]\nmax_time = 1.5\n[box]\nwidth = 0.3\nheight = 0.5\n[grains]\ncount = 30\ndisk_fraction = 1\n"
        "disk_size_ratio = 1.5\n[equilibrium]\nkinetic_ratio = 1e-4\nunbalanced_ratio = 0.05\n");
    sg::test::run_cli("deposit " + cfg + " -o " + d + " -q");
    return d;
  }();
  return dir;
}

TEST(BiaxialCli, ShortRunWritesTheRunDirectory) {
  ASSERT_TRUE(fs::exists(packing() + "/final.h5"));
  const std::string cfg = sg::test::write_temp_file(
      own_dir(), "bx.toml",
      "[consolidation]\nconfining = 10e3\n[shear]\nstrain_rate = 0.05\nmax_strain = 0.02\nsteady_from = 0.01\n"
      "[servo]\nmax_speed = 0.02\n[contact]\nwall_friction = 0\n");
  const std::string out = tmp("run");
  fs::remove_all(out);
  const sg::test::CliResult r =
      sg::test::run_cli("biaxial " + cfg + " --packing " + packing() + " -o " + out + " -q --plot");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("steady-state friction angle"), std::string::npos) << r.out;
  for (const char* f : {"config.toml", "timeseries.csv", "summary.json", "timeseries.png", "snapshots/t1.h5",
                        "snapshots/consolidated.h5", "snapshots/t2.h5"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const std::string csv = slurp(out + "/timeseries.csv");
  for (const char* col : {"time_s,stage,axial_strain,volumetric_strain", "sigma_1_Pa,sigma_3_Pa", "q_over_p",
                          "phi_mobilised_deg", "nc_rr,nc_rs,nc_ss", "inertial_number", ",z_mech,"})
    EXPECT_NE(csv.find(col), std::string::npos) << col;
  const std::string s = slurp(out + "/summary.json");
  for (const char* key : {"\"steady_state\"", "\"peak\"", "\"servo\"", "\"lateral_mean_error\"",
                          "\"max_inertial_number\"", "\"contacts_end\""})
    EXPECT_NE(s.find(key), std::string::npos) << key;
}

TEST(BiaxialCli, BadInputIsOneErrorLine) {
  const std::string bad = sg::test::write_temp_file(own_dir(), "bad.toml",
                                                    "[shear]\nmax_strain = 0.2\nsteady_from = 0.3\n");
  const sg::test::CliResult r = sg::test::run_cli("biaxial " + bad + " --packing " + packing() + " -o " + tmp("bad"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("error: " + bad + ":3: shear.steady_from: ", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(tmp("bad") + "/summary.json"));
  const std::string typo = sg::test::write_temp_file(own_dir(), "typo.toml", "[servo]\ngain = 2\n");
  const sg::test::CliResult t = sg::test::run_cli("biaxial " + typo + " --packing " + packing() + " -o " + tmp("typo"));
  EXPECT_EQ(t.code, 2) << t.out;
  EXPECT_NE(t.out.find("servo.gain"), std::string::npos) << t.out;
  const std::string hold = sg::test::write_temp_file(own_dir(), "hold.toml",
                                                     "[stop]\nmax_stress = 1e4\n[hold]\nstress = 2e4\n");
  const sg::test::CliResult h = sg::test::run_cli("oedometer " + hold + " --packing " + packing() + " -o " + tmp("hold"));
  EXPECT_EQ(h.code, 2) << h.out;
  EXPECT_NE(h.out.find("hold.stress: must be <= stop.max_stress"), std::string::npos) << h.out;
}

}  // namespace
