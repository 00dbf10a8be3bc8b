#include "apps/diagnose.hpp"

#include "core/process_pool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <set>

namespace fs = std::filesystem;

namespace sg::app {

namespace {

std::vector<const Observation*> rows_of(const Series& s, Branch b) {
  std::vector<const Observation*> r;
  for (const Observation& o : s.rows)
    if (o.branch == b) r.push_back(&o);
  return r;
}

// Predicted minus measured at each of `rows`; NaN where there is no prediction.
template <class Measured>
std::vector<double> row_residuals(const std::map<std::string, std::vector<double>>& predicted, const Series& s,
                                  const std::vector<const Observation*>& rows, Measured measured) {
  std::vector<double> r(rows.size(), std::nan(""));
  const auto it = predicted.find(s.name);
  if (it == predicted.end()) return r;
  for (std::size_t i = 0; i < rows.size(); ++i) r[i] = it->second[i] - measured(*rows[i]);
  return r;
}

double measured_e(const Observation& o) { return o.void_ratio; }
double measured_k0(const Observation& o) { return o.sigma_h / o.sigma_v; }

}  // namespace

std::vector<const Observation*> branch_rows(const Series& s, Branch b) { return rows_of(s, b); }
std::vector<const Observation*> loading_rows(const Series& s) { return rows_of(s, Branch::load); }

const std::map<std::string, std::vector<double>>& predictions(const Evaluation& e, Branch b, bool k0) {
  static const std::map<std::string, std::vector<double>> none;
  switch (b) {
    case Branch::load: return k0 ? e.k0 : e.predicted;
    case Branch::unload: return k0 ? e.unload_k0 : e.unload;
    case Branch::hold: return k0 ? none : e.hold;
  }
  return none;
}

std::vector<double> branch_residuals(const Evaluation& e, const Series& s, Branch b, bool k0) {
  if (k0 && (!s.has_sigma_h || b == Branch::hold)) return {};
  return row_residuals(predictions(e, b, k0), s, rows_of(s, b), k0 ? measured_k0 : measured_e);
}

std::vector<double> residuals(const Evaluation& e, const Series& s) { return branch_residuals(e, s, Branch::load, false); }
std::vector<double> k0_residuals(const Evaluation& e, const Series& s) { return branch_residuals(e, s, Branch::load, true); }

namespace {

double root_mean(double sum, int n) { return n ? std::sqrt(sum / n) : 0.0; }

constexpr double kMissing = 0.5;  // [-] residual charged where a model does not reach a measured stress

// Runs the simulations of one parameter set on some series, every packing
// its own process (a blow-up ends only that simulation).
class Evaluator {
 public:
  Evaluator(const Dataset& d, const DiagnoseModel& m, std::string dir, bool quiet)
      : data_(d), model_(m), dir_(std::move(dir)), quiet_(quiet), jobs_(m.jobs > 0 ? m.jobs : hardware_jobs()) {}

  ParamSet params(const std::vector<FreeParam>& p, const ParamSet& fixed, const std::vector<double>& v) const {
    ParamSet s = fixed;
    for (std::size_t i = 0; i < p.size(); ++i) s.numbers.push_back({p[i].key, v[i]});
    return s;
  }

  // Every config is built before anything runs (InputError on a bad key).
  void check(const ParamSet& p) const {
    for (const Series& s : data_.series) series_deposition(model_.spec, p, s, 1);
  }

  // Common random packings: each (series, sample, rubber representation)
  // is deposited once, with the model config's own values, and every
  // evaluation compresses those grains with its parameters. Series with the
  // same deposition (box, grains and count; the seed is the sample's) share
  // the first one's packing: a second deposit would give the same grains.
  std::string packing(const Series& s, int k, const std::string& rubber) {
    ParamSet nominal;
    nominal.rubber = rubber;
    const std::string key = rubber + "\n" + to_toml(series_deposition(model_.spec, nominal, s, k));
    return packings_.emplace(key, dir_ + "/packings/" + rubber + "/" + s.name + "_" + std::to_string(k)).first->second;
  }

  // The packings of set `replica`: seeds replica x samples + 1 ..
  // (replica + 1) x samples (replica 0: those of the fits).
  int first_seed(int replica) const { return replica * model_.samples + 1; }
  int last_seed(int replica) const { return (replica + 1) * model_.samples; }

  void deposit_packings(const std::vector<const Series*>& series, const std::string& rubber, int replica) {
    std::vector<ProcessTask> tasks;
    std::set<std::string> queued;
    ParamSet nominal;
    nominal.rubber = rubber;
    for (const Series* s : series)
      for (int k = first_seed(replica); k <= last_seed(replica); ++k) {
        const std::string pd = packing(*s, k, rubber);
        if (fs::exists(pd + "/final.h5") || fs::exists(pd + ".failed") || !queued.insert(pd).second) continue;
        fs::create_directories(fs::path(pd).parent_path());
        const DepositionConfig dep = series_deposition(model_.spec, nominal, *s, k);
        tasks.push_back({[dep, pd] {
                           set_threads(1);  // one thread per run: the runs share the cores (jobs_ at a time)
                           RunOptions o;
                           o.progress = false, o.force = true, o.out_dir = pd;
                           run_deposition(dep, o);
                           return 0;
                         },
                         pd + ".log"});
      }
    std::vector<int> codes = run_processes(tasks, jobs_, [](std::size_t, int) {});
    simulations_ += static_cast<int>(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i)  // exit 4 (no equilibrium by max_time) still leaves a packing
      if (codes[i] != 0 && codes[i] != 4) std::ofstream(tasks[i].log.substr(0, tasks[i].log.size() - 4) + ".failed");
  }

