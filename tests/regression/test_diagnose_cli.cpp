// `softgrain diagnose` on bad input (issue 7): one error line naming the
// file, line and key or column, exit 2, and no output directory.
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace sg::test {
namespace {

const char* kManifest = R"([[series]]
name = "a"
file = "a.csv"
piston_speed = 0.01
width = 0.16
height = 0.16
diameter = 0.02
columns = { sigma_v = "kPa", void_ratio = "-" }

[[series]]
name = "b"
file = "a.csv"
piston_speed = 0.01
width = 0.16
height = 0.16
diameter = 0.02
columns = { sigma_v = "kPa", void_ratio = "-" }
)";

const char* kCsv = "sigma_v,void_ratio\n1,0.3\n2,0.29\n4,0.27\n";

struct Files {
  std::string manifest, model, out;
};

// d: one directory per test (ctest runs the tests of this file side by side).
Files setup(const std::string& model_text, const std::string& csv = kCsv, const std::string& d = "sg_diagnose_cli",
            const std::string& manifest = kManifest) {
  write_temp_file(d, "a.csv", csv);
  write_temp_file(d, "base.toml", "[grains]\nrigid_shape = \"disk\"\n");
  Files f{write_temp_file(d, "dataset.toml", manifest), write_temp_file(d, "model.toml", model_text), temp_file(d, "out")};
  std::filesystem::remove_all(f.out);
  return f;
}

void expect_one_error(const Files& f, const std::string& expect) {
  const CliResult r = run_cli("diagnose " + f.manifest + " --model " + f.model + " -o " + f.out + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find(expect), std::string::npos) << "expected \"" << expect << "\" in: " << r.out;
  EXPECT_FALSE(std::filesystem::exists(f.out)) << "output directory created on bad input";
}

const char* kModel = "[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kn\" = [1e8, 1e9]\n[calibration]\nseries = [\"a\"]\n";

TEST(DiagnoseCli, BadModelOrDataStopsBeforeAnythingRuns) {
  expect_one_error(setup(std::string(kModel) + "[diagnose]\ncandidates = [\"magic\"]\n"),
                   "model.toml:8: diagnose.candidates: unknown mechanism \"magic\"");
  expect_one_error(setup("[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kn\" = [1e9, 1e8]\n[calibration]\nseries = [\"a\"]\n"),
                   "free.contact.kn: high bound must be above the low bound");
  expect_one_error(setup("[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kkn\" = [1e8, 1e9]\n[calibration]\nseries = [\"a\"]\n"),
                   "base.toml: contact.kkn: unknown key");
  expect_one_error(setup("[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kn\" = [1e8, 1e9]\n[calibration]\nseries = [\"zz\"]\n"),
                   "calibration.series: no series \"zz\"");
  expect_one_error(setup(std::string(kModel) + "[diagnose]\nreplicate = 1\n"),
                   "model.toml:8: diagnose.replicate: expected true or false");
  expect_one_error(setup(kModel, "sigma_v,void_ratio\n1,0.3\n2,NaN\n4,0.27\n"), "a.csv:3: void_ratio: NaN");
  expect_one_error(setup("[model]\nconfig = \"nothere.toml\"\n"), "model.config: not found");
}

// The format allows any sequence of branches; the diagnosis simulates one
// unload-reload cycle, so a series may end with one unloading branch below
// its largest loading stress, and anything else is named before a run.
TEST(DiagnoseCli, UnloadingTheSimulatorCannotRunIsNamed) {
  std::string manifest = kManifest;
  for (std::size_t at = 0; (at = manifest.find("void_ratio = \"-\" }", at)) != std::string::npos; at += 10)
    manifest.replace(at, 18, "void_ratio = \"-\", branch = \"-\" }");
  const std::string d = "sg_diagnose_cli_branch";
  expect_one_error(setup(kModel, "sigma_v,void_ratio,branch\n1,0.3,load\n4,0.27,load\n2,0.275,unload\n3,0.274,load\n", d, manifest),
                   "a.csv:5: branch: a reload after unloading is not simulated");
  expect_one_error(setup(kModel, "sigma_v,void_ratio,branch\n1,0.3,load\n4,0.27,load\n5,0.27,unload\n", d, manifest),
                   "a.csv:4: sigma_v: the unloading branch must start below the largest loading stress");
  // One hold, on the loading branch.
  for (std::size_t at = 0; (at = manifest.find("branch = \"-\" }", at)) != std::string::npos; at += 10)
    manifest.replace(at, 14, "branch = \"-\", time = \"s\" }");
  const std::string head = "sigma_v,void_ratio,branch,time\n1,0.3,load,\n2,0.29,load,\n2,0.288,hold,0\n2,0.287,hold,1\n";
  expect_one_error(setup(kModel, head + "4,0.27,load,\n4,0.269,hold,0\n", d, manifest),
                   "a.csv:7: branch: one hold on the loading branch is simulated");
  expect_one_error(setup(kModel, head + "1,0.29,unload,\n1,0.289,hold,0\n", d, manifest), "a.csv:7: branch: a hold follows loading");
}

// The example of docs/user_guide.md section 7 reads and checks without error
// (--check runs nothing and creates nothing); bad input still fails --check.
TEST(DiagnoseCli, ExampleDatasetAndModelPassTheCheck) {
  const std::string ex = SOFTGRAIN_SOURCE_DIR "/data/examples/diagnose/";
  const CliResult r = run_cli("diagnose " + ex + "dataset.toml --model " + ex + "model.toml --check");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("3 series, 2 for calibration; inputs are valid"), std::string::npos) << r.out;
  const Files f = setup(kModel, "sigma_v,void_ratio\n1,0.3\n2,NaN\n4,0.27\n", "sg_diagnose_cli_check");
  const CliResult bad = run_cli("diagnose " + f.manifest + " --model " + f.model + " --check");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("a.csv:3: void_ratio: NaN"), std::string::npos) << bad.out;
}

