#include "core/series_simulation.hpp"

#include "core/config.hpp"
#include "core/oedometer_curves.hpp"
#include "core/process_pool.hpp"
#include "core/run_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

namespace sg {

namespace {

void put(toml::table& doc, const std::string& key, const toml::node& v, const ModelSpec& m) {
  if (!set_dotted(doc, key, v)) throw InputError(m.base_path, 0, key, "a part of the key is not a table in the model config");
}

}  // namespace

DepositionConfig series_deposition(const ModelSpec& m, const ParamSet& p, const Series& s, std::int64_t seed) {
  toml::table doc = m.base;
  for (const auto& [k, v] : p.numbers) put(doc, k, toml::value<double>(v), m);
  for (const auto& [k, v] : p.strings) put(doc, k, toml::value<std::string>(v), m);
  const SeriesProtocol& q = s.protocol;
  put(doc, "box.width", toml::value<double>(q.width), m);
  put(doc, "grains.diameter", toml::value<double>(q.diameter), m);
  put(doc, "grains.diameter_spread", toml::value<double>(q.diameter_spread), m);
  const std::string rubber = p.rubber.empty() ? m.rubber : p.rubber;
  put(doc, rubber == "soft" ? "grains.soft_fraction" : "grains.disk_fraction", toml::value<double>(q.soft_fraction), m);
  put(doc, "run.seed", toml::value<std::int64_t>(seed), m);
  ConfigFile file(m.base_path, std::move(doc));
  DepositionConfig c = read_deposition_config(file);
  // Grain count: the sample's solids at its first measured void ratio.
  const double e0 = s.rows.front().void_ratio;
  c.count = std::max(4, static_cast<int>(std::lround(q.width * q.height / ((1 + e0) * mean_grain_area(c)))));
  // Wall height: the deposition grid (circumscribed pitch <= 1.7 d for the
  // angular shapes) with room to spare; the grains settle far below it.
  const double pitch = 1.7 * 1.1 * q.diameter * (1 + q.diameter_spread);
  const int cols = std::max(1, static_cast<int>(std::floor(q.width / pitch)));
  c.box_height = std::max(2 * q.height, 1.3 * std::ceil(static_cast<double>(c.count) / cols) * pitch + q.diameter);
  return c;
}

OedometerConfig series_oedometer(const Series& s, const DepositionConfig& dep) {
  OedometerConfig c;
  c.max_depth_fraction = dep.max_depth_fraction;
  c.source = s.file;
  c.velocity = s.protocol.piston_speed;
  double top = 0, peak = 0, bottom = std::numeric_limits<double>::infinity(), hold = 0, hold_end = 0;
  for (const Observation& o : s.rows) {
    top = std::max(top, o.sigma_v);
    if (o.branch == Branch::load) peak = std::max(peak, o.sigma_v);
    if (o.branch == Branch::unload) bottom = std::min(bottom, o.sigma_v);
    if (o.branch == Branch::hold && hold == 0) hold = o.sigma_v;
    if (o.branch == Branch::hold) hold_end = o.time;
  }
  c.max_stress = 1.05 * top;
  c.max_strain = 0.6;
  c.output_interval = 2e-4 * s.protocol.height / s.protocol.piston_speed;  // [s] a row per 2e-4 of strain
  c.max_time = 0.6 * s.protocol.height / s.protocol.piston_speed + 1;
  if (std::isfinite(bottom)) {
    // The measured unloading starts at the largest loading stress; 5% below
    // its smallest stress the piston turns again, reloads past the peak and
    // stops at max_stress. The extra travel (the rebound, twice) is bounded
    // by another 0.3 of strain.
    c.unload_at = peak;
    c.unload_to = 0.95 * bottom;
    c.max_time += 0.3 * s.protocol.height / s.protocol.piston_speed;
  }
  if (hold > 0) {
    // The hold's first record comes up to one output interval after it
    // starts; two more, and 2%, cover the last measured time.
    c.hold_stress = hold;
    c.hold_duration = 1.02 * hold_end + 3 * c.output_interval;
    c.max_time += c.hold_duration;
  }
  // A diagnosis reads only the e(sigma_v) curve of timeseries.csv: the
  // pore-network permeability of the first and last rows (a fifth of a
  // 100-disc run's wall time), the interval checkpoints and the structure
  // columns of the rows between (hull e, Z, micromechanics) are not needed.
  c.permeability_px_per_d50 = 0;
  c.checkpoint_interval = 0;
  c.structure_rows = false;
  return c;
}

void compress_packing(const DepositionConfig& dep, const OedometerConfig& oedo, const std::string& packing_dir,
                      const std::string& dir, int threads) {
  set_threads(threads);
  const std::string p = dir + "/packing";
  std::filesystem::create_directories(p);
  write_file_atomic(p + "/config.toml", to_toml(dep));
  std::filesystem::copy_file(packing_dir + "/final.h5", p + "/final.h5", std::filesystem::copy_options::overwrite_existing);
  RunOptions o;
  o.progress = false;
  o.force = true;
  o.out_dir = dir + "/oedometer";
  run_oedometer(oedo, p, o);
}

namespace {

void add_point(CurvePoints& p, const OedometerRecord& q) {
  p.sigma_v.push_back(q.sigma_v);
  p.void_ratio.push_back(q.void_ratio);
  p.sigma_h.push_back(q.sigma_h);
}

// values at x in [xs.front(), xs.back()] (xs increasing), linear in axis(x).
template <class Axis>
double interpolate(const std::vector<double>& xs, const std::vector<double>& values, double x, Axis axis) {
  const auto it = std::lower_bound(xs.begin(), xs.end(), x);
  const std::size_t j = std::clamp<std::size_t>(static_cast<std::size_t>(it - xs.begin()), 1, xs.size() - 1);
  const double l0 = axis(xs[j - 1]), l1 = axis(xs[j]);
  const double t = l1 > l0 ? (axis(x) - l0) / (l1 - l0) : 0;
  return values[j - 1] + t * (values[j] - values[j - 1]);
}

// Stress curves are linear in log10(sigma_v).
double interpolate_log(const std::vector<double>& xs, const std::vector<double>& values, double sigma) {
  return interpolate(xs, values, sigma, [](double v) { return std::log10(v); });
}

}  // namespace

SimCurve read_curve(const std::string& dir) {
  SimCurve c;
  double t0 = 0, top = 0, bottom = std::numeric_limits<double>::infinity();
  for (const OedometerRecord& q : read_oedometer_series(dir + "/timeseries.csv")) {
    if (q.branch == OedometerBranch::hold) {  // not on the loading envelope: e falls at one stress
      if (c.hold.time.empty()) t0 = q.time;
      c.hold.time.push_back(q.time - t0), c.hold.void_ratio.push_back(q.void_ratio), c.hold.sigma_h.push_back(q.sigma_h);
      continue;
    }
    if (q.branch == OedometerBranch::unload) {
      if (q.sigma_v < bottom && q.sigma_v > 0) bottom = q.sigma_v, add_point(c.unload, q);
      continue;
    }
    if (!(q.sigma_v > top)) continue;  // upper envelope of the loading
    top = q.sigma_v;
    add_point(c, q);
  }
  for (std::vector<double>* v : {&c.unload.sigma_v, &c.unload.void_ratio, &c.unload.sigma_h}) std::reverse(v->begin(), v->end());
  return c;
}

double curve_at(const SimCurve& c, const std::vector<double>& values, double sigma) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (c.sigma_v.size() < 2 || sigma > c.sigma_v.back()) return nan;
  // Below the first recorded stress the sample has not been loaded further
  // than at that record (the piston's first contact can jump past it).
  if (sigma <= c.sigma_v.front()) return values.front();
  return interpolate_log(c.sigma_v, values, sigma);
}

double unload_at(const SimCurve& c, const std::vector<double>& values, double sigma) {
  const std::vector<double>& xs = c.unload.sigma_v;
  if (xs.size() < 2 || sigma < xs.front()) return std::numeric_limits<double>::quiet_NaN();
  // Above the first unloading record: the stress the piston turned at (the
  // peak's dynamic overshoot lies on the loading record).
  if (sigma >= xs.back()) return values.back();
  return interpolate_log(xs, values, sigma);
}

double hold_at(const SimCurve& c, const std::vector<double>& values, double t) {
  const std::vector<double>& ts = c.hold.time;
  if (ts.size() < 2 || t > ts.back()) return std::numeric_limits<double>::quiet_NaN();
  if (t <= 0) return values.front();
  return interpolate(ts, values, t, [](double v) { return v; });
}

}  // namespace sg
