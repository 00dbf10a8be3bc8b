#include "bench_process.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace sg::bench {

Proc run(const std::vector<std::string>& argv, const std::string& log) {
  using clk = std::chrono::steady_clock;
  Proc p;
  const auto t0 = clk::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  p.seconds = std::chrono::duration<double>(clk::now() - t0).count();
  p.peak_mb = ru.ru_maxrss / 1024.0;
  p.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  p.out = slurp(log);
  return p;
}

double json_value(const std::string& text, const std::string& key, const std::string& within) {
  const std::size_t from = within.empty() ? 0 : text.find("\"" + within + "\"");
  if (from == std::string::npos) return NAN;
  const std::size_t k = text.find("\"" + key + "\"", from);
  if (k == std::string::npos) return NAN;
  return std::strtod(text.c_str() + text.find(':', k) + 1, nullptr);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fmt(const char* f, double a, double b, double c, double d, double e) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e);
  return buf;
}

}  // namespace sg::bench