  // keep: the simulation directories stay (the fits' final evaluations).
  // Otherwise a parameter set evaluated before on the same series is not
  // simulated again: with common random packings it gives the same curves
  // (the simplex revisits a point when a step is clamped at a bound, and
  // the extension's first vertex is the scan's best point). replica: the
  // set of packings (first_seed).
  Evaluation evaluate(const ParamSet& p, const std::vector<const Series*>& series, bool keep, int replica = 0) {
    const std::string key = memo_key(p, series) + "#" + std::to_string(replica);
    if (!keep) {
      const auto hit = memo_.find(key);
      if (hit != memo_.end()) return hit->second;
    }
    Evaluation e = simulate(p, series, keep, replica);
    if (!keep && e.failed == 0) memo_.emplace(key, e);
    return e;
  }

  int simulations() const { return simulations_; }
  bool quiet() const { return quiet_; }

 private:
  static std::string memo_key(const ParamSet& p, const std::vector<const Series*>& series) {
    std::string k = p.rubber;
    char buf[64];
    for (const auto& [name, v] : p.numbers) std::snprintf(buf, sizeof buf, "=%.17g;", v), k += name + buf;
    for (const auto& [name, v] : p.strings) k += name + "=" + v + ";";
    for (const Series* s : series) k += "|" + s->name;
    return k;
  }

  Evaluation simulate(const ParamSet& p, const std::vector<const Series*>& series, bool keep, int replica) {
    const std::string rubber = p.rubber.empty() ? model_.spec.rubber : p.rubber;
    deposit_packings(series, rubber, replica);
    const std::string dir = dir_ + "/sims/" + std::to_string(++count_);
    std::vector<ProcessTask> tasks;
    std::vector<std::string> dirs;
    for (const Series* s : series)
      for (int k = first_seed(replica); k <= last_seed(replica); ++k) {
        const std::string sd = dir + "/" + s->name + "_" + std::to_string(k);
        fs::create_directories(sd);
        const DepositionConfig dep = series_deposition(model_.spec, p, *s, k);
        const OedometerConfig oedo = series_oedometer(*s, dep);
        const std::string pd = packing(*s, k, rubber);
        tasks.push_back({[dep, oedo, sd, pd] { compress_packing(dep, oedo, pd, sd); return 0; }, sd + "/log.txt"});
        dirs.push_back(sd);
      }
    std::vector<int> codes = run_processes(tasks, jobs_, [](std::size_t, int) {});
    simulations_ += static_cast<int>(tasks.size());
    Evaluation e;
    e.anchored = model_.anchored;
    std::size_t t = 0;
    for (const Series* s : series) {
      std::vector<SimCurve> curves;
      for (int k = first_seed(replica); k <= last_seed(replica); ++k, ++t) {
        if (codes[t] != 0) {
          ++e.failed;
          // A run the simulator stopped (exit 3: e.g. a soft contact at the
          // penetration bound under a stress the model cannot carry) wrote
          // its curve up to the stop: the rows it reached are compared, and
          // those beyond are charged kMissing like a curve that ends early.
          if (codes[t] != 3 || !fs::exists(dirs[t] + "/oedometer/timeseries.csv")) continue;
        }
        curves.push_back(read_curve(dirs[t] + "/oedometer"));
        if (k == first_seed(replica)) e.curve[s->name] = curves.back();
      }
      std::vector<double>& pr = e.predicted[s->name];
      mean_over_packings(curves, loading_rows(*s), false, pr, s->has_sigma_h ? &e.k0[s->name] : nullptr);
      const auto unloading = branch_rows(*s, Branch::unload);
      if (!unloading.empty())
        mean_over_packings(curves, unloading, true, e.unload[s->name], s->has_sigma_h ? &e.unload_k0[s->name] : nullptr);
      const auto holding = branch_rows(*s, Branch::hold);
      if (!holding.empty()) mean_hold(curves, holding, e.hold[s->name]);
      if (model_.anchored) {  // the simulated curve through the first measured point
        const double shift = s->rows.front().void_ratio - pr[0];
        for (double& v : pr) v += shift;
        for (double& v : e.unload[s->name]) v += shift;
        // The creep through the hold's first row: e(t) - e(t_first) is compared.
        if (!holding.empty()) {
          std::vector<double>& h = e.hold[s->name];
          const double at_first = holding.front()->void_ratio - h.front();
          for (double& v : h) v += at_first;
        }
      }
    }
    if (!keep && e.failed == 0) fs::remove_all(dir);  // failed ones stay for their logs
    return e;
  }

