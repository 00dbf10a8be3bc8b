// Issue 9 on the command line: SIGTERM in the middle of a deposition writes a
// checkpoint and exits 5, and `deposit --resume` then reaches the same final
// state (hash, time series) as the run that was never interrupted; a second
// signal exits at once and the resume still works from the checkpoint before.
#include "core/checkpoint.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace {
namespace fs = std::filesystem;
using sg::test::run_cli;

// ctest runs the tests side by side: every file is named after its test.
std::string tmp(const std::string& name) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return sg::test::temp_file("softgrain_resume_cli", test + "_" + name);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hash_of(const std::string& dir) {
  const std::string s = slurp(dir + "/summary.json");
  const std::size_t k = s.find("\"state_hash\"");
  return k == std::string::npos ? "" : s.substr(k, 40);
}

// 30 grains for 1 s (~33000 steps, ~2 s), a checkpoint every 0.02 s.
std::string config() {
  const std::string path = tmp("run.toml");
  std::ofstream(path) << "[run]\nseed = 5\nmax_time = 1.0\ncheckpoint_interval = 0.02\n"
                         "[box]\nwidth = 0.4\nheight = 0.6\n[grains]\ncount = 30\ndisk_fraction = 0.2\n";
  return path;
}

// softgrain COMMAND CONFIG -o DIR -q in the background, output to DIR.log;
// own_group: as a shell's job, in a process group of its own (pgid = pid).
pid_t spawn_softgrain(const std::string& command, const std::string& cfg, const std::string& dir,
                      bool own_group = false) {
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  if (own_group) {
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&at, 0);
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = dir + ".log";
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> args = {SOFTGRAIN_BINARY, command, cfg, "-o", dir, "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, SOFTGRAIN_BINARY, &fa, &at, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  return pid;
}

// Waits (no deadline asserted) until the run has written its first checkpoint.
bool wait_for_checkpoint(const std::string& dir, pid_t pid) {
  for (;;) {
    if (!sg::CheckpointStore(dir + "/checkpoints").files().empty()) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // ended before: cannot interrupt it
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

struct Reference {
  int code;
  std::string hash, series;
};

const Reference& reference() {
  static const Reference r = [] {
    const std::string dir = tmp("straight");
    fs::remove_all(dir);
    const sg::test::CliResult c = run_cli("deposit " + config() + " -o " + dir + " -q");
    return Reference{c.code, hash_of(dir), slurp(dir + "/timeseries.csv")};
  }();
  return r;
}

void expect_resume_matches(const std::string& dir) {
  const sg::test::CliResult r = run_cli("deposit --resume " + dir + " -q");
  EXPECT_EQ(r.code, reference().code) << r.out;
  EXPECT_FALSE(reference().hash.empty());
  EXPECT_EQ(hash_of(dir), reference().hash);
  EXPECT_TRUE(slurp(dir + "/timeseries.csv") == reference().series) << "timeseries.csv differs";
}

TEST(ResumeCli, SigtermThenResumeEqualsTheUninterruptedRun) {
  ASSERT_TRUE(reference().code == 0 || reference().code == 4);
  const std::string dir = tmp("term");
  fs::remove_all(dir);
  const pid_t pid = spawn_softgrain("deposit", config(), dir);
  ASSERT_TRUE(wait_for_checkpoint(dir, pid)) << "the run ended before it could be interrupted";
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 5) << slurp(dir + ".log");
  const std::string log = slurp(dir + ".log");
  EXPECT_EQ(log.rfind("stopped: interrupted by signal 15 at step ", 0), 0u) << log;
  EXPECT_NE(log.find("--resume " + dir), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dir + "/timeseries.csv"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json")) << "an interrupted run has no summary yet";
  expect_resume_matches(dir);
}

// SIGINT then SIGTERM: the second one ends the process at once (128 + 15 or
// 128 + 2, whichever the kernel delivers second), possibly in the middle of
// a checkpoint; the resume uses the newest complete one.
TEST(ResumeCli, ASecondSignalExitsAtOnceAndTheRunStillResumes) {
  ASSERT_TRUE(reference().code == 0 || reference().code == 4);
  const std::string dir = tmp("twice");
  fs::remove_all(dir);
  const pid_t pid = spawn_softgrain("deposit", config(), dir);
  ASSERT_TRUE(wait_for_checkpoint(dir, pid)) << "the run ended before it could be interrupted";
  kill(pid, SIGINT);
  kill(pid, SIGTERM);
  const int code = wait_exit(pid);
  EXPECT_TRUE(code == 128 + SIGTERM || code == 128 + SIGINT) << code << ": " << slurp(dir + ".log");
  expect_resume_matches(dir);
}

// `softgrain sweep` stopped by SIGTERM to its own process only (as `kill PID`
// sends it): it starts no further run, forwards one SIGTERM to its running
// runs, which checkpoint, and exits 5 with the command that continues it;
// `--resume` then continues the run (not afresh: its log would say so) to
// the straight deposition's end, bit for bit.
TEST(ResumeCli, SigtermStopsASweepAndResumeFinishesItsRunExactly) {
  ASSERT_TRUE(reference().code == 0 || reference().code == 4);
  const std::string sweep = tmp("sweep.toml"), out = tmp("sweep");
  std::ofstream(sweep) << "[sweep]\nbase = \"" << config() << "\"\nseeds = [5]\n[grid]\n\"contact.mu\" = [0.5]\n";
  fs::remove_all(out);
  const std::string run = out + "/runs/mu0.5_seed5";
  const pid_t pid = spawn_softgrain("sweep", sweep, out);
  ASSERT_TRUE(wait_for_checkpoint(run + "/deposit", pid)) << "the run ended before it could be interrupted";
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 5) << slurp(out + ".log");
  EXPECT_NE(slurp(out + ".log").find("continue it with `softgrain sweep " + sweep + " -o " + out + " --resume`"),
            std::string::npos)
      << slurp(out + ".log");
  EXPECT_EQ(slurp(run + "/deposit.log").rfind("stopped: interrupted by signal 15 at step ", 0), 0u);
  EXPECT_FALSE(fs::exists(out + "/sweep.csv")) << "a stopped sweep writes no partial tables";
  const sg::test::CliResult r = run_cli("sweep " + sweep + " -o " + out + " --resume -q");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(run + "/deposit.log").find("cannot continue"), std::string::npos) << slurp(run + "/deposit.log");
  EXPECT_EQ(hash_of(run + "/deposit"), reference().hash);  // run.seed 5, mu 0.5: the reference's config
  EXPECT_TRUE(slurp(run + "/deposit/timeseries.csv") == reference().series) << "timeseries.csv differs";
}

// Ctrl-C at a terminal: SIGINT to the sweep's whole process group. The runs
// are in groups of their own, so each gets the one SIGTERM the sweep sends
// on, not a second signal that would end it before its checkpoint.
TEST(ResumeCli, CtrlCOfASweepLeavesEachRunACheckpoint) {
  const std::string sweep = tmp("sweep.toml"), out = tmp("sweep");
  std::ofstream(sweep) << "[sweep]\nbase = \"" << config() << "\"\nseeds = [5, 6]\njobs = 2\n";
  fs::remove_all(out);
  const pid_t pid = spawn_softgrain("sweep", sweep, out, true);
  for (const char* run : {"/runs/seed5", "/runs/seed6"})
    ASSERT_TRUE(wait_for_checkpoint(out + run + "/deposit", pid)) << "the runs ended before they could be interrupted";
  kill(-pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 5) << slurp(out + ".log");
  for (const char* run : {"/runs/seed5", "/runs/seed6"})
    EXPECT_EQ(slurp(out + run + "/deposit.log").rfind("stopped: interrupted by signal 15 at step ", 0), 0u) << run;
  const sg::test::CliResult r = run_cli("sweep " + sweep + " -o " + out + " --resume -q");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(hash_of(out + "/runs/seed5/deposit"), reference().hash);
}

// A fresh run into a directory reused with --force starts without the old
// run's checkpoints: the store keeps the newest two by step, and would
// otherwise drop each new one in favour of the old run's later steps.
TEST(ResumeCli, AForcedRerunDropsTheOldRunsCheckpoints) {
  const std::string dir = tmp("forced");
  fs::remove_all(dir);
  ASSERT_EQ(run_cli("deposit " + config() + " -o " + dir + " -q").code, reference().code);
  const std::string shorter = tmp("short.toml");
  std::ofstream(shorter) << "[run]\nseed = 5\nmax_time = 0.1\ncheckpoint_interval = 0.02\n"
                            "[box]\nwidth = 0.4\nheight = 0.6\n[grains]\ncount = 30\ndisk_fraction = 0.2\n";
  ASSERT_EQ(run_cli("deposit " + shorter + " -o " + dir + " -q --force").code, 4);  // no equilibrium by 0.1 s
  const std::vector<std::string> files = sg::CheckpointStore(dir + "/checkpoints").files();
  ASSERT_EQ(files.size(), 2u);
  for (const std::string& f : files) EXPECT_LT(f, dir + "/checkpoints/step_000000004000.h5") << f;  // 0.1 s: ~3300 steps
}

}  // namespace
