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

}  // namespace
}  // namespace sg