  // e (and K0 into k0, if given) at each row, the mean over the packings
  // whose curve reaches the row's stress (NaN where none does); unload:
  // read on the unloading branch.
  static void mean_over_packings(const std::vector<SimCurve>& curves, const std::vector<const Observation*>& rows,
                                 bool unload, std::vector<double>& e, std::vector<double>* k0) {
    for (const Observation* o : rows) {
      double sum = 0, sum_k0 = 0;
      int n = 0;
      const auto read = unload ? unload_at : curve_at;
      for (const SimCurve& c : curves) {
        const CurvePoints& b = unload ? c.unload : c;
        const double v = read(c, b.void_ratio, o->sigma_v);
        if (!std::isfinite(v)) continue;
        sum += v, ++n;
        sum_k0 += read(c, b.sigma_h, o->sigma_v) / o->sigma_v;
      }
      e.push_back(n ? sum / n : std::nan(""));
      if (k0) k0->push_back(n ? sum_k0 / n : std::nan(""));
    }
  }

  // e at each hold row's time, the mean over the packings whose hold lasts
  // that long (NaN where none does).
  static void mean_hold(const std::vector<SimCurve>& curves, const std::vector<const Observation*>& rows, std::vector<double>& e) {
    for (const Observation* o : rows) {
      double sum = 0;
      int n = 0;
      for (const SimCurve& c : curves) {
        const double v = hold_at(c, c.hold.void_ratio, o->time);
        if (std::isfinite(v)) sum += v, ++n;
      }
      e.push_back(n ? sum / n : std::nan(""));
    }
  }

  const Dataset& data_;
  const DiagnoseModel& model_;
  std::string dir_;
  bool quiet_;
  int jobs_, count_ = 0, simulations_ = 0;
  std::map<std::string, Evaluation> memo_;
  std::map<std::string, std::string> packings_;  // deposition config -> its packing directory
};

// Sums of squared residuals of e and of K0 (a level, never anchored), over
// the loading, unloading and hold rows; sse_unload, n_unload (sse_hold,
// n_hold): the unloading (hold) rows' share of sse, n. Anchored, the first
// loading row and the first hold row are the anchors, not residuals.
struct Misfit {
  double sse = 0, sse_k0 = 0, sse_unload = 0, sse_hold = 0;
  int n = 0, n_k0 = 0, n_unload = 0, n_hold = 0;
};

Misfit misfit(const Evaluation& e, const std::vector<const Series*>& series) {
  Misfit m;
  auto add = [](const std::vector<double>& res, std::size_t from, double& sum, int& count) {
    for (std::size_t i = from; i < res.size(); ++i) {
      const double v = std::isfinite(res[i]) ? res[i] : kMissing;
      sum += v * v;
      ++count;
    }
  };
  for (const Series* sr : series) {
    add(residuals(e, *sr), e.anchored ? 1 : 0, m.sse, m.n);
    add(k0_residuals(e, *sr), 0, m.sse_k0, m.n_k0);
    add(branch_residuals(e, *sr, Branch::unload, false), 0, m.sse_unload, m.n_unload);
    add(branch_residuals(e, *sr, Branch::unload, true), 0, m.sse_k0, m.n_k0);
    add(branch_residuals(e, *sr, Branch::hold, false), e.anchored ? 1 : 0, m.sse_hold, m.n_hold);
  }
  m.sse += m.sse_unload + m.sse_hold, m.n += m.n_unload + m.n_hold;
  return m;
}

// -2 log-likelihood (up to a constant) of Gaussian residuals with an
// unknown variance per observable, profiled out: n log(SSE) summed over e
// and K0. No weight between the observables is chosen by hand; with e
// alone it orders parameter sets as the SSE does.
double neg2_log_likelihood(const Misfit& m) {
  double f = 0;
  if (m.n) f += m.n * std::log(std::max(m.sse, 1e-300));
  if (m.n_k0) f += m.n_k0 * std::log(std::max(m.sse_k0, 1e-300));
  return f;
}

// The end of a progress line: "  SSE x[, of K0 y]".
void print_misfit(const Misfit& m) {
  std::fprintf(stderr, "  SSE %.4g", m.sse);
  if (m.n_k0) std::fprintf(stderr, ", of K0 %.4g", m.sse_k0);
  std::fprintf(stderr, "\n");
}

// Nelder-Mead in the unit cube of the parameters (coordinates clamped):
// deterministic, since every evaluation uses the same packings (seeds).
struct Simplex {
  std::vector<std::vector<double>> x;
  std::vector<double> f;
};

// `start`: the first vertex; `extra` (if not empty) replaces the last
// vertex (the nested model's optimum, so an extension never ends worse).
std::vector<double> nelder_mead(const std::function<double(const std::vector<double>&)>& fun, std::vector<double> u0,
                                const std::vector<double>& extra, int max_evals, int& evals) {
  const std::size_t k = u0.size();
  auto clamp = [](std::vector<double> u) {
    for (double& v : u) v = std::clamp(v, 0.0, 1.0);
    return u;
  };
  Simplex s;
  s.x.push_back(clamp(u0));
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<double> u = u0;
    u[i] += u[i] < 0.5 ? 0.25 : -0.25;
    s.x.push_back(clamp(u));
  }
  if (!extra.empty()) s.x.back() = clamp(extra);
  for (const auto& x : s.x) s.f.push_back(fun(x)), ++evals;
  while (evals < max_evals) {
    std::vector<std::size_t> order(k + 1);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.f[a] < s.f[b]; });
    const std::size_t best = order.front(), worst = order.back(), second = order[k - 1];
    double size = 0;
    for (const auto& x : s.x)
      for (std::size_t i = 0; i < k; ++i) size = std::max(size, std::abs(x[i] - s.x[best][i]));
    if (size < 0.01) break;
    std::vector<double> c(k, 0);
    for (std::size_t j : order)
      if (j != worst)
        for (std::size_t i = 0; i < k; ++i) c[i] += s.x[j][i] / k;
    auto along = [&](double t) {
      std::vector<double> u(k);
      for (std::size_t i = 0; i < k; ++i) u[i] = c[i] + t * (s.x[worst][i] - c[i]);
      return clamp(u);
    };
    const std::vector<double> xr = along(-1);
    const double fr = fun(xr);
    ++evals;
    if (fr < s.f[best] && evals < max_evals) {
      const std::vector<double> xe = along(-2);
      const double fe = fun(xe);
      ++evals;
      s.x[worst] = fe < fr ? xe : xr, s.f[worst] = std::min(fe, fr);
    } else if (fr < s.f[second]) {
      s.x[worst] = xr, s.f[worst] = fr;
    } else {
      const std::vector<double> xc = along(fr < s.f[worst] ? -0.5 : 0.5);
      const double fc = fun(xc);
      ++evals;
      if (fc < std::min(fr, s.f[worst])) {
        s.x[worst] = xc, s.f[worst] = fc;
      } else {  // shrink towards the best
        for (std::size_t j = 0; j <= k && evals < max_evals; ++j) {
          if (j == best) continue;
          for (std::size_t i = 0; i < k; ++i) s.x[j][i] = 0.5 * (s.x[j][i] + s.x[best][i]);
          s.f[j] = fun(s.x[j]), ++evals;
        }
      }
    }
  }
  return s.x[static_cast<std::size_t>(std::min_element(s.f.begin(), s.f.end()) - s.f.begin())];
}

