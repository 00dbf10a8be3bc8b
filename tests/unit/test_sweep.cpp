// The sweep (issue 4): grid expansion, config checks at the sweep file's
// lines, statistics over seeds, e_min/e_max, and the process pool that keeps
// one failed run from stopping the others.
#include "core/process_pool.hpp"
#include "core/sweep.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cmath>
#include <fstream>
#include <sstream>

namespace sg {
namespace {

std::string write(const std::string& name, const std::string& body) {
  return test::write_temp_file("softgrain_sweep_unit", name, body);
}

const std::string base_cfg =
    "[box]\nwidth = 0.4\nheight = 0.6\n[grains]\ncount = 20\ndiameter = 0.04\n[contact]\nmu = 0.3\n";

std::string sweep_file(const std::string& name, const std::string& body) {
  write(name + "_base.toml", base_cfg);
  return write(name + ".toml", "[sweep]\nbase = \"" + name + "_base.toml\"\n" + body);
}

TEST(SweepConfig, FullFactorialGridSeedsInnermost) {
  const SweepConfig s = read_sweep_config(sweep_file(
      "grid", "seeds = [4, 7]\n[grid]\n\"contact.mu\" = [0, 0.5]\n\"grains.soft_fraction\" = [0.0, 0.3, 0.5]\n"));
  const std::vector<SweepRun> runs = expand_sweep(s);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].name, "mu0_soft_fraction0_seed4");
  EXPECT_EQ(runs[1].name, "mu0_soft_fraction0_seed7");
  EXPECT_EQ(runs[3].name, "mu0_soft_fraction0.3_seed7");
  EXPECT_EQ(runs[11].name, "mu0.5_soft_fraction0.5_seed7");
  for (const SweepRun& r : runs) {
    EXPECT_DOUBLE_EQ(r.config.grain.mu, r.index[0] == 0 ? 0.0 : 0.5);
    const double soft[3] = {0, 0.3, 0.5};
    EXPECT_DOUBLE_EQ(r.config.soft_fraction, soft[r.index[1]]);
    EXPECT_EQ(static_cast<std::int64_t>(r.config.seed), r.seed);
    EXPECT_DOUBLE_EQ(r.config.box_width, 0.4);  // base value kept
    EXPECT_EQ(r.point, r.index[0] * 3 + r.index[1]);
  }
}

TEST(SweepConfig, ScaleOptionKeepsTheBoxShape) {
  const SweepConfig s = read_sweep_config(sweep_file("scale", "seeds = [1]\ngrains = 80\n[grid]\n\"contact.mu\" = [0.1]\n"));
  const std::vector<SweepRun> runs = expand_sweep(s);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].config.count, 80);
  EXPECT_NEAR(runs[0].config.box_width, 0.8, 1e-12);   // sqrt(80 / 20) = 2
  EXPECT_NEAR(runs[0].config.box_height, 1.2, 1e-12);
}

void expect_error(const std::string& name, const std::string& body, const std::string& fragment, int line) {
  const std::string f = sweep_file(name, body);
  try {
    read_sweep_config(f);
    FAIL() << "accepted: " << body;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), f) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
  }
}

TEST(SweepConfig, BadInputNamesTheSweepFileAndLine) {
  expect_error("typo", "[grid]\n\"contact.muu\" = [0, 1]\n", "grid.contact.muu", 4);
  expect_error("range", "[grid]\n\"contact.mu\" = [0, -1]\n", "must be >= 0", 4);
  expect_error("dup", "[grid]\n\"contact.mu\" = [0.5, 0.5]\n", "listed twice", 4);
  expect_error("empty", "[grid]\n\"contact.mu\" = []\n", "non-empty array", 4);
  expect_error("seeds", "seeds = [1, -2]\n", "non-negative integers", 3);
  expect_error("limits", "[grid]\n\"contact.mu\" = [0, 1]\n[limits]\nover = \"contact.kn\"\n", "not an axis", 6);
  expect_error("oedo", "[grid]\n\"contact.mu\" = [0, 1]\n[oedometer]\n", "needs [limits]", 5);
  expect_error("at", "[grid]\n\"contact.mu\" = [0, 1]\n[limits]\nover = \"contact.mu\"\n[oedometer]\nat = { \"contact.mu\" = 0.5 }\n",
               "not one of the axis values", 8);
  expect_error("box", "[grid]\n\"box.height\" = [0.6, 0.2]\n", "grid.box.height", 4);
}

// A result with known e_hull per run: mean, sample std and limits by hand.
TEST(SweepTables, MeansStdsAndLimitsOverSeeds) {
  const SweepConfig s = read_sweep_config(sweep_file(
      "tables", "seeds = [1, 2, 3]\n[grid]\n\"grains.soft_fraction\" = [0, 0.3]\n\"contact.mu\" = [0, 1]\n"
                "[limits]\nover = \"contact.mu\"\n"));
  SweepResult r;
  r.runs = expand_sweep(s);
  const double e[12] = {0.20, 0.22, 0.24, 0.40, 0.44, 0.48, 0.18, 0.19, 0.20, 0.30, 0.33, 0.36};
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    SweepOutcome o;
    o.code = 0;
    o.status = i == 5 ? "failed" : "ok";  // one failed run: left out of the statistics
    o.metrics = {{"equilibrium", 1}, {"e_hull", e[i]}};
    r.deposit.push_back(o);
  }
  std::istringstream csv(sweep_csv(s, r));
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("grains.soft_fraction,contact.mu,seeds,deposit_ok,e_hull_mean,e_hull_std,", 0), 0u) << header;
  std::vector<std::string> rows;
  while (std::getline(csv, row)) rows.push_back(row);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].rfind("0,0,3,3,0.22,0.02,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("0,1,3,2,0.42,0.02828427125,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[3].rfind("0.3,1,3,3,0.33,0.03,", 0), 0u) << rows[3];
  const std::vector<SweepLimits> l = sweep_limits(s, r);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_TRUE(l[0].valid);
  EXPECT_NEAR(l[0].e_min, 0.22, 1e-12);
  EXPECT_NEAR(l[0].e_max, 0.42, 1e-12);
  EXPECT_EQ(l[0].at_min, "0");
  EXPECT_EQ(l[0].at_max, "1");
  EXPECT_NEAR(l[1].e_min, 0.19, 1e-12);
  EXPECT_NEAR(l[1].e_max, 0.33, 1e-12);
  EXPECT_NE(runs_csv(s, r).find("mu1_seed3,0,1,3,failed"), std::string::npos);
}

TEST(ProcessPool, AFailedOrCrashedRunLeavesTheOthersAlone) {
  std::vector<ProcessTask> tasks;
  const std::string dir = test::temp_file("softgrain_sweep_unit", "");
  for (int i = 0; i < 6; ++i) {
    std::function<int()> body = [i] { return i; };
    if (i == 2) body = []() -> int { throw InputError("x.toml", 3, "k", "bad"); };
    // A crash: SIGKILL, which no sanitizer intercepts (ASan turns a SIGSEGV into exit 1).
    if (i == 4) body = []() -> int { std::raise(SIGKILL); return 0; };
    tasks.push_back({body, dir + "/task" + std::to_string(i) + ".log"});
  }
  int calls = 0;
  const std::vector<int> codes = run_processes(tasks, 2, [&](std::size_t, int) { ++calls; });
  EXPECT_EQ(calls, 6);
  EXPECT_EQ(codes, (std::vector<int>{0, 1, 2, 3, 128 + SIGKILL, 5}));
  std::ifstream log(dir + "/task2.log");
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, "error: x.toml:3: k: bad");
}

}  // namespace
}  // namespace sg
