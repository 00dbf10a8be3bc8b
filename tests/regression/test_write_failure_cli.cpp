// Issue 9, output safety: a write that fails for real (a full disk) is one
// `error:` line and a non-zero exit, leaves no half-written file under any
// name, and leaves every earlier output of the run as it was, so the run
// can go on (--resume) once there is room again.
//
// The failure is made without root or a mount: the command runs in a child
// with RLIMIT_FSIZE lowered and SIGXFSZ ignored, so write(2) past the limit
// fails with EFBIG ("File too large") exactly where a full disk fails with
// ENOSPC. The limit is half the smallest file of the kind that must fail,
// and above every file that must still be written.
#include "core/deposition.hpp"
#include "core/snapshot.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;
using sg::test::CliResult;
using sg::test::run_cli;

// ctest runs the tests side by side: one directory per test, emptied when
// the test starts (a run directory must not exist yet).
fs::path test_dir() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return fs::temp_directory_path() / "softgrain_write_failure" / test;
}

class WriteFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(test_dir());
    fs::create_directories(test_dir());
  }
};

std::string tmp(const std::string& name) { return (test_dir() / name).string(); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file under dir (relative path -> bytes).
std::map<std::string, std::string> tree(const std::string& dir) {
  std::map<std::string, std::string> t;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).string()] = slurp(e.path().string());
  return t;
}

// Files whose name says they were left half-made (NAME.tmp, OUT.tmp-PID).
int leftovers(const std::string& dir) {
  int n = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    n += e.path().filename().string().find(".tmp") != std::string::npos;
  return n;
}

std::uintmax_t smallest_with(const std::string& dir, const std::string& ext) {
  std::uintmax_t s = UINTMAX_MAX;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) s = std::min(s, e.file_size());
  return s;
}

// softgrain ARGS with no file allowed to grow past `bytes` (stdout and
// stderr go through a pipe, which the limit does not touch).
CliResult run_cli_file_limit(const std::string& args, rlim_t bytes) {
  int fd[2];
  if (pipe(fd) != 0) return {-1, "pipe failed"};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fd[1], 1);
    dup2(fd[1], 2);
    close(fd[0]);
    close(fd[1]);
    rlimit lim{};
    getrlimit(RLIMIT_FSIZE, &lim);
    lim.rlim_cur = bytes;  // soft limit only: no privilege needed
    signal(SIGXFSZ, SIG_IGN);  // kept across exec: write(2) returns EFBIG instead of a kill
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(120);
    const std::string cmd = std::string(SOFTGRAIN_BINARY) + " " + args;
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fd[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

// The report of a failed write: exactly one line, an error: line naming the
// system's reason, and no HDF5 error-stack dump.
void expect_one_error_line(const CliResult& r, const std::string& names, int code = 1) {
  EXPECT_EQ(r.code, code) << r.out;
  int lines = 0, errors = 0;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) {
    ++lines;
    if (l.rfind("error: ", 0) == 0) {
      ++errors;
      EXPECT_NE(l.find(names), std::string::npos) << l;
      EXPECT_NE(l.find("File too large"), std::string::npos) << l;
    }
  }
  EXPECT_EQ(errors, 1) << r.out;
  EXPECT_EQ(lines, 1) << r.out;
}

// 6 grains, 0.02 s (not at rest yet: exit 4), a checkpoint every 5 ms and
// snapshots only first and last: a resume's first write is a checkpoint.
std::string config() {
  const std::string path = tmp("run.toml");
  std::ofstream(path) << "[run]\nmax_time = 0.02\ncheckpoint_interval = 0.005\n"
                         "[box]\nwidth = 0.3\nheight = 0.3\n[grains]\ncount = 6\ndisk_fraction = 0.34\n";
  return path;
}

std::string deposit(const std::string& name) {
  const std::string dir = tmp(name);
  const CliResult r = run_cli("deposit " + config() + " -o " + dir + " -q --force");
  EXPECT_EQ(r.code, 4) << r.out;  // run.max_time before equilibrium
  return dir;
}

// A disk already full: found by the run directory's probe, before any step
// (exit 2, as an unwritable directory), and nothing is left in it.
TEST_F(WriteFailure, DepositOnAFullDiskStopsBeforeTheRun) {
  const std::string dir = tmp("full");
  const CliResult r = run_cli_file_limit("deposit " + config() + " -o " + dir + " -q", 0);
  expect_one_error_line(r, "output directory is not writable", 2);
  EXPECT_TRUE(tree(dir).empty());
}