// The deformable-rubber extension takes its rubber's EFG numerics from the
// baseline config; left at the defaults they are likely not the data's
// (session 22: an undamped default rubber mimicked a wrong rigid shape), so
// the diagnosis warns, on --check too, and stays valid (exit 0).
TEST(DiagnoseCli, DeformableRubberOnDefaultNumericsIsWarned) {
  const std::string d = "sg_diagnose_cli_warn";
  const Files f = setup(std::string(kModel) + "[diagnose]\ncandidates = [\"deformable_rubber\"]\n", kCsv, d);
  const CliResult r = run_cli("diagnose " + f.manifest + " --model " + f.model + " --check");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + temp_file(d, "base.toml") + ": grains.soft: E, node_spacing, damping not set"),
            std::string::npos)
      << r.out;
  write_temp_file(d, "base.toml", "[grains]\nrigid_shape = \"disk\"\n[grains.soft]\nE = 2e6\nnode_spacing = 0.005\ndamping = 200\n");
  const CliResult stated = run_cli("diagnose " + f.manifest + " --model " + f.model + " --check");
  EXPECT_EQ(stated.code, 0) << stated.out;
  EXPECT_EQ(stated.out.find("warning"), std::string::npos) << stated.out;
}

// A model too soft for the measured stresses: its runs stop at the
// penetration bound (exit 3) part way up. The curve each wrote up to the
// stop is compared; the rows beyond are charged 0.5 (docs/discrepancy.md),
// so the calibration RMSE lies between the reached rows' misfit and 0.5,
// and the report counts the rows reached. About 15 soft discs, 4 evaluations.
TEST(DiagnoseCli, AStoppedRunIsComparedUpToWhereItStopped) {
  const std::string d = "sg_diagnose_cli_stopped";
  std::string manifest = kManifest;
  for (std::size_t at = 0; (at = manifest.find("width = 0.16\nheight = 0.16", at)) != std::string::npos; at += 10)
    manifest.replace(at, 26, "width = 0.10\nheight = 0.06");
  const Files f = setup("[model]\nconfig = \"soft.toml\"\n[free]\n\"contact.kn\" = [5e6, 1e7]\n[calibration]\nseries = [\"a\"]\n"
                        "[diagnose]\ncandidates = []\nsamples = 1\nmax_evaluations = 4\n",
                        "sigma_v,void_ratio\n1,0.30\n2,0.28\n5,0.24\n20,0.15\n100,0.05\n400,0.02\n", d, manifest);
  write_temp_file(d, "soft.toml", "[grains]\nrigid_shape = \"disk\"\n[contact]\nkn = 1e7\nkt = 1e7\n[safety]\nmax_depth_fraction = 0.3\n");
  const CliResult r = run_cli("diagnose " + f.manifest + " --model " + f.model + " -o " + f.out + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream md(f.out + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  // No candidates listed: the baseline's fit and misfit alone, and a verdict
  // that does not claim a search for a cause.
  EXPECT_NE(text.find("**baseline only: no candidates listed"), std::string::npos) << text;
  EXPECT_EQ(text.find("no discrepancy found"), std::string::npos) << text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("\\| a \\| [^|]*\\| [^|]*\\| [^|]*\\| 6 \\(([0-9]) reached\\)"))) << text;
  const int reached = std::stoi(m[1].str());
  EXPECT_GE(reached, 2);  // the anchor row and at least one compared row
  EXPECT_LT(reached, 6);
  std::ifstream js(f.out + "/report.json");
  const std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  const std::size_t k = json.find("\"rmse_calibration\":");
  ASSERT_NE(k, std::string::npos) << json;
  const double rmse = std::strtod(json.c_str() + k + 19, nullptr);
  // 5 compared rows (the first is the anchor), 6 - reached of them charged 0.5.
  const double charged = 0.5 * std::sqrt((6.0 - reached) / 5.0);
  EXPECT_GE(rmse, charged);
  EXPECT_LT(rmse, charged + 0.2);
}

}  // namespace
}  // namespace sg::test