Fit calibrate(Evaluator& ev, const std::string& label, const std::vector<FreeParam>& params, const ParamSet& fixed,
              const std::vector<double>& u0, const std::vector<double>& extra, const std::vector<const Series*>& cal,
              const std::vector<const Series*>& held, const std::vector<const Series*>& all, int max_evals) {
  Fit fit;
  fit.label = label, fit.params = params, fit.fixed = fixed;
  auto values = [&](const std::vector<double>& u) {
    std::vector<double> v;
    for (std::size_t i = 0; i < params.size(); ++i) v.push_back(params[i].value(u[i]));
    return v;
  };
  auto objective = [&](const std::vector<double>& u) {
    const Evaluation e = ev.evaluate(ev.params(params, fixed, values(u)), cal, false);
    const Misfit m = misfit(e, cal);
    if (!ev.quiet()) {
      std::fprintf(stderr, "diagnose: %s evaluation %d:", label.c_str(), fit.evaluations + 1);
      for (double v : values(u)) std::fprintf(stderr, " %.4g", v);
      print_misfit(m);
    }
    ++fit.evaluations;
    return neg2_log_likelihood(m);
  };
  int evals = 0;
  const std::vector<double> u = nelder_mead(objective, u0, extra, max_evals, evals);
  fit.values = values(u);
  fit.all = ev.evaluate(ev.params(params, fixed, fit.values), all, true);
  fit.all.values = fit.values;
  const Misfit c = misfit(fit.all, cal), h = misfit(fit.all, held);
  fit.sse_cal = c.sse, fit.n_cal = c.n, fit.rmse_cal = root_mean(c.sse, c.n);
  fit.rmse_held = root_mean(h.sse, h.n), fit.n_held = h.n;
  fit.sse_cal_k0 = c.sse_k0, fit.n_cal_k0 = c.n_k0, fit.rmse_cal_k0 = root_mean(c.sse_k0, c.n_k0);
  fit.rmse_held_k0 = root_mean(h.sse_k0, h.n_k0), fit.n_held_k0 = h.n_k0;
  fit.rmse_cal_unload = root_mean(c.sse_unload, c.n_unload), fit.n_cal_unload = c.n_unload;
  fit.rmse_held_unload = root_mean(h.sse_unload, h.n_unload), fit.n_held_unload = h.n_unload;
  fit.rmse_cal_hold = root_mean(c.sse_hold, c.n_hold), fit.n_cal_hold = c.n_hold;
  fit.rmse_held_hold = root_mean(h.sse_hold, h.n_hold), fit.n_held_hold = h.n_hold;
  // n log(SSE / n) per observable (the likelihood above) + k log(n).
  const double n = std::max(c.n + c.n_k0, 1);
  fit.bic = neg2_log_likelihood(c) - (c.n ? c.n * std::log(c.n) : 0.0) - (c.n_k0 ? c.n_k0 * std::log(c.n_k0) : 0.0) +
            static_cast<double>(params.size()) * std::log(n);
  return fit;
}

// The signature regressor of a mechanism at one loading row of a series,
// in the residual of e. slope: the local compressibility -de/dlog10(sigma_v)
// of the baseline's curve there.
double signature_value(Signature sig, const Series& s, double log_sigma, double log_mean, double slope, double v_ref) {
  const SeriesProtocol& p = s.protocol;
  switch (sig) {
    case Signature::wall_height: return slope * p.height / p.width;
    case Signature::offset: return 1;
    case Signature::curvature: return (log_sigma - log_mean) * (log_sigma - log_mean);
    case Signature::rate: return p.soft_fraction * slope * std::log10(p.piston_speed / v_ref);
    case Signature::rubber_stress: return p.soft_fraction * (log_sigma - std::log10(s.rows.front().sigma_v));
  }
  return 0;
}

