// Full-scale deposition + oedometer wall times (bench_fullscale.hpp).
#include "bench_fullscale.hpp"

#include "bench_process.hpp"
#include "core/oedometer_curves.hpp"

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

const std::string kSrc = SOFTGRAIN_SOURCE_DIR "/tests/bench/";

// Deposits tests/bench/fullscale_NAME.toml into work/NAME_deposit; false if it failed.
bool deposit(const std::string& name, const std::string& work, std::vector<Row>& rows) {
  const std::string dep = work + "/" + name + "_deposit";
  std::printf("full scale %s: deposition into %s (tens of minutes)\n", name.c_str(), dep.c_str());
  std::fflush(stdout);
  const Proc d = run({SOFTGRAIN_BINARY, "deposit", kSrc + "fullscale_" + name + ".toml", "-o", dep, "--force", "-q"},
                     work + "/" + name + "_deposit.log");
  const std::string dj = slurp(dep + "/summary.json");
  // rc 4: equilibrium not reached by run.max_time; the packing is still written.
  const bool ok = (d.code == 0 || d.code == 4) && !dj.empty();
  rows.push_back({"fullscale_" + name + "_deposition", 2000, static_cast<long long>(json_value(dj, "steps")), d.seconds,
                  ok ? fmt("rc %.0f; hull e %.4f, Z %.2f", d.code, json_value(dj, "hull", "void_ratio"),
                           json_value(dj, "z", "coordination"))
                     : "failed (rc " + std::to_string(d.code) + "), see " + name + "_deposit.log"});
  return ok;
}

// Presses the packing work/PACKING_deposit with tests/bench/CONFIG into
// work/RUN (row fullscale_RUN); false if it failed.
bool oedometer(const std::string& packing, const std::string& config, const std::string& run_name,
               const std::string& work, std::vector<Row>& rows) {
  const std::string dep = work + "/" + packing + "_deposit", oed = work + "/" + run_name;
  std::printf("full scale %s: oedometer (%s) into %s\n", packing.c_str(), config.c_str(), oed.c_str());
  std::fflush(stdout);
  const Proc o = run({SOFTGRAIN_BINARY, "oedometer", kSrc + config, "--packing", dep, "-o", oed, "--force", "-q"},
                     work + "/" + run_name + ".log");
  const std::string oj = slurp(oed + "/summary.json");
  const bool ok = o.code == 0 && !oj.empty();
  rows.push_back({"fullscale_" + run_name, 2000, static_cast<long long>(json_value(oj, "steps")), o.seconds,
                  ok ? "stop " + json_string(oj, "stop_reason") +
                           fmt(": sigma_v %.1f kPa, hull e %.4f, Z %.2f at t2", json_value(oj, "sigma_v_Pa", "t2") / 1e3,
                               json_value(oj, "void_ratio_hull", "t2"), json_value(oj, "z", "t2"))
                     : "failed (rc " + std::to_string(o.code) + "), see " + run_name + ".log"});
  return ok;
}

void mixture(const std::string& name, const std::string& work, std::vector<Row>& rows) {
  if (!deposit(name, work, rows)) return;
  const double dep_seconds = rows.back().seconds;
  if (!oedometer(name, "fullscale_oedometer.toml", name + "_oedometer", work, rows)) return;
  rows.push_back({"fullscale_" + name + "_total", 2000, 0, dep_seconds + rows.back().seconds,
                  "deposition + oedometer wall time"});
}

// Issue 4's quasi-static check at the paper's scale and speed: the packing
// of mixture `name` (deposited unless work/NAME_deposit holds one, as --only
// fullscale_NAME leaves it) pressed at 5 and at 2.5 cm/s; the row
// fullscale_quasistatic_NAME gives the largest |de|/e at equal sigma_v where
// the inertial number of the faster run is below 1e-3, and below that stress.
void quasi_static(const std::string& name, const std::string& work, std::vector<Row>& rows) {
  if (!std::filesystem::exists(work + "/" + name + "_deposit/final.h5") && !deposit(name, work, rows)) return;
  const std::string fast_run = name + "_oedometer", slow_run = name + "_oedometer_half";
  if (!oedometer(name, "fullscale_oedometer.toml", fast_run, work, rows)) return;
  const double fast_s = rows.back().seconds;
  if (!oedometer(name, "fullscale_oedometer_half.toml", slow_run, work, rows)) return;
  const double slow_s = rows.back().seconds;
  const std::vector<OedometerRecord> fast = read_oedometer_series(work + "/" + fast_run + "/timeseries.csv");
  const std::vector<OedometerRecord> slow = read_oedometer_series(work + "/" + slow_run + "/timeseries.csv");
  // The seed-001 rigid grains of fullscale_NAME.toml: d = 4 cm, rho = 2650 kg/m^3; piston 5 cm/s.
  const double lo = quasi_static_stress(0.05, fast.back().height, 0.04, 2650, 1e-3);
  // +-1 record: sigma_v smoothed over +-0.25 mm of piston travel, as in the tests.
  const CurveDifference qs = compare_curves(fast, slow, lo, 100e3, 1);
  const CurveDifference below = compare_curves(fast, slow, 1e3, lo, 1);
  rows.push_back({"fullscale_quasistatic_" + name, 2000, 0, fast_s + slow_s,
                  fmt("5 vs 2.5 cm/s: worst |de|/e %.2f%% at %.1f kPa over [%.1f, 100] kPa (I < 1e-3 there), ",
                      100 * qs.worst, qs.at / 1e3, lo / 1e3) +
                      fmt("%.0f stresses; [1, %.1f] kPa: %.2f%% at %.1f kPa", qs.compared, lo / 1e3,
                          100 * below.worst, below.at / 1e3)});
}

}  // namespace

std::vector<Row> fullscale_rows(const std::string& work_dir, const std::string& which) {
  std::filesystem::create_directories(work_dir);
  std::vector<Row> rows;
  if (which.empty() || which == "srm0") mixture("srm0", work_dir, rows);
  if (which.empty() || which == "srm30") mixture("srm30", work_dir, rows);
  if (which == "quasistatic" || which == "quasistatic_srm0") quasi_static("srm0", work_dir, rows);
  if (which == "quasistatic_srm30") quasi_static("srm30", work_dir, rows);
  return rows;
}

}  // namespace sg::bench
