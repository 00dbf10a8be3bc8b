// `softgrain permeability` as a user meets it (docs/permeability.md): a square
// lattice of touching disks, whose true 2D section is closed at every contact
// (k = 0 with the reason, exit 0) and whose hydraulic section (grains scaled
// by 0.8: a square array of discs at solid fraction 0.50) has k near the
// lattice-Boltzmann value of that array; the oedometer's permeability columns
// on its first and last rows, the last equal to the command on snapshots/t2.h5;
// bad input ending in one line "error: ..." with exit code 2 and no output.
#include "core/snapshot.hpp"
#include "core/world.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_permeability_cli", name); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The number after "key": in a JSON text, searched from `from`.
double json_number(const std::string& j, const std::string& key, std::size_t from = 0) {
  const std::size_t p = j.find("\"" + key + "\":", from);
  if (p == std::string::npos) return NAN;
  return std::atof(j.c_str() + p + key.size() + 3);
}

// nx x ny touching disks of radius R on the base of a box [0, 2 R nx].
std::string lattice_snapshot(double R, int nx, int ny) {
  sg::WorldSettings s;
  s.gravity = {0, 0};
  sg::World w(s);
  w.add_material({"grain", 2650});
  const int disk = w.add_disk_shape(R);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) w.add_body(disk, 0, {R + 2 * R * i, R + 2 * R * j}, 0.0);
  const double W = 2 * R * nx, H = 4 * R * ny;
  w.add_wall({"base", {W, 0}, {0, 0}, {0, 1}, {0, 0}, 0, {0, 0}});
  w.add_wall({"left", {0, 0}, {0, H}, {1, 0}, {0, 0}, 0, {0, 0}});
  w.add_wall({"right", {W, H}, {W, 0}, {-1, 0}, {0, 0}, 0, {0, 0}});
  w.initialise();
  w.step();
  const std::string path = tmp("lattice.h5");
  sg::write_snapshot(w, path);
  return path;
}