// In the residual of K0 = sigma_h / sigma_v: stress lost to the walls lowers
// the mean vertical stress below the piston's, by a share that grows with
// H/W (Janssen); a looser, rolling-resistant packing shifts K0 as a whole
// (Jaky's 1 - sin phi); deforming rubber raises it with stress. Contact
// nonlinearity and rubber viscosity leave the stress ratio alone (0).
double k0_signature_value(Signature sig, const Series& s, double log_sigma) {
  const SeriesProtocol& p = s.protocol;
  switch (sig) {
    case Signature::wall_height: return p.height / p.width;
    case Signature::offset: return 1;
    case Signature::rubber_stress: return p.soft_fraction * (log_sigma - std::log10(s.rows.front().sigma_v));
    case Signature::curvature:
    case Signature::rate: return 0;
  }
  return 0;
}

// In the residual of e on a hold row, t [s] after the hold's first row: of
// the candidates only a viscous rubber creeps, by more the more rubber
// there is (an elastic model holds its void ratio at a constant stress).
double hold_signature_value(Signature sig, const Series& s, double t) {
  return sig == Signature::rate ? s.protocol.soft_fraction * t : 0;
}

// Least-squares sums of a regression r = a x through the origin.
struct Regression {
  double sxy = 0, sxx = 0, syy = 0;
  int n = 0;
  void add(double x, double r) {
    if (!std::isfinite(r)) return;
    sxy += x * r, sxx += x * x, syy += r * r, ++n;
  }
  double share() const { return sxx > 1e-300 && syy > 0 ? sxy * sxy / (sxx * syy) : 0; }
};

// Local compressibility of a simulated curve at sigma [Pa] (central difference over +-0.1 decade).
double local_slope(const SimCurve& c, double sigma) {
  const double a = curve_at(c, c.void_ratio, sigma / 1.26), b = curve_at(c, c.void_ratio, sigma * 1.26);
  return std::isfinite(a) && std::isfinite(b) ? (a - b) / 0.2 : 0;
}

// Share of the baseline's residual sum of squares that a least-squares fit
// of r = a x (per mechanism) removes; the curvature signature is centred
// per series first, since a per-series offset is not what it explains.
// With K0 in the data, the shares of e and of K0 (each fitted on its own)
// are averaged by their numbers of points: each residual counts in units
// of its observable's scatter.
double signature_score(const Mechanism& m, const Fit& base, const std::vector<const Series*>& all, std::string& note) {
  double v_ref = 0;
  for (const Series* s : all) v_ref += std::log10(s->protocol.piston_speed) / all.size();
  v_ref = std::pow(10, v_ref);
  Regression on_e, on_k0;
  bool rubber = false;
  for (const Series* s : all) {
    rubber = rubber || s->protocol.soft_fraction > 0;
    const auto rows = loading_rows(*s);
    const std::vector<double> r = residuals(base.all, *s);
    double lm = 0;
    for (const Observation* o : rows) lm += std::log10(o->sigma_v) / rows.size();
    const auto ci = base.all.curve.find(s->name);
    std::vector<double> x;
    for (const Observation* o : rows)
      x.push_back(signature_value(m.signature, *s, std::log10(o->sigma_v), lm,
                                  ci == base.all.curve.end() ? 0 : local_slope(ci->second, o->sigma_v), v_ref));
    if (m.signature == Signature::curvature) {
      const double xm = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
      for (double& v : x) v -= xm;
    }
    for (std::size_t i = 0; i < rows.size(); ++i) on_e.add(x[i], r[i]);
    const std::vector<double> rk = k0_residuals(base.all, *s);
    for (std::size_t i = 0; i < rk.size(); ++i) on_k0.add(k0_signature_value(m.signature, *s, std::log10(rows[i]->sigma_v)), rk[i]);
    const auto hold = branch_rows(*s, Branch::hold);
    const std::vector<double> rh = branch_residuals(base.all, *s, Branch::hold, false);
    for (std::size_t i = base.all.anchored ? 1 : 0; i < rh.size(); ++i)
      on_e.add(hold_signature_value(m.signature, *s, hold[i]->time - hold.front()->time), rh[i]);
  }
  if (m.needs_rubber && !rubber) note = "the dataset has no rubber grains";
  else if (on_e.sxx <= 1e-300 && on_k0.sxx <= 1e-300) note = "the dataset does not vary what this mechanism depends on";
  if (!note.empty() || on_e.n + on_k0.n == 0) return 0;
  return (on_e.n * on_e.share() + on_k0.n * on_k0.share()) / (on_e.n + on_k0.n);
}

// A coarse scan of the mechanism's parameter (index j of params; quarter
// points of its range) with the others at the baseline's optimum u: the
// start of the extension's simplex, so a rugged objective does not trap it
// near "off".
double scan_mechanism(Evaluator& ev, const std::vector<FreeParam>& params, const ParamSet& fixed, std::vector<double> u,
                      std::size_t j, const std::vector<const Series*>& cal, bool quiet) {
  double best_u = 0.5, best_f = std::numeric_limits<double>::infinity();
  for (double um : {0.125, 0.375, 0.625, 0.875}) {
    u[j] = um;
    std::vector<double> v;
    for (std::size_t i = 0; i < params.size(); ++i) v.push_back(params[i].value(u[i]));
    const Misfit m = misfit(ev.evaluate(ev.params(params, fixed, v), cal, false), cal);
    const double f = neg2_log_likelihood(m);
    if (!quiet) {
      std::fprintf(stderr, "diagnose: scan %s = %.4g", params[j].key.c_str(), v[j]);
      print_misfit(m);
    }
    if (f < best_f) best_f = f, best_u = um;
  }
  return best_u;
}

