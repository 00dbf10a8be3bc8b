#pragma once
// Running the softgrain binary from a test: exit code and combined output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace sg::test {

struct CliResult {
  int code;
  std::string out;
};

inline CliResult run_cli(const std::string& args) {
  const std::string cmd = std::string(SOFTGRAIN_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

// A path in a per-suite scratch directory under the system temp directory.
inline std::string temp_file(const std::string& dir, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / dir;
  std::filesystem::create_directories(d);
  return (d / name).string();
}

// Writes `body` to temp_file(dir, name) and returns the path.
inline std::string write_temp_file(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string p = temp_file(dir, name);
  std::ofstream(p) << body;
  return p;
}

// 20 grains settled by `softgrain deposit` into temp_file(dir, name) (the
// oedometer tests' packing); each caller names its own directory, since
// ctest runs tests side by side. Returns the run directory.
inline std::string settled_packing(const std::string& dir, const std::string& name) {
  const std::string d = temp_file(dir, name);
  std::filesystem::remove_all(d);
  const std::string cfg = write_temp_file(dir, name + ".toml",
                                          "[run]\nmax_time = 1.5\n[box]\nwidth = 0.3\nheight = 0.4\n[grains]\ncount = 20\n"
                                          "[equilibrium]\nkinetic_ratio = 1e-4\nunbalanced_ratio = 0.05\n");
  run_cli("deposit " + cfg + " -o " + d + " -q");
  return d;
}

}  // namespace sg::test