TEST(PermeabilityCli, TouchingDisksCloseTheSectionUnlessShrunk) {
  const double R = 0.01;
  const std::string snap = lattice_snapshot(R, 8, 8);
  const sg::test::CliResult closed = sg::test::run_cli("permeability " + snap + " --grain-scale 1 --px-per-d 40");
  EXPECT_EQ(closed.code, 0) << closed.out;
  EXPECT_NE(closed.out.find("k_x = 0: no connected void path"), std::string::npos) << closed.out;

  const std::string out = tmp("lattice_out");
  fs::remove_all(out);
  const sg::test::CliResult r = sg::test::run_cli("permeability " + snap + " --px-per-d 100 -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string j = slurp(out + "/permeability.json");
  const std::size_t xs = j.find("\"x\":"), ys = j.find("\"y\":");
  ASSERT_NE(xs, std::string::npos);
  ASSERT_NE(ys, std::string::npos);
  const double kx = json_number(j, "k_m2", xs), ky = json_number(j, "k_m2", ys);
  // The hydraulic section: discs of 0.8 R at pitch 2 R, solid fraction pi 0.8^2 / 4 = 0.503; the
  // lattice Boltzmann gives k = 0.0116 a^2 (a = 0.8 R; tests/validation/test_permeability_lattice.cpp).
  // Tolerance: the network's factor 1.5 of the validation; the walls and the cut add a row's effect.
  const double k_lbm = 0.0116 * (0.8 * R) * (0.8 * R);
  EXPECT_GT(kx / k_lbm, 1 / 1.5) << kx;
  EXPECT_LT(kx / k_lbm, 1.5) << kx;
  EXPECT_GT(ky / k_lbm, 1 / 1.5) << ky;
  EXPECT_LT(ky / k_lbm, 1.5) << ky;
  EXPECT_NEAR(json_number(j, "K_m_per_s", xs), kx * 998.2 * 9.81 / 1.002e-3, 1e-9 * kx * 1e7);
  EXPECT_NEAR(json_number(j, "anisotropy_kx_over_ky"), kx / ky, 1e-6 * kx / ky);
  EXPECT_LT(json_number(j, "mass_balance", xs), 1e-9);
  for (const char* f : {"pores_x.csv", "throats_x.csv", "pores_y.csv", "throats_y.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_EQ(slurp(out + "/throats_x.csv").rfind("pore_a,pore_b,face,x_m,y_m,radius_m,length_m,size_factor_m2\n", 0), 0u);
}

// One line "error: ...", exit code 2, no output directory and no staging left.
void expect_error(const std::string& args, const std::string& out, const std::string& fragment) {
  const sg::test::CliResult r = sg::test::run_cli(args);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(fragment), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  if (!out.empty()) {
    for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
      EXPECT_EQ(e.path().filename().string().find(fs::path(out).filename().string() + ".tmp-"), std::string::npos);
  }
}

TEST(PermeabilityCli, BadInputIsOneLineAndExitTwo) {
  const std::string snap = lattice_snapshot(0.01, 4, 3);
  expect_error("permeability " + tmp("missing.h5"), "", "no such file");
  const std::string junk = sg::test::write_temp_file("softgrain_permeability_cli", "junk.h5", "not hdf5");
  expect_error("permeability " + junk, "", "error: ");
  expect_error("permeability " + snap + " --px-per-d 3", "", "--px-per-d");
  expect_error("permeability " + snap + " --grain-scale 1.5", "", "--grain-scale");
  const std::string busy = tmp("busy");
  fs::create_directories(busy);
  std::ofstream(busy + "/keep") << "x";
  expect_error("permeability " + snap + " -o " + busy, busy, "not empty");
  EXPECT_TRUE(fs::exists(busy + "/keep"));
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) f.push_back(c);
    rows.push_back(f);
  }
  return rows;
}

TEST(PermeabilityCli, OedometerRecordsItOnTheFirstAndLastRows) {
  const std::string pack = tmp("packing");
  fs::remove_all(pack);
  const std::string cfg = sg::test::write_temp_file(
      "softgrain_permeability_cli", "pack.toml",
      "[run]\nmax_time = 1.0\n[box]\nwidth = 0.25\nheight = 0.3\n[grains]\ncount = 12\n"
      "[equilibrium]\nkinetic_ratio = 1e-4\nunbalanced_ratio = 0.05\n");
  ASSERT_EQ(sg::test::run_cli("deposit " + cfg + " -o " + pack + " -q").code, 0);
  const std::string oed = sg::test::write_temp_file("softgrain_permeability_cli", "oed.toml",
                                                    "[stop]\nmax_strain = 0.01\n[record]\noutput_interval = 0.005\n");
  const std::string out = tmp("oed");
  fs::remove_all(out);
  const sg::test::CliResult r = sg::test::run_cli("oedometer " + oed + " --packing " + pack + " -o " + out + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = csv_rows(out + "/timeseries.csv");
  ASSERT_GE(rows.size(), 4u);
  const auto& head = rows.front();
  // By name: other columns (the oedometer's branch) may follow.
  const auto at = [&](const std::string& name) { return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin()); };
  const std::size_t ix = at("permeability_x_m2"), iy = at("permeability_y_m2");
  ASSERT_LT(ix, head.size());
  ASSERT_EQ(iy, ix + 1);
  const double first_ky = std::atof(rows[1][iy].c_str()), last_ky = std::atof(rows.back()[iy].c_str());
  EXPECT_GT(first_ky, 0);
  EXPECT_GT(last_ky, 0);
  EXPECT_TRUE(std::isnan(std::atof(rows[2][iy].c_str()))) << rows[2][iy];
  // The last row is the state of snapshots/t2.h5 (the run stops right after it).
  const sg::test::CliResult p = sg::test::run_cli("permeability " + out + "/snapshots/t2.h5 --px-per-d 50");
  ASSERT_EQ(p.code, 0) << p.out;
  std::smatch m;
  const std::regex k_y("k_y = ([0-9.eE+-]+) m\\^2");
  ASSERT_TRUE(std::regex_search(p.out, m, k_y)) << p.out;
  EXPECT_NEAR(std::atof(m[1].str().c_str()) / last_ky, 1, 1e-3);  // printed to 4 digits
  const std::string s = slurp(out + "/summary.json");
  EXPECT_NEAR(json_number(s, "permeability_y_m2", s.find("\"t2\":")) / last_ky, 1, 1e-6);
}

}  // namespace