// The value of a parameter in the model config; its low bound when absent.
double base_value(const ModelSpec& m, const FreeParam& p) {
  const toml::node_view<const toml::node> n = m.base.at_path(p.key);
  return n.is_number() ? n.value<double>().value() : p.lo;
}

// The deformable-rubber extension's rubber takes its numerics from the
// baseline config's [grains.soft]; where that leaves them at the defaults
// (undamped, 4 mm nodes, E 5 MPa for its packings), the extension models a
// different rubber than the data's simulations may have had: in session 22
// an undamped default rubber settled differently and its level offset of
// 0.04-0.05 in e looked like a wrong rigid shape (docs/discrepancy.md).
std::string deformable_rubber_warning(const ModelSpec& m) {
  if (m.rubber == "soft") return "";  // the candidate is not tested then
  std::string missing;
  for (const char* k : {"E", "node_spacing", "damping"})
    if (!m.base.at_path(std::string("grains.soft.") + k)) missing += std::string(missing.empty() ? "" : ", ") + k;
  if (missing.empty()) return "";
  return m.base_path + ": grains.soft: " + missing + " not set, so the deformable_rubber extension's rubber takes the "
         "defaults; state them as the rubber (or the data's simulations) had them";
}

std::vector<const Series*> pick(const Dataset& d, const std::vector<std::string>& names) {
  std::vector<const Series*> s;
  for (const std::string& n : names) s.push_back(d.find(n));
  return s;
}

// The simulator's oedometer runs one unload-reload cycle and one hold
// (series_oedometer): a series may end with one unloading branch that
// starts below its largest loading stress (a reload after it is not
// simulated), and hold at one stress once, on the loading branch.
void check_branches(const Series& s) {
  double peak = 0;
  bool unloading = false, held = false;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    const Observation& o = s.rows[i];
    if (o.branch == Branch::load) {
      if (unloading)
        throw InputError(s.file, o.line, "branch",
                         "a reload after unloading is not simulated: a series may end with one unloading branch");
      peak = std::max(peak, o.sigma_v);
    } else if (o.branch == Branch::hold) {
      const bool starts = s.rows[i - 1].branch != Branch::hold;  // a series starts with loading (read_dataset)
      if (starts && (held || unloading))
        throw InputError(s.file, o.line, "branch", "one hold on the loading branch is simulated: a second hold, or one after unloading, is not");
      held = true;
    } else if (!unloading) {
      unloading = true;
      if (!(o.sigma_v < peak))
        throw InputError(s.file, o.line, "sigma_v", "the unloading branch must start below the largest loading stress");
    }
  }
}

}  // namespace

namespace {

// Held-out RMSEs of e and of K0 of one model.
struct HeldErrors {
  double e, k0;
};

// held_out_gain with the held-out RMSEs of each fit given (the rows are the
// same, so are their numbers).
double gain_with(const Fit& base, const Fit& ext, HeldErrors hb, HeldErrors hx) {
  // Observables calibrated on (their noise scale) and held out.
  const bool e = base.n_cal > 0 && base.n_held > 0, k0 = base.n_cal_k0 > 0 && base.n_held_k0 > 0;
  const double se = std::min(base.rmse_cal, ext.rmse_cal), sk = std::min(base.rmse_cal_k0, ext.rmse_cal_k0);
  auto error = [&](HeldErrors h) {
    double q = 0;
    int n = 0;
    if (e && se > 0) q += h.e * h.e * base.n_held / (se * se), n += base.n_held;
    if (k0 && sk > 0) q += h.k0 * h.k0 * base.n_held_k0 / (sk * sk), n += base.n_held_k0;
    return n ? std::sqrt(q / n) : 0.0;
  };
  const double b = error(hb);
  return b > 0 ? 1 - error(hx) / b : 0;
}

// A fit's calibrated model on the held-out series with the second set of
// packings (never kept: the report's curves are those of the fits).
Replica replicate_held_out(Evaluator& ev, const Fit& f, const std::vector<const Series*>& held) {
  const Evaluation e = ev.evaluate(ev.params(f.params, f.fixed, f.values), held, false, 1);
  const Misfit h = misfit(e, held);
  Replica r;
  r.run = true, r.failed = e.failed;
  r.rmse_held = root_mean(h.sse, h.n), r.rmse_held_k0 = root_mean(h.sse_k0, h.n_k0);
  return r;
}

// " on a second set of packings x%" where c was replicated.
std::string replicated_text(const CandidateScore& c) {
  if (!c.replica.run) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "; %.0f%% on a second set of packings", 100 * c.gain_replicated);
  return buf;
}

