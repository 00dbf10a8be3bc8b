// The simulated curve a diagnosis reads (core/series_simulation.hpp): the
// loading's upper envelope and the unloading branch's lower envelope of an
// oedometer record, checked on a hand-made timeseries.csv whose answers are
// known in closed form.
#include "core/series_simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace sg {
namespace {

namespace fs = std::filesystem;

struct Row {
  double sigma_v, e;
  int branch;  // 0 load, 1 hold, 2 unload, 3 reload
};

// dir/timeseries.csv with the columns read_oedometer_series reads; sigma_h = sigma_v / 2.
std::string write_record(const std::string& name, const std::vector<Row>& rows) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::create_directories(dir);
  std::ofstream out(dir / "timeseries.csv");
  out.precision(17);
  out << "time_s,height_m,sigma_v_Pa,sigma_h_Pa,void_ratio,max_depth_m,inertial_number,branch_id\n";
  double t = 0;
  for (const Row& r : rows) out << (t += 0.01) << ",0.1," << r.sigma_v << ',' << r.sigma_v / 2 << ',' << r.e << ",0,0," << r.branch << '\n';
  return dir.string();
}

// e = 0.3 - 0.05 log10(sigma / 1 kPa) on loading, 0.25 - 0.01 log10(sigma / 10 kPa) on
// unloading: linear in log10(sigma), so the interpolation is exact.
double loading_e(double s) { return 0.3 - 0.05 * std::log10(s / 1e3); }
double unloading_e(double s) { return 0.25 - 0.01 * std::log10(s / 1e4); }

std::vector<Row> cycle() {
  std::vector<Row> r;
  for (double s : {1e3, 2e3, 4e3}) r.push_back({s, loading_e(s), 0});
  r.push_back({3e3, 0.5, 0});  // a dynamic stress drop: not on the envelope
  for (double s : {6e3, 1e4}) r.push_back({s, loading_e(s), 0});
  for (double s : {8e3, 5e3, 6e3, 2e3, 1e3}) r.push_back({s, unloading_e(s), 2});  // 6e3: a bounce
  for (double s : {3e3, 9e3}) r.push_back({s, 0.9, 3});                          // reload: read by neither
  for (double s : {1.1e4, 1.2e4}) r.push_back({s, loading_e(s), 0});
  return r;
}

TEST(SeriesCurve, LoadingIsTheUpperEnvelopeAndUnloadingTheLowerOne) {
  const SimCurve c = read_curve(write_record("sg_series_curve_cycle", cycle()));
  ASSERT_EQ(c.sigma_v.size(), 7u);  // 1, 2, 4, 6, 10, 11, 12 kPa
  EXPECT_EQ(c.sigma_v[3], 6e3);
  ASSERT_EQ(c.unload.sigma_v.size(), 4u);  // 1, 2, 5, 8 kPa, increasing; the bounce dropped
  EXPECT_EQ(c.unload.sigma_v.front(), 1e3);
  EXPECT_EQ(c.unload.sigma_v.back(), 8e3);
  EXPECT_EQ(c.unload.sigma_h.back(), 4e3);
  for (double s : {1e3, 1.5e3, 3e3, 7e3}) {
    EXPECT_NEAR(curve_at(c, c.void_ratio, s), loading_e(s), 1e-12) << s;
    EXPECT_NEAR(unload_at(c, c.unload.void_ratio, s), unloading_e(s), 1e-12) << s;
  }
  // sigma_h (= sigma_v / 2 at the records) interpolated in log10(sigma_v) between 2 and 5 kPa.
  EXPECT_NEAR(unload_at(c, c.unload.sigma_h, 3e3), 1e3 + 1.5e3 * std::log10(1.5) / std::log10(2.5), 1e-9);
  // Past the ends: the loading holds its first value below its first
  // record and stops at its largest stress; the unloading holds its first
  // (largest-stress) value above it and stops at its smallest stress.
  EXPECT_NEAR(curve_at(c, c.void_ratio, 500), loading_e(1e3), 1e-12);
  EXPECT_TRUE(std::isnan(curve_at(c, c.void_ratio, 1.3e4)));
  EXPECT_NEAR(unload_at(c, c.unload.void_ratio, 9.5e3), unloading_e(8e3), 1e-12);
  EXPECT_TRUE(std::isnan(unload_at(c, c.unload.void_ratio, 900)));
}

TEST(SeriesCurve, NoCycleMeansNoUnloadingBranch) {
  std::vector<Row> r;
  for (double s : {1e3, 2e3, 4e3}) r.push_back({s, loading_e(s), 0});
  const SimCurve c = read_curve(write_record("sg_series_curve_load", r));
  EXPECT_EQ(c.sigma_v.size(), 3u);
  EXPECT_TRUE(c.unload.sigma_v.empty());
  EXPECT_TRUE(std::isnan(unload_at(c, c.unload.void_ratio, 2e3)));
}

// A hold (branch 1) at 4 kPa, records 0.01 s apart, e falling linearly in
// time: not on the loading envelope, read against the time since its first
// record; loading resumes after it.
TEST(SeriesCurve, HoldIsReadAgainstTime) {
  std::vector<Row> r;
  for (double s : {1e3, 2e3, 4e3}) r.push_back({s, loading_e(s), 0});
  for (int k = 0; k < 5; ++k) r.push_back({k % 2 ? 4.01e3 : 3.99e3, loading_e(4e3) - 0.001 * k, 1});  // the servo's wobble
  r.push_back({6e3, loading_e(6e3) - 0.004, 0});
  const SimCurve c = read_curve(write_record("sg_series_curve_hold", r));
  ASSERT_EQ(c.sigma_v.size(), 4u);  // 1, 2, 4, 6 kPa: the 4.01 kPa hold records are not on it
  ASSERT_EQ(c.hold.time.size(), 5u);
  EXPECT_NEAR(c.hold.time.back(), 0.04, 1e-12);
  EXPECT_NEAR(hold_at(c, c.hold.void_ratio, 0.025), loading_e(4e3) - 0.0025, 1e-12);
  EXPECT_NEAR(hold_at(c, c.hold.sigma_h, 0.01), 4.01e3 / 2, 1e-9);
  EXPECT_NEAR(hold_at(c, c.hold.void_ratio, 0), loading_e(4e3), 1e-12);
  EXPECT_TRUE(std::isnan(hold_at(c, c.hold.void_ratio, 0.05)));  // past its last record
  const SimCurve none = read_curve(write_record("sg_series_curve_load2", {{1e3, 0.3, 0}, {2e3, 0.29, 0}}));
  EXPECT_TRUE(std::isnan(hold_at(none, none.hold.void_ratio, 0)));
}

}  // namespace
}  // namespace sg
