// The command line as a user meets it: bad input gives one line
// "error: FILE:LINE: key: what is wrong", a non-zero exit and no run
// directory; the same config and seed give bit-identical results.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <sys/wait.h>
#include <cstdio>
#include "support/cli.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;

using Result = sg::test::CliResult;

Result run(const std::string& args) { return sg::test::run_cli(args); }

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_cli_test", name); }

std::string write_config(const std::string& name, const std::string& body) {
  const std::string path = tmp(name);
  std::ofstream(path) << body;
  return path;
}

const std::string shapes = "shapes = [\"" SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_1.toml\"]\n";

void expect_error(const std::string& body, const std::string& fragment, int line) {
  // ctest runs tests in parallel: one file name per test.
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string cfg = write_config(name + ".toml", body);
  const std::string out = tmp(name + "_run");
  fs::remove_all(out);
  const Result r = run("deposit " + cfg + " -o " + out + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  std::string prefix = "error: " + cfg;
  if (line > 0) prefix += ':' + std::to_string(line);
  EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << r.out;
  EXPECT_NE(r.out.find(fragment), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "a failed run must not leave a run directory";
}

TEST(BadInput, UnknownKey) { expect_error("[grains]\ncount = 10\ncuont = 3\n", "grains.cuont: unknown key", 3); }
TEST(BadInput, WrongType) { expect_error("[grains]\ncount = \"many\"\n", "grains.count: expected an integer", 2); }
TEST(BadInput, NegativeDensity) { expect_error("[grains]\ndensity = -2650\n", "grains.density: must be > 0", 2); }
TEST(BadInput, NegativeStiffness) { expect_error("[contact]\nkn = -1e9\n", "contact.kn: must be > 0", 2); }
TEST(BadInput, NegativeFriction) { expect_error("[contact]\n\nmu = -0.1\n", "contact.mu: must be >= 0", 3); }
TEST(BadInput, EmptyBox) { expect_error("[box]\nwidth = 0.0\n", "box.width: must be > 0", 2); }
TEST(BadInput, BoxTooSmallForTheGrains) {
  expect_error("[box]\nwidth = 0.2\nheight = 0.1\n[grains]\ncount = 100\n" + shapes, "box.height", 0);
}
TEST(BadInput, OverlappingInitialGrains) {
  expect_error("[grains]\ncount = 20\nspacing = 0.5\n" + shapes, "grains.spacing: grains", 0);
}
TEST(BadInput, MissingShapeFile) {
  expect_error("[grains]\nshapes = [\"no/such/shape.toml\"]\n", "grains.shapes: shape file not found", 2);
}
TEST(BadInput, IncompressibleRubber) {
  expect_error("[grains]\nsoft_fraction = 0.3\n[grains.soft]\nnu = 0.5\n", "grains.soft.nu: must be in (-1, 0.5)", 4);
}
TEST(BadInput, SoftNodeSpacingLargerThanTheGrain) {
  expect_error("[grains]\nsoft_fraction = 0.3\n[grains.soft]\nnode_spacing = 0.03\n", "grains.soft.node_spacing: must be <=", 4);
}
TEST(BadInput, MoreDisksAndSoftGrainsThanGrains) {
  expect_error("[grains]\ndisk_fraction = 0.8\nsoft_fraction = 0.3\n", "grains.soft_fraction: disk_fraction + soft_fraction", 3);
}
TEST(BadInput, SyntaxError) { expect_error("[grains\ncount = 1\n", "error", 1); }

TEST(BadInput, ExistingRunDirectoryNeedsForce) {
  const std::string out = tmp("existing_run");
  fs::create_directories(out);
  std::ofstream(out + "/keep.txt") << "results";
  const std::string cfg = write_config("existing_ok.toml", "[run]\nmax_time = 0.01\n[grains]\ncount = 4\n" + shapes);
  const Result r = run("deposit " + cfg + " -o " + out + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out + "/keep.txt"));
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Determinism, SameConfigAndSeedGiveBitIdenticalSnapshots) {
  const std::string cfg = write_config(
      "det.toml", "[run]\nseed = 5\nmax_time = 0.15\n[box]\nwidth = 0.4\nheight = 0.6\n[grains]\ncount = 30\n");
  std::string hash[2], snap[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = tmp("det_" + std::to_string(k));
    const Result r = run("deposit " + cfg + " -o " + out + " --force -q");
    ASSERT_TRUE(r.code == 0 || r.code == 4) << r.out;  // 4: stopped at max_time
    const std::string s = slurp(out + "/summary.json");
    hash[k] = s.substr(s.find("\"state_hash\""), 40);
    snap[k] = slurp(out + "/final.h5");
  }
  EXPECT_EQ(hash[0], hash[1]);
  EXPECT_FALSE(snap[0].empty());
  EXPECT_TRUE(snap[0] == snap[1]) << "final.h5 differs between identical runs";
  // A different seed is a different packing.
  const std::string cfg2 = write_config(
      "det2.toml", "[run]\nseed = 6\nmax_time = 0.15\n[box]\nwidth = 0.4\nheight = 0.6\n[grains]\ncount = 30\n");
  const std::string out = tmp("det_other");
  run("deposit " + cfg2 + " -o " + out + " --force -q");
  const std::string s = slurp(out + "/summary.json");
  EXPECT_NE(s.substr(s.find("\"state_hash\""), 40), hash[0]);
}

TEST(Cli, VersionAndHelp) {
  EXPECT_NE(run("--version").out.find("softgrain"), std::string::npos);
  const Result h = run("deposit --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--force"), std::string::npos);
}

}  // namespace