// The verdict's sentence: the named cause (best), else why none is named;
// unreplicated: the largest-gaining extension past the gates whose gain did
// not replicate.
std::string verdict(const Fit& base, const DiagnoseModel& model, const CandidateScore* best, const CandidateScore* unreplicated) {
  if (best) {
    char buf[256];
    if (best->fit.n_held_k0 > 0)
      std::snprintf(buf, sizeof buf, "cause: %s (held-out RMSE of e %.4f -> %.4f, of K0 %.3f -> %.3f; error %.0f%% lower",
                    best->name.c_str(), base.rmse_held, best->fit.rmse_held, base.rmse_held_k0,
                    best->fit.rmse_held_k0, 100 * best->gain);
    else
      std::snprintf(buf, sizeof buf, "cause: %s (held-out RMSE %.4f -> %.4f, %.0f%% lower", best->name.c_str(),
                    base.rmse_held, best->fit.rmse_held, 100 * best->gain);
    std::string v = buf + replicated_text(*best);
    std::snprintf(buf, sizeof buf, "; BIC %+.1f)", best->delta_bic);
    v += buf;
    if (unreplicated && unreplicated->gain > best->gain)
      v += "; " + unreplicated->name + " gained more on the fits' packings but did not replicate" + replicated_text(*unreplicated);
    return v;
  }
  if (model.candidates.empty())
    return "baseline only: no candidates listed ([diagnose] candidates = []), so no cause was tested";
  if (unreplicated) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "no discrepancy found: %s lowered the held-out error by %.0f%% (BIC %+.1f), but its gain on a second "
                  "set of packings was %.0f%%, under the %.0f%% asked: the gain did not replicate",
                  unreplicated->name.c_str(), 100 * unreplicated->gain, unreplicated->delta_bic,
                  100 * unreplicated->gain_replicated, 100 * model.min_gain);
    return buf;
  }
  return "no discrepancy found: no tested extension lowers the held-out error by " +
         std::to_string(static_cast<int>(std::lround(100 * model.min_gain))) + "% with a BIC drop of " +
         std::to_string(static_cast<int>(model.min_delta_bic)) + " or more";
}

// Stopped simulations in a replica charge their rows kMissing like those of
// a fit, which can make or unmake a replicated gain: said in the warnings.
void replica_warning(Diagnosis& dg, const Replica& r, const std::string& of) {
  if (r.failed == 0) return;
  dg.warnings.push_back(std::to_string(r.failed) + " simulation(s) of the " + of +
                        "'s replication on the second set of packings stopped early (logs under sims/); the rows they did "
                        "not reach are charged as in the fits");
  std::fprintf(stderr, "warning: %s\n", dg.warnings.back().c_str());
}

// Replicates every extension that passes the gain and BIC gates
// (model.replicate), names the best-gaining one that holds there, and
// writes the verdict.
void name_cause(Diagnosis& dg, const DiagnoseModel& model, Evaluator& ev, const std::vector<const Series*>& held) {
  auto gated = [&](const CandidateScore& c) {
    return c.tested && c.gain >= model.min_gain && c.delta_bic <= -model.min_delta_bic;
  };
  // Replication: the held-out comparison again on new packings.
  for (CandidateScore& c : dg.candidates) {
    if (!model.replicate) break;
    if (!gated(c)) continue;
    if (!dg.baseline_replica.run) {
      dg.baseline_replica = replicate_held_out(ev, dg.baseline, held);
      replica_warning(dg, dg.baseline_replica, "baseline");
    }
    c.replica = replicate_held_out(ev, c.fit, held);
    replica_warning(dg, c.replica, c.name);
    c.gain_replicated = replicated_gain(dg.baseline, dg.baseline_replica, c.fit, c.replica);
    if (!ev.quiet())
      std::fprintf(stderr, "diagnose: %s held-out gain %.1f%%, on the second set of packings %.1f%%\n", c.name.c_str(),
                   100 * c.gain, 100 * c.gain_replicated);
  }
  const CandidateScore* best = nullptr;
  const CandidateScore* unreplicated = nullptr;  // the best gated one whose gain did not replicate
  for (const CandidateScore& c : dg.candidates) {
    if (!gated(c)) continue;
    const bool holds = !c.replica.run || c.gain_replicated >= model.min_gain;
    const CandidateScore*& slot = holds ? best : unreplicated;
    if (!slot || c.gain > slot->gain) slot = &c;
  }
  if (best) dg.named = best->name;
  dg.verdict = verdict(dg.baseline, model, best, unreplicated);
}

}  // namespace

double held_out_gain(const Fit& base, const Fit& ext) {
  return gain_with(base, ext, {base.rmse_held, base.rmse_held_k0}, {ext.rmse_held, ext.rmse_held_k0});
}

double replicated_gain(const Fit& base, const Replica& rb, const Fit& ext, const Replica& rx) {
  return gain_with(base, ext, {rb.rmse_held, rb.rmse_held_k0}, {rx.rmse_held, rx.rmse_held_k0});
}

void check_diagnosis_inputs(const Dataset& data, const DiagnoseModel& model) {
  for (const std::string& n : model.calibration)
    if (!data.find(n)) throw InputError(model.source, 0, "calibration.series", "no series \"" + n + "\" in " + data.source);
  if (model.calibration.size() >= data.series.size())
    throw InputError(model.source, 0, "calibration.series", "every series is used for calibration: hold at least one out");
  for (const Series& s : data.series) check_branches(s);
  for (const Series& s : data.series)
    if (s.protocol.soft_diameter != s.protocol.diameter)
      throw InputError(s.file, 0, "soft_diameter", "the simulator deposits one size distribution so far: soft_diameter must equal diameter");
  ParamSet p;
  for (const FreeParam& f : model.free) p.numbers.push_back({f.key, f.value(0.5)});
  for (const Series& s : data.series) series_deposition(model.spec, p, s, 1);
}

