// `softgrain analyze` as a user meets it: a square-lattice snapshot through
// the whole command (known Z, fabric, force PDF and wall stresses in
// summary.json and the CSVs; both pictures written), and bad input ending in
// one line "error: ..." with exit code 2 and no output directory left.
#include "core/snapshot.hpp"
#include "core/world.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;
using sg::test::CliResult;

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_analyze_cli_test", name); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The number after "key": in the first object named `section` of a summary.
double json_value(const std::string& json, const std::string& section, const std::string& key) {
  const std::size_t at = json.find("\"" + section + "\"");
  const std::size_t k = json.find("\"" + key + "\":", at);
  if (at == std::string::npos || k == std::string::npos) return NAN;
  return std::atof(json.c_str() + k + key.size() + 3);
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// n x n discs of radius r in a box, every contact (walls too) overlapping by
// delta, at its first step from rest: each carries k_n L delta.
std::string lattice_snapshot(int n, double r, double delta) {
  sg::World w = sg::test::make_world({1e9, 1e9, 0.5, 0.7}, {0, 0});
  const int disk = w.add_disk_shape(r);
  const double a = 2 * r - delta;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) w.add_body(disk, 0, {r - delta + i * a, r - delta + j * a}, 0);
  const double W = 2 * (r - delta) + (n - 1) * a;
  sg::test::add_box(w, W, W);
  w.initialise();
  w.step();
  const std::string path = tmp("lattice.h5");
  sg::write_snapshot(w, path);
  return path;
}

void expect_error(const std::string& args, const std::string& fragment) {
  const std::string out = tmp(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_out");
  fs::remove_all(out);
  const CliResult r = sg::test::run_cli("analyze " + args + " -o " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(fragment), std::string::npos) << r.out;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "a failed run must not leave an output directory";
}

TEST(AnalyzeCli, SquareLatticeSnapshot) {
  const int n = 5;
  const std::string snap = lattice_snapshot(n, 0.01, 1e-4);
  const std::string out = tmp("lattice_out");
  const CliResult r = sg::test::run_cli("analyze " + snap + " -o " + out + " --force");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string j = slurp(out + "/summary.json");
  EXPECT_DOUBLE_EQ(json_value(j, "coordination", "z"), 4.0 * (n - 1) / n);
  EXPECT_DOUBLE_EQ(json_value(j, "coordination", "z_walls"), 4.0);
  EXPECT_EQ(json_value(j, "coordination", "contacts"), 2 * n * (n - 1));
  EXPECT_EQ(json_value(j, "coordination", "multiple_contacts"), 0);
  EXPECT_DOUBLE_EQ(json_value(j, "force_share", "rigid_rigid"), 1.0);
  EXPECT_NEAR(json_value(j, "all", "deviator"), 0.0, 1e-12);
  EXPECT_NEAR(json_value(j, "walls", "K0"), 1.0, 1e-9);  // square box, equal overlaps
  EXPECT_NEAR(json_value(j, "love_weber_container", "K0"), 1.0, 1e-9);
  // One CSV row per contact (grain-grain and wall) and per grain.
  EXPECT_EQ(lines(slurp(out + "/contacts.csv")), 1 + 2 * n * (n - 1) + 4 * n);
  EXPECT_EQ(lines(slurp(out + "/grains.csv")), 1 + n * n);
  // The PDF is one spike: the row at fn/<fn> = 1 holds density 1 / bin.
  EXPECT_NE(slurp(out + "/force_pdf.csv").find("\n1,10\n"), std::string::npos);
  for (const char* png : {"fabric.png", "force_pdf.png", "force_chains.png"})
    EXPECT_EQ(slurp(out + "/" + png).substr(1, 3), "PNG") << png;
  // An existing output directory needs --force and is left as it was.
  const CliResult again = sg::test::run_cli("analyze " + snap + " -o " + out);
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("--force"), std::string::npos) << again.out;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

TEST(AnalyzeCli, NotASnapshot) {
  const std::string bad = tmp("not_hdf5.h5");
  std::ofstream(bad) << "hello\n";
  expect_error(bad, "not an HDF5 file");
}

TEST(AnalyzeCli, MissingSnapshot) { expect_error(tmp("no_such_file.h5"), "no such file"); }

TEST(AnalyzeCli, EmptyWindow) { expect_error(lattice_snapshot(2, 0.01, 1e-4) + " --window 0,0,0,1", "--window"); }

}  // namespace
