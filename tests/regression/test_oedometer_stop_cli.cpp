// Issue 9 for the oedometer: a blow-up stops it with a diagnosis (exit 3,
// one line, the time series so far kept), and SIGTERM stops it after the
// step with the record so far and a checkpoint (exit 5; `--resume`, tested
// for exactness in test_oedometer_resume.cpp).
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace {
namespace fs = std::filesystem;

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_oedometer_stop", name); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string packing(const std::string& test) {
  return sg::test::settled_packing("softgrain_oedometer_stop", test + "_packing");
}

TEST(OedometerStop, BlowUpIsDiagnosedAndTheSeriesKept) {
  const std::string pk = packing("blowup");
  ASSERT_TRUE(fs::exists(pk + "/final.h5"));
  const std::string cfg = sg::test::write_temp_file("softgrain_oedometer_stop", "tight.toml",
                                                    "[safety]\nmax_depth_fraction = 1e-7\n");
  const std::string out = tmp("tight");
  fs::remove_all(out);
  const sg::test::CliResult r = sg::test::run_cli("oedometer " + cfg + " --packing " + pk + " -o " + out + " -q");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(r.out.rfind("error: simulation stopped: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("penetration"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_TRUE(fs::exists(out + "/timeseries.csv"));
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
}

TEST(OedometerStop, SigtermKeepsTheRecordSoFar) {
  const std::string pk = packing("term");
  ASSERT_TRUE(fs::exists(pk + "/final.h5"));
  // A slow piston: the run lasts far longer than the test waits.
  const std::string cfg = sg::test::write_temp_file("softgrain_oedometer_stop", "slow.toml",
                                                    "[piston]\nvelocity = 0.001\n[stop]\nmax_time = 100\n");
  const std::string out = tmp("term"), log = tmp("term.log");
  fs::remove_all(out);
  std::vector<std::string> args = {SOFTGRAIN_BINARY, "oedometer", cfg, "--packing", pk, "-o", out, "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, SOFTGRAIN_BINARY, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  while (!fs::exists(out + "/snapshots/t1.h5")) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // some steps into the run
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << slurp(log);
  EXPECT_EQ(WEXITSTATUS(status), 5) << slurp(log);
  EXPECT_EQ(slurp(log).rfind("stopped: interrupted by signal 15 at step ", 0), 0u) << slurp(log);
  EXPECT_TRUE(fs::exists(out + "/timeseries.csv"));
  EXPECT_TRUE(fs::exists(out + "/snapshots/t2.h5"));
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  EXPECT_NE(slurp(log).find("continue with: softgrain oedometer --resume " + out), std::string::npos) << slurp(log);
  EXPECT_TRUE(fs::exists(out + "/packing/final.h5")) << "the run directory carries its packing";
  bool checkpoint = false;
  for (const auto& e : fs::directory_iterator(out + "/checkpoints")) checkpoint = checkpoint || e.path().extension() == ".h5";
  EXPECT_TRUE(checkpoint);
}

}  // namespace
