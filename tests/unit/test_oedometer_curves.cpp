// Two e-sigma_v curves side by side (core/oedometer_curves.hpp): checked on
// curves whose answers are known in closed form.
#include "core/oedometer_curves.hpp"
#include "geometry/input_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace sg {
namespace {

// e = 0.5 - 1e-5 sigma, sigma = 0, 100, ..., 20 kPa: linear in sigma, so the
// interpolated e is exact, and a moving average of equally spaced stresses
// is the middle one.
std::vector<OedometerRecord> line(double scale = 1) {
  std::vector<OedometerRecord> r;
  for (int k = 0; k <= 200; ++k) {
    OedometerRecord q;
    q.sigma_v = 100.0 * k;
    q.void_ratio = scale * (0.5 - 1e-5 * q.sigma_v);
    r.push_back(q);
  }
  return r;
}

TEST(OedometerCurves, VoidRatioAtAStressOfTheLoadingBranch) {
  std::vector<OedometerRecord> r = line();
  EXPECT_NEAR(void_ratio_at(r, 5050, 0), 0.5 - 0.0505, 1e-12);
  EXPECT_NEAR(void_ratio_at(r, 5050, 3), 0.5 - 0.0505, 1e-12);
  EXPECT_TRUE(std::isnan(void_ratio_at(r, 30e3, 0)));  // never reached
  // An unloading branch after the virgin one does not count.
  OedometerRecord u = r.back();
  u.branch = OedometerBranch::unload;
  u.sigma_v = 2e3, u.void_ratio = 0.1;
  r.push_back(u);
  u.sigma_v = 30e3;
  r.push_back(u);
  EXPECT_TRUE(std::isnan(void_ratio_at(r, 25e3, 0)));
  EXPECT_NEAR(void_ratio_at(r, 5050, 0), 0.5 - 0.0505, 1e-12);
}

TEST(OedometerCurves, WorstRelativeDifferenceOverTheRange) {
  const CurveDifference d = compare_curves(line(), line(1.01), 1e3, 10e3, 2);
  // 1e3 * 1.02^k <= 1e4: k = 0 ... 116.
  EXPECT_EQ(d.compared, 117);
  EXPECT_NEAR(d.worst, 0.01 / 1.01, 1e-12);
  const CurveDifference same = compare_curves(line(), line(), 1e3, 10e3, 2);
  EXPECT_EQ(same.worst, 0.0);
}

TEST(OedometerCurves, QuasiStaticStressIsWhereTheInertialNumberMeetsTheLimit) {
  const double v = 0.05, H = 0.8, d = 0.04, rho = 2650;  // [m/s], [m], [m], [kg/m^3]
  const double s = quasi_static_stress(v, H, d, rho, 1e-3);
  EXPECT_NEAR(v / H * d * std::sqrt(rho / s), 1e-3, 1e-15);
  EXPECT_NEAR(s, 16562.5, 1e-6);  // [Pa]
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::string& path) {
  try {
    read_oedometer_series(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(OedometerCurves, ReadsTheColumnsByNameAndNamesABadCell) {
  const std::string head = "time_s,height_m,sigma_v_Pa,sigma_h_Pa,void_ratio,max_depth_m,inertial_number,branch_id,branch\n";
  const std::string ok = write("sg_curves_ok.csv", head + "0.1,0.8,1000,500,0.4,1e-4,nan,0,load\n0.2,0.79,2000,900,0.39,2e-4,1e-3,2,unload\n");
  const std::vector<OedometerRecord> r = read_oedometer_series(ok);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].sigma_v, 2000);
  EXPECT_EQ(r[1].void_ratio, 0.39);
  EXPECT_EQ(r[1].height, 0.79);
  EXPECT_EQ(r[1].sigma_h, 900);
  EXPECT_EQ(r[1].branch, OedometerBranch::unload);
  EXPECT_TRUE(std::isnan(r[0].inertial));

  const std::string no_col = write("sg_curves_nocol.csv", "time_s,height_m,sigma_v_Pa,void_ratio\n0,1,2,3\n");
  EXPECT_EQ(error_of(no_col), no_col + ":1: sigma_h_Pa: column missing");
  const std::string ragged = write("sg_curves_ragged.csv", head + "0.1,0.8,1000\n");
  EXPECT_EQ(error_of(ragged), ragged + ":2: row has a different number of columns");
  const std::string bad = write("sg_curves_bad.csv", head + "0.1,0.8,1000,500,0.4,1e-4,0,0,load\n0.2,0.79,2kPa,900,0.39,0,0,0,load\n");
  EXPECT_EQ(error_of(bad), bad + ":3: sigma_v_Pa: not a number: \"2kPa\"");
  const std::string branch = write("sg_curves_branch.csv", head + "0.1,0.8,1000,500,0.4,1e-4,0,7,load\n");
  EXPECT_EQ(error_of(branch), branch + ":2: branch_id: must be 0, 1, 2 or 3 (load, hold, unload, reload)");
  EXPECT_EQ(error_of("/nonexistent/timeseries.csv"), "/nonexistent/timeseries.csv: cannot read the CSV file");
}

// The [index] range: each end left at 0 falls back to the run's own stresses,
// and a set lower end is kept when the upper one is left to the final stress
// (it was dropped to final / 100 before 2026-12-22).
TEST(OedometerCurves, IndexRangeFromTheConfig) {
  OedometerConfig c;
  EXPECT_EQ(index_range(c, 2e5), std::make_pair(2e3, 2e5));
  c.index_stress_min = 1e3;
  EXPECT_EQ(index_range(c, 2e5), std::make_pair(1e3, 2e5));
  c.index_stress_max = 5e4;
  EXPECT_EQ(index_range(c, 2e5), std::make_pair(1e3, 5e4));
  c.index_stress_min = 0;
  EXPECT_EQ(index_range(c, 2e5), std::make_pair(0.0, 5e4));
}

}  // namespace
}  // namespace sg