std::vector<std::string> input_warnings(const DiagnoseModel& model) {
  std::vector<std::string> w;
  const auto& c = model.candidates;
  if (std::find(c.begin(), c.end(), "deformable_rubber") != c.end())
    if (std::string s = deformable_rubber_warning(model.spec); !s.empty()) w.push_back(s);
  for (const std::string& s : w) std::fprintf(stderr, "warning: %s\n", s.c_str());
  return w;
}

Diagnosis run_diagnosis(const Dataset& data, const DiagnoseModel& model, const std::string& out, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  Diagnosis dg;
  dg.dataset = data.source, dg.model = model.source, dg.synthetic = data.synthetic;
  check_diagnosis_inputs(data, model);
  dg.warnings = input_warnings(model);
  dg.calibration = model.calibration;
  for (const Series& s : data.series)
    if (std::find(model.calibration.begin(), model.calibration.end(), s.name) == model.calibration.end())
      dg.held_out.push_back(s.name);
  std::vector<const Series*> all;
  for (const Series& s : data.series) all.push_back(&s);
  const auto cal = pick(data, dg.calibration), held = pick(data, dg.held_out);
  Evaluator ev(data, model, out, quiet);
  const std::vector<double> u0(model.free.size(), 0.5);
  dg.baseline = calibrate(ev, "baseline", model.free, {}, u0, {}, cal, held, all, model.max_evaluations);
  // Rank the candidates by their residual signatures.
  for (const Mechanism& m : candidate_mechanisms()) {
    if (std::find(model.candidates.begin(), model.candidates.end(), m.name) == model.candidates.end()) continue;
    CandidateScore c;
    c.name = m.name, c.cause = m.cause;
    c.score = signature_score(m, dg.baseline, all, c.note);
    if (c.note.empty() && m.name == "deformable_rubber" && model.spec.rubber == "soft")
      c.note = "the baseline's rubber grains are already deformable", c.score = 0;
    if (c.note.empty() && m.name == "rubber_viscosity" && model.spec.rubber != "soft")
      c.note = "needs deformable (EFG) rubber grains in the model first", c.score = 0;
    if (c.note.empty()) try {
        ParamSet probe = ev.params(model.free, m.fixed, dg.baseline.values);
        probe.numbers.push_back({m.param.key, m.param.lo});
        ev.check(probe);
      } catch (const std::exception& e) {
        c.note = std::string("the simulator rejects it: ") + e.what(), c.score = 0;
      }
    dg.candidates.push_back(c);
  }
  std::stable_sort(dg.candidates.begin(), dg.candidates.end(), [](auto& a, auto& b) { return a.score > b.score; });
  // Test the best-ranked by extension and recalibration.
  int tested = 0;
  for (CandidateScore& c : dg.candidates) {
    if (tested >= model.test_top || !c.note.empty()) continue;
    const std::vector<Mechanism> mechanisms = candidate_mechanisms();
    const Mechanism m = *std::find_if(mechanisms.begin(), mechanisms.end(), [&](const Mechanism& k) { return k.name == c.name; });
    // The mechanism's parameter: added, or in place of the free parameter
    // of the same key (index j). Rubber made deformable has no rubber discs
    // left, so the baseline's contact.disk.* parameters (theirs) are dropped:
    // a direction that changes nothing would cost the simplex evaluations
    // and the BIC a parameter.
    const bool drops_disks = m.fixed.rubber == "soft" && model.spec.rubber != "soft";
    std::vector<FreeParam> params;
    std::vector<double> u, kept;  // kept: the baseline's optimum of params
    for (std::size_t i = 0; i < model.free.size(); ++i) {
      if (drops_disks && model.free[i].key.rfind("contact.disk.", 0) == 0) continue;
      params.push_back(model.free[i]);
      kept.push_back(dg.baseline.values[i]);
      u.push_back(model.free[i].unit(kept.back()));
    }
    std::size_t j = 0;
    while (j < params.size() && params[j].key != m.param.key) ++j;
    std::vector<double> off;  // the baseline's optimum: the mechanism at the model config's value (or its low bound)
    if (j < params.size()) {
      params[j] = m.param;
      off = u;
      off[j] = m.param.unit(kept[j]);
    } else {
      params.push_back(m.param);
      off = u;
      off.push_back(m.param.unit(base_value(model.spec, m.param)));
      u.push_back(0.5);
    }
    u[j] = scan_mechanism(ev, params, m.fixed, u, j, cal, ev.quiet());
    c.fit = calibrate(ev, m.name, params, m.fixed, u, off, cal, held, all, model.max_evaluations);
    c.tested = true;
    c.gain = held_out_gain(dg.baseline, c.fit);
    c.delta_bic = c.fit.bic - dg.baseline.bic;
    ++tested;
  }
  name_cause(dg, model, ev, held);
  dg.simulations = ev.simulations();
  dg.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return dg;
}

}  // namespace sg::app
