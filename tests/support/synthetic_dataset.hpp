#pragma once
// Synthetic "measured" datasets for the diagnosis tests (issue 7): a model
// with a hidden mechanism is simulated under each series' protocol (its own
// packing seeds), its curve sampled at the series' stresses, Gaussian noise
// of a stated level added to e (and to K0 = sigma_h / sigma_v where the
// lateral stress is recorded), and only the manifest and the CSVs written.
// The diagnosis reads those files and nothing else.
#include "core/dataset.hpp"
#include "core/process_pool.hpp"
#include "core/series_simulation.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace sg::test {

struct SyntheticSeries {
  std::string name;
  SeriesProtocol protocol;
  std::vector<double> sigma_v;  // [Pa] where the curve is sampled (increasing)
  std::vector<double> unload_sigma_v = {};  // [Pa] then on one unloading branch (decreasing, below the last sigma_v)
  std::vector<double> hold_times = {};      // [s] before that, a hold (creep) at the last sigma_v, read at these times (increasing, >= 0)
};

struct SyntheticSpec {
  std::string config_toml;     // the truth's deposition config
  std::string rubber = "disk";
  ParamSet hidden;             // the hidden mechanism
  double noise = 0.002;        // [-] standard deviation of the noise added to e
  double k0_noise = -1;        // [-] of the noise added to K0; < 0: no sigma_h column
  std::uint64_t seed = 1;      // noise; packings use seeds 1000 + 100 seed + 10 series index + specimen
  int specimens = 1;           // tests per series, averaged (as a lab repeats a test)
  std::vector<SyntheticSeries> series;
};

// Log-spaced stresses [Pa].
inline std::vector<double> log_stresses(double lo, double hi, int n) {
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return s;
}

// A simulated curve at a row: e, or (lateral) sigma_h, on the row's branch.
inline double sample(const SimCurve& c, const Observation& o, bool lateral) {
  switch (o.branch) {
    case Branch::load: return curve_at(c, lateral ? c.sigma_h : c.void_ratio, o.sigma_v);
    case Branch::unload: return unload_at(c, lateral ? c.unload.sigma_h : c.unload.void_ratio, o.sigma_v);
    case Branch::hold: return hold_at(c, lateral ? c.hold.sigma_h : c.hold.void_ratio, o.time);
  }
  return std::nan("");
}

// Writes dir/dataset.toml and dir/NAME.csv; returns the manifest path.
inline std::string write_synthetic_dataset(const SyntheticSpec& spec, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::remove_all(dir);
  fs::create_directories(dir + "/work");
  ModelSpec truth;
  truth.base_path = dir + "/work/truth.toml";
  std::ofstream(truth.base_path) << spec.config_toml;
  truth.base = toml::parse_file(truth.base_path);
  truth.rubber = spec.rubber;
  // The series' rows (e0 guess 0.25: the grain count) and their specimens'
  // simulations, every specimen its own process, all at once on the cores.
  std::vector<Series> all;
  std::vector<ProcessTask> tasks;
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const SyntheticSeries& q = spec.series[k];
    Series s;
    s.name = q.name;
    s.protocol = q.protocol;
    s.has_sigma_h = spec.k0_noise >= 0;
    for (double sv : q.sigma_v) s.rows.push_back({sv, 0.25, std::nan(""), Branch::load, 0});
    for (double t : q.hold_times) s.rows.push_back({q.sigma_v.back(), 0.25, std::nan(""), Branch::hold, 0, t});
    for (double sv : q.unload_sigma_v) s.rows.push_back({sv, 0.25, std::nan(""), Branch::unload, 0});
    for (int j = 0; j < spec.specimens; ++j) {
      const std::string run = dir + "/work/" + q.name + "_" + std::to_string(j);
      // Prepared by the truth's config, loaded with the hidden mechanism on
      // (the candidates act in the loading stage: docs/discrepancy.md).
      const auto seed = static_cast<std::int64_t>(1000 + 100 * spec.seed + 10 * k + j);
      ParamSet prep;
      prep.rubber = spec.hidden.rubber;
      const DepositionConfig prepared = series_deposition(truth, prep, s, seed);
      const DepositionConfig dep = series_deposition(truth, spec.hidden, s, seed);
      const OedometerConfig oedo = series_oedometer(s, dep);
      tasks.push_back({[prepared, dep, oedo, run] {
                         set_threads(1);  // the specimens share the cores, one thread each
                         RunOptions o;
                         o.progress = false, o.force = true, o.out_dir = run + "/deposit";
                         run_deposition(prepared, o);
                         compress_packing(dep, oedo, run + "/deposit", run);
                         return 0;
                       },
                       run + ".log"});
    }
    all.push_back(s);
  }
  const std::vector<int> codes = run_processes(tasks, hardware_jobs(), [](std::size_t, int) {});
  for (std::size_t i = 0; i < codes.size(); ++i)
    if (codes[i] != 0) throw std::runtime_error("synthetic specimen failed (exit " + std::to_string(codes[i]) + "), see " + tasks[i].log);
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> noise(0, spec.noise);
  std::string manifest = "[dataset]\nname = \"synthetic\"\nsynthetic = true\ndescription = \"made by softgrain with a hidden mechanism\"\n\n";
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const SyntheticSeries& q = spec.series[k];
    Series& s = all[k];
    const DepositionConfig sized = series_deposition(truth, ParamSet{}, s, 0);
    const double solids = sized.count * mean_grain_area(sized);  // [m^2] of every specimen
    std::vector<double> e(s.rows.size(), 0), k0(s.rows.size(), 0);
    for (int j = 0; j < spec.specimens; ++j) {
      const SimCurve c = read_curve(dir + "/work/" + q.name + "_" + std::to_string(j) + "/oedometer");
      for (std::size_t i = 0; i < s.rows.size(); ++i) {
        const double v = sample(c, s.rows[i], false), h = sample(c, s.rows[i], true);
        if (!std::isfinite(v)) throw std::runtime_error("synthetic series " + q.name + " did not reach its stresses");
        e[i] += v / spec.specimens;
        k0[i] += h / s.rows[i].sigma_v / spec.specimens;
      }
    }
    std::normal_distribution<double> unit(0, 1);
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
      s.rows[i].void_ratio = e[i] + noise(rng);
      if (s.has_sigma_h) s.rows[i].sigma_h = (k0[i] + spec.k0_noise * unit(rng)) * s.rows[i].sigma_v;
    }
    // The stated height: that of the specimens' solids at the first measured
    // e, as docs/dataset.md defines it, so the diagnosis fills width x height
    // with the same grain count (with the nominal height and e = 0.25 here it
    // drew up to 6% more or fewer grains: sessions 15-16).
    s.protocol.height = solids * (1 + s.rows.front().void_ratio) / s.protocol.width;
    std::ofstream(dir + "/" + q.name + ".csv") << series_csv(s);
    manifest += manifest_series_toml(s, q.name + ".csv");
  }
  fs::remove_all(dir + "/work");  // the diagnosis must not see the truth
  std::ofstream(dir + "/dataset.toml") << manifest;
  return dir + "/dataset.toml";
}

}  // namespace sg::test
