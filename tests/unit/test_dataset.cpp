// Measured-data reader (issue 7, docs/dataset.md): a good dataset reads
// with units converted to SI; every kind of bad input is one InputError
// naming the file, the line and the column.
#include "core/dataset.hpp"
#include "geometry/input_error.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sg {
namespace {

const char* kSeries = R"([[series]]
name = "srm0"
file = "srm0.csv"
test = "oedometer"
soft_fraction = 0.0
piston_speed = 0.01
width = 0.2
height = 0.1
diameter = 0.02
columns = { sigma_v = "kPa", void_ratio = "-", sigma_h = "kPa" }
)";

const char* kCsv = "# measured\nsigma_v,void_ratio,sigma_h\n1,0.30,0.5\n2,0.29,1.0\n4,0.27,2.1\n";

// Files in a directory of the running test's own: ctest runs the tests of
// this suite side by side, and a shared directory would race.
std::string dataset(const std::string& manifest, const std::string& csv, const std::string& tag = "") {
  const std::string dir = std::string("sg_dataset_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() + tag;
  test::write_temp_file(dir, "srm0.csv", csv);
  return test::write_temp_file(dir, "dataset.toml", manifest);
}

// The error's text for a bad dataset ("" if it read).
std::string error_of(const std::string& manifest, const std::string& csv) {
  try {
    read_dataset(dataset(manifest, csv));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Dataset, ReadsSeriesInSiUnits) {
  const Dataset d = read_dataset(dataset(std::string("[dataset]\nname = \"t\"\n") + kSeries, kCsv));
  ASSERT_EQ(d.series.size(), 1u);
  const Series& s = d.series[0];
  EXPECT_EQ(s.name, "srm0");
  ASSERT_EQ(s.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(s.rows[1].sigma_v, 2000);
  EXPECT_DOUBLE_EQ(s.rows[2].sigma_h, 2100);
  EXPECT_DOUBLE_EQ(s.rows[2].void_ratio, 0.27);
  EXPECT_EQ(s.rows[0].line, 3);
  EXPECT_TRUE(s.has_sigma_h);
  EXPECT_DOUBLE_EQ(s.protocol.soft_diameter, 0.02);
}

TEST(Dataset, VolumeFractionBecomesNumberFraction) {
  // 30% by volume of rubber twice the rigid size: n_s/n = (0.3/4) / (0.3/4 + 0.7) = 0.0968.
  EXPECT_NEAR(number_fraction(0.3, 0.01, 0.02), 0.075 / 0.775, 1e-12);
  std::string m = kSeries;
  m.replace(m.find("soft_fraction = 0.0"), 19, "soft_fraction = 0.3\nfraction_basis = \"volume\"");
  EXPECT_NEAR(read_dataset(dataset(m, kCsv)).series[0].protocol.soft_fraction, 0.3, 1e-12);  // equal sizes
}

TEST(Dataset, BadInputNamesFileLineAndColumn) {
  const std::string m = kSeries;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = m;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  struct Case {
    std::string manifest, csv, expect;
  };
  const Case cases[] = {
      {m, "sigma_v,sigma_h\n1,0.5\n2,1\n4,2\n", "srm0.csv:1: void_ratio: missing column"},
      {with("sigma_v = \"kPa\"", "sigma_v = \"psi\""), kCsv, "dataset.toml:10: series[0].columns.sigma_v: unknown unit \"psi\""},
      {m, "sigma_v,void_ratio,sigma_h\n1,0.30,0.5\n0.5,0.29,1.0\n4,0.27,2.1\n", "srm0.csv:3: sigma_v: not increasing"},
      {m, "sigma_v,void_ratio,sigma_h\n1,0.30,0.5\n2,nan,1.0\n4,0.27,2.1\n", "srm0.csv:3: void_ratio: NaN"},
      {m, "sigma_v,void_ratio,sigma_h\n1,0.30,0.5\n2,abc,1.0\n4,0.27,2.1\n", "srm0.csv:3: void_ratio: not a number"},
      {m, "sigma_v,void_ratio,sigma_h\n1,0.30\n", "srm0.csv:2: row: 2 cells"},
      // A repeated header name: the rows have more cells than distinct columns.
      {m, "sigma_v,void_ratio,sigma_h,sigma_h\n1,0.30,0.5\n2,0.29,1.0\n4,0.27,2.1\n", "srm0.csv:1: sigma_h: named twice"},
      {with("file = \"srm0.csv\"", "file = \"/dev/zero\""), kCsv, "/dev/zero: file: larger than 64 MiB"},
      {with("test = \"oedometer\"", "test = \"triaxial\""), kCsv, "series[0].test: \"triaxial\": the simulator runs only"},
      {with("width = 0.2", "width = 0.05"), kCsv, "series[0].width: narrower than 5 grain diameters"},
      {with("piston_speed = 0.01", "piston_speed = -1"), kCsv, "series[0].piston_speed: must be > 0"},
      {with("file = \"srm0.csv\"", "file = \"nothere.csv\""), kCsv, "nothere.csv: file: cannot read"},
      {with("columns = { sigma_v = \"kPa\", void_ratio = \"-\", sigma_h = \"kPa\" }", "columns = { sigma_v = \"kPa\" }"), kCsv,
       "series[0].columns: must state the unit of column void_ratio"},
      {with("name = \"srm0\"", "name = \"srm0\"\ncolour = \"red\""), kCsv, "series[0].colour: unknown key"},
      {"[dataset]\nname = \"x\"\n", kCsv, "series: no [[series]]"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.manifest, c.csv);
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected \"" << c.expect << "\", got \"" << e << "\"";
  }
}

TEST(Dataset, WrittenSeriesReadsBack) {
  const Dataset d = read_dataset(dataset(kSeries, kCsv));
  Series s = d.series[0];
  const std::string csv = series_csv(s);
  const std::string manifest = manifest_series_toml(s, "srm0.csv");
  const Dataset back = read_dataset(dataset(manifest, csv, "_back"));
  ASSERT_EQ(back.series[0].rows.size(), 3u);
  EXPECT_NEAR(back.series[0].rows[2].sigma_v, 4000, 1e-9);
  EXPECT_NEAR(back.series[0].rows[2].sigma_h, 2100, 1e-9);
  EXPECT_DOUBLE_EQ(back.series[0].protocol.piston_speed, 0.01);
}

// A creep stage: hold rows at the stress of the loading before them, with
// their time since the hold began (here in minutes, read in s), and the
// loading after it continuing above the hold's stress.
const char* kHoldCsv =
    "sigma_v,void_ratio,branch,time\n1,0.30,load,\n2,0.29,load,\n2,0.288,hold,0\n2.01,0.285,hold,0.5\n1.99,0.284,hold,2\n"
    "4,0.27,load,\n";

std::string hold_manifest() {
  std::string m = kSeries;
  const std::string from = "sigma_h = \"kPa\" }";
  m.replace(m.find(from), from.size(), "branch = \"-\", time = \"min\" }");
  return m;
}

TEST(Dataset, ReadsHoldRowsWithTheirTime) {
  const Series s = read_dataset(dataset(hold_manifest(), kHoldCsv)).series[0];
  ASSERT_EQ(s.rows.size(), 6u);
  EXPECT_TRUE(s.has_hold());
  EXPECT_EQ(s.rows[2].branch, Branch::hold);
  EXPECT_DOUBLE_EQ(s.rows[3].time, 30);   // 0.5 min
  EXPECT_DOUBLE_EQ(s.rows[4].time, 120);  // 2 min
  EXPECT_DOUBLE_EQ(s.rows[4].sigma_v, 1990);
  EXPECT_EQ(s.rows[5].branch, Branch::load);
  // Written and read back: the hold rows keep their branch and time (in s).
  const Series back = read_dataset(dataset(manifest_series_toml(s, "srm0.csv"), series_csv(s), "_back")).series[0];
  ASSERT_EQ(back.rows.size(), 6u);
  EXPECT_EQ(back.rows[4].branch, Branch::hold);
  EXPECT_NEAR(back.rows[4].time, 120, 1e-9);
  EXPECT_NEAR(back.rows[5].sigma_v, 4000, 1e-9);
}

TEST(Dataset, BadHoldRowsAreNamed) {
  const std::string m = hold_manifest();
  const std::string head = "sigma_v,void_ratio,branch,time\n1,0.30,load,\n2,0.29,load,\n";
  struct Case {
    std::string manifest, csv, expect;
  };
  std::string no_time = m;
  no_time.replace(no_time.find(", time = \"min\""), 14, "");
  std::string bad_unit = m;
  bad_unit.replace(bad_unit.find("\"min\""), 5, "\"days\"");
  const Case cases[] = {
      {no_time, "sigma_v,void_ratio,branch\n1,0.30,load\n2,0.29,load\n2,0.28,hold\n", "srm0.csv:4: time: a hold row needs the time"},
      {bad_unit, kHoldCsv, "series[0].columns.time: unknown unit \"days\" (s, min or h)"},
      {m, head + "2,0.288,hold,1\n2,0.285,hold,0.5\n", "srm0.csv:5: time: not increasing along the hold"},
      {m, head + "2,0.288,hold,-1\n", "srm0.csv:4: time: must be >= 0"},
      {m, head + "2,0.288,hold,0\n2.1,0.285,hold,1\n", "srm0.csv:5: sigma_v: a hold keeps its stress"},
      {m, head + "3,0.288,hold,0\n", ""},  // above the last loading row: the hold's stress was reached between rows
      {m, head + "1.5,0.288,hold,0\n", "srm0.csv:4: branch: a hold follows loading to its stress"},
      {m, head + "2,0.288,hold,0\n1.8,0.287,load,\n", "srm0.csv:5: sigma_v: not increasing along the loading branch"},
      {m, head + "2,0.288,hold,x\n", "srm0.csv:4: time: not a number"},
      {m, head + "2,0.288,creep,0\n", "srm0.csv:4: branch: \"creep\": must be load, unload or hold"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.manifest, c.csv);
    if (c.expect.empty()) EXPECT_EQ(e, "") << c.csv;
    else EXPECT_NE(e.find(c.expect), std::string::npos) << "expected \"" << c.expect << "\", got \"" << e << "\"";
  }
}

}  // namespace
}  // namespace sg
