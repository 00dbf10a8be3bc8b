// Issue 9: malformed, truncated and hostile inputs to every reader the
// command line has (TOML configs, shape files, HDF5 snapshots and
// checkpoints, images) each end with a non-zero exit, one line
// "error: ..." and no run directory; never a crash or a hang.
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace {
namespace fs = std::filesystem;
using sg::test::run_cli;

std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_hostile", test_name() + "_" + name); }

std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = tmp(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `args` with OUT replaced by a fresh output path: a non-zero exit (2 unless
// given), one line starting with "error: ", no output left behind.
void expect_rejected(const std::string& what, const std::string& args_with_out, int code = 2) {
  const std::string out = tmp("out");
  fs::remove_all(out);
  std::string args = args_with_out;
  args.replace(args.find("OUT"), 3, out);
  const sg::test::CliResult r = run_cli(args);
  EXPECT_EQ(r.code, code) << what << ": " << r.out;
  EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << what << ": " << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << what << ": " << r.out;
  EXPECT_FALSE(fs::exists(out)) << what << ": a rejected input must not leave an output directory";
}

void expect_bad_config(const std::string& what, const std::string& body) {
  const std::string cfg = write("config.toml", body);
  expect_rejected(what, "deposit " + cfg + " -o OUT -q");
}

TEST(HostileInput, Configs) {
  const std::vector<std::pair<std::string, std::string>> corpus = {
      {"binary garbage", random_bytes(4096, 1)},
      {"NUL bytes", std::string("[run]\nseed = 1\0\0\0", 16)},
      {"truncated value", "[grains]\ncount = "},
      {"truncated table header", "[gra"},
      {"unterminated string", "[run]\nseed = \"abc\n"},
      {"integer overflow", "[grains]\ncount = 99999999999999999999999\n"},
      {"grain count beyond int", "[grains]\ncount = 3000000000\n"},
      {"absurd grain count", "[box]\nwidth = 1e6\nheight = 1e6\n[grains]\ncount = 2000000\n"},
      {"nan", "[run]\nmax_time = nan\n"},
      {"inf", "[run]\nmax_time = inf\n"},
      {"negative zero interval", "[run]\noutput_interval = -0.0\n"},
      {"deep nesting", "x = " + std::string(100000, '[') + std::string(100000, ']') + "\n"},
      {"megabyte key", std::string(1 << 20, 'k') + " = 1\n"},
      {"table as value", "run = 5\n"},
      {"array of tables", "[[grains]]\ncount = 3\n"},
      {"duplicate key", "[grains]\ncount = 3\ncount = 4\n"},
      {"invalid UTF-8", "[grains]\nshapes = [\"\xff\xfe\"]\n"},
      {"wrong type in array", "[grains]\nshapes = [1, 2]\n"},
      {"negative checkpoint interval", "[run]\ncheckpoint_interval = -1\n"},
  };
  for (const auto& [what, body] : corpus) expect_bad_config(what, body);
}

TEST(HostileInput, ConfigPathIsADirectoryOrMissing) {
  const std::string dir = tmp("a_directory");
  fs::create_directories(dir);
  expect_rejected("directory", "deposit " + dir + " -o OUT -q");
  expect_rejected("missing", "deposit " + tmp("no_such.toml") + " -o OUT -q");
}

TEST(HostileInput, ShapeFiles) {
  const std::vector<std::pair<std::string, std::string>> corpus = {
      {"garbage", random_bytes(2000, 2)},
      {"empty", ""},
      {"no vertices", "[shape]\nname = \"x\"\nunits = \"m\"\n"},
      {"two vertices", "[shape]\nname = \"x\"\nunits = \"m\"\nvertices = [[0.0, 0.0], [0.01, 0.0]]\n"},
      {"bow tie", "[shape]\nname = \"x\"\nunits = \"m\"\nvertices = [[0.0, 0.0], [0.02, 0.02], [0.02, 0.0], [0.0, 0.02]]\n"},
      {"nan vertex", "[shape]\nname = \"x\"\nunits = \"m\"\nvertices = [[0.0, 0.0], [nan, 0.0], [0.0, 0.02]]\n"},
      {"degenerate", "[shape]\nname = \"x\"\nunits = \"m\"\nvertices = [[0.0, 0.0], [0.01, 0.0], [0.02, 0.0]]\n"},
      {"truncated", "[shape]\nname = \"x\"\nunits = \"m\"\nvertices = [[0.0, 0.0], [0.02, 0.0], [0.0"},
  };
  for (const auto& [what, body] : corpus) {
    const std::string shape = write("shape.toml", body);
    expect_bad_config("shape file: " + what, "[grains]\ncount = 4\nshapes = [\"" + shape + "\"]\n");
  }
}

// A real snapshot and checkpoint to cut and damage.
struct RealRun {
  std::string dir;
  RealRun() : dir(sg::test::temp_file("softgrain_hostile", "real_run")) {
    const std::string cfg = sg::test::temp_file("softgrain_hostile", "real_run.toml");
    std::ofstream(cfg) << "[run]\nmax_time = 0.02\n[box]\nwidth = 0.3\nheight = 0.3\n[grains]\ncount = 6\n";
    run_cli("deposit " + cfg + " -o " + dir + " --force -q");
  }
};
const RealRun& real_run() {
  static const RealRun r;
  return r;
}

TEST(HostileInput, Snapshots) {
  const std::string snap = slurp(real_run().dir + "/final.h5");
  ASSERT_GT(snap.size(), 1000u);
  const std::string ckpt_dir = real_run().dir + "/checkpoints";
  ASSERT_TRUE(fs::exists(ckpt_dir));
  const std::string ckpt = fs::directory_iterator(ckpt_dir)->path().string();
  std::string flipped = snap;
  for (std::size_t k = 0; k < 64; ++k) flipped[k * 7] = static_cast<char>(~flipped[k * 7]);
  const std::vector<std::pair<std::string, std::string>> corpus = {
      {"garbage", random_bytes(5000, 3)},
      {"empty", ""},
      {"half a snapshot", snap.substr(0, snap.size() / 2)},
      {"the first 600 bytes", snap.substr(0, 600)},
      {"damaged superblock", flipped},
      {"a checkpoint, not a snapshot", slurp(ckpt)},
  };
  for (const auto& [what, bytes] : corpus) {
    const std::string f = write("input.h5", bytes);
    expect_rejected("snapshot: " + what, "pores " + f + " -o OUT");
  }
}

TEST(HostileInput, Images) {
  // The signature and the start of an IHDR chunk, cut before its end (the
  // length from the array: ASan caught a fixed 33 reading past it).
  static const char header[] = "\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\x10\0\0\0\x10\0\x08\0\0\0\0";
  const std::string png_header(header, sizeof header - 1);
  const std::vector<std::pair<std::string, std::string>> corpus = {
      {"garbage", random_bytes(3000, 4)},
      {"empty", ""},
      {"truncated PNG", png_header},
  };
  for (const auto& [what, bytes] : corpus) {
    const std::string f = write("input.png", bytes);
    expect_rejected("image: " + what, "pores " + f + " --px-per-mm 10 -o OUT");
  }
}

// Resume of a run whose only checkpoint is garbage: one line, exit 2.
TEST(HostileInput, CheckpointsOfAResume) {
  const std::string dir = tmp("run");
  fs::remove_all(dir);
  fs::create_directories(dir + "/checkpoints");
  fs::copy_file(real_run().dir + "/config.toml", dir + "/config.toml");
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"step_000000000100.h5", random_bytes(8000, 5)}, {"step_000000000200.h5", ""}})
    std::ofstream(dir + "/checkpoints/" + name, std::ios::binary) << bytes;
  const sg::test::CliResult r = run_cli("deposit --resume " + dir + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("no readable checkpoint"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

// The output directory: a path below a regular file cannot be created,
// a regular file is no directory; both are found before the run starts.
TEST(OutputSafety, UnusableOutputPathIsAnErrorBeforeTheRun) {
  const std::string cfg = write("ok.toml", "[run]\nmax_time = 0.01\n[box]\nwidth = 0.3\nheight = 0.3\n[grains]\ncount = 4\n");
  const std::string file = write("plain_file", "not a directory");
  for (const std::string& out : {file + "/run", file}) {
    const sg::test::CliResult r = run_cli("deposit " + cfg + " -o " + out + " -q");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(r.out.rfind("error: " + out + ": ", 0), 0u) << r.out;
    EXPECT_EQ(slurp(file), "not a directory");
  }
}

}  // namespace