TEST_F(WriteFailure, DepositReportsTheFirstSnapshotAndKeepsConfig) {
  const std::string ref = deposit("reference");
  const std::uintmax_t limit = smallest_with(ref, ".h5") / 2;
  ASSERT_LT(fs::file_size(ref + "/config.toml"), limit);  // config.toml must still be written
  const std::string dir = tmp("full");
  const CliResult r = run_cli_file_limit("deposit " + config() + " -o " + dir + " -q", limit);
  expect_one_error_line(r, "snapshots/snap_00000.h5");
  EXPECT_EQ(leftovers(dir), 0);
  const auto t = tree(dir);
  ASSERT_EQ(t.size(), 1u) << "only config.toml was written before the failure";
  EXPECT_EQ(t.at("config.toml"), slurp(ref + "/config.toml"));
}

TEST_F(WriteFailure, ResumeOnAFullDiskKeepsTheRunAndResumesLater) {
  const std::string dir = deposit("run");
  std::string cfg = slurp(dir + "/config.toml");
  const std::size_t k = cfg.find("max_time = 0.02");
  ASSERT_NE(k, std::string::npos) << cfg;
  cfg.replace(k, 15, "max_time = 0.04");  // the one key a resume may change
  std::ofstream(dir + "/config.toml", std::ios::binary | std::ios::trunc) << cfg;
  const auto before = tree(dir);
  ASSERT_GE(before.size(), 6u);  // config, summary, series, final, 2 snapshots, checkpoints
  const std::uintmax_t limit = smallest_with(dir, ".h5") / 2;
  const CliResult r = run_cli_file_limit("deposit --resume " + dir + " -q", limit);
  expect_one_error_line(r, "checkpoints/step_");
  EXPECT_EQ(leftovers(dir), 0);
  EXPECT_TRUE(tree(dir) == before) << "an earlier output changed or a new file was left";
  // Room again: the run goes on from its newest checkpoint to the new end.
  const CliResult again = run_cli("deposit --resume " + dir + " -q");
  EXPECT_TRUE(again.code == 0 || again.code == 4) << again.out;
  const std::string sum = slurp(dir + "/summary.json");
  const std::size_t at = sum.find("\"simulated_time_s\": ");
  ASSERT_NE(at, std::string::npos) << sum;
  EXPECT_GE(std::strtod(sum.c_str() + at + 20, nullptr), 0.04 - 1e-9);  // to the new run.max_time [s]
}

TEST_F(WriteFailure, AnalyzeForceOnAFullDiskKeepsTheOldOutput) {
  const std::string run = deposit("run");
  const std::string out = tmp("analysis");
  const std::string args = "analyze " + run + "/final.h5 -o " + out;
  ASSERT_EQ(run_cli(args).code, 0);
  const auto before = tree(out);
  std::uintmax_t largest = 0;
  for (const auto& [name, bytes] : before) largest = std::max<std::uintmax_t>(largest, bytes.size());
  const CliResult r = run_cli_file_limit(args + " --force", largest / 2);
  expect_one_error_line(r, "cannot write");
  EXPECT_TRUE(tree(out) == before) << "the earlier analysis changed";
  EXPECT_EQ(leftovers(fs::path(out).parent_path().string()), 0) << "a staging directory was left";
}

// The snapshot writer on its own, replacing a file of the same name (as
// final.h5 on a resumed run): the old file stays whole, no temp file is left.
TEST_F(WriteFailure, SnapshotOverwriteKeepsTheOldFile) {
  sg::DepositionConfig c;
  c.box_width = c.box_height = 0.3;
  c.count = 6;
  c.disk_fraction = 0.34;
  const sg::World w = sg::build_deposition(c);
  const std::string path = tmp("state.h5");
  sg::write_snapshot(w, path);
  const std::string old = slurp(path);
  int fd[2];
  ASSERT_EQ(pipe(fd), 0);
  const pid_t pid = fork();
  if (pid == 0) {  // the child only writes: no OpenMP, no test framework
    close(fd[0]);
    rlimit lim{};
    getrlimit(RLIMIT_FSIZE, &lim);
    lim.rlim_cur = old.size() / 2;
    signal(SIGXFSZ, SIG_IGN);
    setrlimit(RLIMIT_FSIZE, &lim);
    std::string what = "no error";
    try {
      sg::write_snapshot(w, path);
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    (void)!write(fd[1], what.data(), what.size());
    _exit(0);
  }
  close(fd[1]);
  std::string what;
  char buf[512];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) what.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_NE(what.find("File too large"), std::string::npos) << what;
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_EQ(slurp(path), old);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

}  // namespace
