// Full-scale deposition + oedometer wall times (bench_fullscale.hpp).
#include "bench_fullscale.hpp"

#include "bench_process.hpp"

#include <cstdio>
#include <filesystem>

namespace sg::bench {
namespace {

// The string after "key": in a JSON text ("" if absent).
std::string json_string(const std::string& text, const std::string& key) {
  const std::size_t k = text.find("\"" + key + "\"");
  if (k == std::string::npos) return "";
  const std::size_t a = text.find('"', text.find(':', k) + 1);
  const std::size_t b = text.find('"', a + 1);
  return a == std::string::npos || b == std::string::npos ? "" : text.substr(a + 1, b - a - 1);
}

void mixture(const std::string& name, const std::string& work, std::vector<Row>& rows) {
  const std::string src = SOFTGRAIN_SOURCE_DIR "/tests/bench/";
  const std::string dep = work + "/" + name + "_deposit", oed = work + "/" + name + "_oedometer";
  std::printf("full scale %s: deposition into %s (tens of minutes)\n", name.c_str(), dep.c_str());
  std::fflush(stdout);
  const Proc d = run({SOFTGRAIN_BINARY, "deposit", src + "fullscale_" + name + ".toml", "-o", dep, "--force", "-q"},
                     work + "/" + name + "_deposit.log");
  const std::string dj = slurp(dep + "/summary.json");
  // rc 4: equilibrium not reached by run.max_time; the packing is still written.
  const bool dep_ok = (d.code == 0 || d.code == 4) && !dj.empty();
  rows.push_back({"fullscale_" + name + "_deposition", 2000, static_cast<long long>(json_value(dj, "steps")), d.seconds,
                  dep_ok ? fmt("rc %.0f; hull e %.4f, Z %.2f", d.code, json_value(dj, "hull", "void_ratio"),
                               json_value(dj, "z", "coordination"))
                         : "failed (rc " + std::to_string(d.code) + "), see " + name + "_deposit.log"});
  if (!dep_ok) return;
  std::printf("full scale %s: oedometer into %s\n", name.c_str(), oed.c_str());
  std::fflush(stdout);
  const Proc o = run({SOFTGRAIN_BINARY, "oedometer", src + "fullscale_oedometer.toml", "--packing", dep, "-o", oed,
                      "--force", "-q"},
                     work + "/" + name + "_oedometer.log");
  const std::string oj = slurp(oed + "/summary.json");
  rows.push_back({"fullscale_" + name + "_oedometer", 2000, static_cast<long long>(json_value(oj, "steps")), o.seconds,
                  o.code == 0 && !oj.empty()
                      ? "stop " + json_string(oj, "stop_reason") +
                            fmt(": sigma_v %.1f kPa, hull e %.4f, Z %.2f at t2", json_value(oj, "sigma_v_Pa", "t2") / 1e3,
                                json_value(oj, "void_ratio_hull", "t2"), json_value(oj, "z", "t2"))
                      : "failed (rc " + std::to_string(o.code) + "), see " + name + "_oedometer.log"});
  rows.push_back({"fullscale_" + name + "_total", 2000, 0, d.seconds + o.seconds, "deposition + oedometer wall time"});
}

}  // namespace

std::vector<Row> fullscale_rows(const std::string& work_dir, const std::string& which) {
  std::filesystem::create_directories(work_dir);
  std::vector<Row> rows;
  if (which.empty() || which == "srm0") mixture("srm0", work_dir, rows);
  if (which.empty() || which == "srm30") mixture("srm30", work_dir, rows);
  return rows;
}

}  // namespace sg::bench
