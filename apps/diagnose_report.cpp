// report.md, report.json, curves.csv and the figures of `softgrain diagnose`.
#include "apps/diagnose.hpp"
#include "apps/plot.hpp"
#include "apps/run_figures.hpp"
#include "core/run_output.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sg::app {

namespace {

Json params_json(const Fit& f) {
  Json j;
  for (std::size_t i = 0; i < f.params.size(); ++i) j.num(f.params[i].key, f.values[i]);
  for (const auto& [k, v] : f.fixed.strings) j.str(k, v);
  for (const auto& [k, v] : f.fixed.numbers) j.num(k, v);
  if (!f.fixed.rubber.empty()) j.str("rubber", f.fixed.rubber);
  return j;
}

Json fit_json(const Fit& f) {
  Json j;
  j.obj("parameters", params_json(f))
      .num("rmse_calibration", f.rmse_cal)
      .num("rmse_held_out", f.rmse_held)
      .num("sse_calibration", f.sse_cal)
      .integer("points_calibration", f.n_cal)
      .integer("points_held_out", f.n_held);
  if (f.n_cal_k0 + f.n_held_k0 > 0)
    j.num("rmse_k0_calibration", f.rmse_cal_k0)
        .num("rmse_k0_held_out", f.rmse_held_k0)
        .num("sse_k0_calibration", f.sse_cal_k0)
        .integer("points_k0_calibration", f.n_cal_k0)
        .integer("points_k0_held_out", f.n_held_k0);
  if (f.n_cal_unload + f.n_held_unload > 0)
    j.num("rmse_unloading_calibration", f.rmse_cal_unload)
        .num("rmse_unloading_held_out", f.rmse_held_unload)
        .integer("points_unloading_calibration", f.n_cal_unload)
        .integer("points_unloading_held_out", f.n_held_unload);
  if (f.n_cal_hold + f.n_held_hold > 0)
    j.num("rmse_hold_calibration", f.rmse_cal_hold)
        .num("rmse_hold_held_out", f.rmse_held_hold)
        .integer("points_hold_calibration", f.n_cal_hold)
        .integer("points_hold_held_out", f.n_held_hold);
  j.num("bic", f.bic)
      .integer("evaluations", f.evaluations)
      .integer("failed_simulations_at_optimum", f.all.failed);
  return j;
}

Json replica_json(const Replica& r) {
  Json j;
  j.num("rmse_held_out", r.rmse_held).num("rmse_k0_held_out", r.rmse_held_k0).integer("failed_simulations", r.failed);
  return j;
}

std::string params_text(const Fit& f) {
  std::ostringstream o;
  o.precision(4);
  for (std::size_t i = 0; i < f.params.size(); ++i) o << (i ? ", " : "") << f.params[i].key << " = " << f.values[i];
  for (const auto& [k, v] : f.fixed.strings) o << ", " << k << " = \"" << v << '"';
  for (const auto& [k, v] : f.fixed.numbers) o << ", " << k << " = " << v;
  if (!f.fixed.rubber.empty()) o << ", rubber grains as " << f.fixed.rubber;
  return o.str();
}

bool has_k0(const Dataset& data) {
  return std::any_of(data.series.begin(), data.series.end(), [](const sg::Series& s) { return s.has_sigma_h; });
}

bool has_hold(const Dataset& data) {
  return std::any_of(data.series.begin(), data.series.end(), [](const sg::Series& s) { return s.has_hold(); });
}

const Fit* named_fit(const Diagnosis& d) {
  for (const CandidateScore& c : d.candidates)
    if (c.name == d.named) return &c.fit;
  return nullptr;
}

std::string markdown(const Diagnosis& d, const Dataset& data) {
  std::ostringstream o;
  o.precision(4);
  o << "# softgrain diagnose\n\n"
    << "Dataset `" << d.dataset << "`" << (d.synthetic ? " (synthetic: made by a model, not measured)" : "")
    << ", baseline `" << d.model << "`.\n\n**" << d.verdict << "**\n\n";
  for (const std::string& w : d.warnings) o << "Warning: " << w << ".\n\n";
  o << "Calibration series: ";
  for (const std::string& s : d.calibration) o << '`' << s << "` ";
  o << "\nHeld-out series: ";
  for (const std::string& s : d.held_out) o << '`' << s << "` ";
  o << "\n\n" << d.simulations << " simulations, " << d.wall_seconds << " s wall clock.\n\n"
    << "## Baseline\n\n" << params_text(d.baseline) << "\n\nRMSE of e: calibration " << d.baseline.rmse_cal
    << ", held-out " << d.baseline.rmse_held;
  if (d.baseline.n_cal_k0 + d.baseline.n_held_k0 > 0)
    o << "; of K0: calibration " << d.baseline.rmse_cal_k0 << ", held-out " << d.baseline.rmse_held_k0;
  if (d.baseline.n_cal_unload + d.baseline.n_held_unload > 0) {
    o << "; of e on the unloading rows alone: calibration ";
    d.baseline.n_cal_unload ? o << d.baseline.rmse_cal_unload : o << "-";
    o << ", held-out ";
    d.baseline.n_held_unload ? o << d.baseline.rmse_held_unload : o << "-";
  }
  if (d.baseline.n_cal_hold + d.baseline.n_held_hold > 0) {
    o << "; of e on the hold (creep) rows alone: calibration ";
    d.baseline.n_cal_hold ? o << d.baseline.rmse_cal_hold : o << "-";
    o << ", held-out ";
    d.baseline.n_held_hold ? o << d.baseline.rmse_held_hold : o << "-";
  }
  o << " (" << d.baseline.evaluations << " evaluations).\n\n"
    << "| series | soft fraction | piston speed [m/s] | H/W | points | mean residual | RMSE | mean K0 residual | K0 RMSE "
       "| unloading points | unloading mean residual | unloading RMSE | hold points | hold mean residual | hold RMSE |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto stats = [](const std::vector<double>& r, std::ostringstream& out) {
    double m = 0, q = 0;
    int n = 0;
    for (double v : r)
      if (std::isfinite(v)) m += v, q += v * v, ++n;
    if (n) out << m / n << " | " << std::sqrt(q / n) << " | ";
    else out << "- | - | ";
  };
  for (const sg::Series& s : data.series) {
    const std::vector<double> r = residuals(d.baseline.all, s);
    // Rows the model's curves did not reach (charged 0.5 in the fit) are
    // left out of the mean and RMSE here, and counted.
    const auto reached = std::count_if(r.begin(), r.end(), [](double v) { return std::isfinite(v); });
    o << "| " << s.name << " | " << s.protocol.soft_fraction << " | " << s.protocol.piston_speed << " | "
      << s.protocol.height / s.protocol.width << " | " << r.size();
    if (static_cast<std::size_t>(reached) < r.size()) o << " (" << reached << " reached)";
    o << " | ";
    stats(r, o);
    stats(k0_residuals(d.baseline.all, s), o);
    for (const Branch b : {Branch::unload, Branch::hold}) {
      const std::vector<double> u = branch_residuals(d.baseline.all, s, b, false);
      o << u.size() << " | ";
      stats(u, o);
    }
    o << "\n";
  }
  o << "\nResiduals are model minus measured void ratio (and K0 = sigma_h / sigma_v where a series has sigma_h) at the "
       "measured stresses, on the loading rows and, where a series has them, on the unloading rows (the simulated "
       "unloading branch of one unload-reload cycle) and on the hold rows (e at the measured time of the simulated "
       "hold; with compare = \"change\" the creep since the hold's first row); the signature shares use the loading and "
       "hold rows. \"(k reached)\": the model's curves end below the other rows' stresses (a stopped simulation); those "
       "rows are charged a residual of 0.5 in the fit and left out of the mean and RMSE here.\n\n"
    << "## Candidate causes, ranked by residual signature\n\n"
    << "| mechanism | signature share | tested | held-out RMSE of e | gain | dBIC | gain, second packings | parameters |\n"
       "|---|---|---|---|---|---|---|---|\n";
  if (d.candidates.empty()) o << "| (none listed) | | | | | | | |\n";
  for (const CandidateScore& c : d.candidates) {
    o << "| " << c.name << " | " << c.score << " | " << (c.tested ? "yes" : "no") << " | ";
    if (!c.tested) {
      o << " | | | | " << c.note << " |\n";
      continue;
    }
    o << c.fit.rmse_held << " | " << 100 * c.gain << "% | " << c.delta_bic << " | ";
    if (c.replica.run) o << 100 * c.gain_replicated << "%";
    else o << "-";
    o << " | " << params_text(c.fit) << " |\n";
  }
  o << "\nsignature share: fraction of the baseline's residual sum of squares explained by the mechanism's "
       "signature (docs/discrepancy.md); gain: held-out error reduction; dBIC: BIC of the extension minus the "
       "baseline's on the calibration series (negative favours the extension); gain, second packings: the held-out "
       "comparison of the two calibrated models repeated on new packings (seeds samples + 1 .. 2 x samples), run where "
       "the gain and dBIC pass and required to reach the gain asked too (\"-\": not run). With K0 in the data, the held-out error "
       "counts each residual of e and of K0 in units of the smaller calibration RMSE of that observable of the two fits, "
       "and the likelihood has one unknown variance per observable (docs/discrepancy.md).\n\n"
    << "## Figures\n\n![fit](fit.png)\n\n![residuals](residuals.png)\n";
  if (has_k0(data))
    o << "\n![K0](fit_k0.png)\n";
  if (has_hold(data))
    o << "\n![creep](creep.png)\n";
  return o.str();
}

Json report_json(const Diagnosis& d) {
  Json cands;
  for (const CandidateScore& c : d.candidates) {
    Json j;
    j.str("cause", c.cause).num("signature_share", c.score).boolean("tested", c.tested).str("note", c.note);
    if (c.tested) j.obj("fit", fit_json(c.fit)).num("gain_held_out", c.gain).num("delta_bic", c.delta_bic);
    if (c.replica.run) j.obj("replica", replica_json(c.replica)).num("gain_held_out_replicated", c.gain_replicated);
    cands.obj(c.name, j);
  }
  Json j;
  j.str("command", "diagnose").str("dataset", d.dataset).str("model", d.model).boolean("synthetic", d.synthetic)
      .str("named_cause", d.named).str("verdict", d.verdict).strings("warnings", d.warnings).obj("baseline", fit_json(d.baseline));
  if (d.baseline_replica.run) j.obj("baseline_replica", replica_json(d.baseline_replica));
  j.obj("candidates", cands)
      .integer("simulations", d.simulations).num("wall_seconds", d.wall_seconds);
  const Fit* f = named_fit(d);
  if (f) j.obj("extended", fit_json(*f));
  return j;
}

// The abscissa of a figure: log10(sigma_v / kPa), or on hold rows the
// time since the hold's first row [s].
double abscissa(const Observation& o, const std::vector<const Observation*>& rows) {
  return o.branch == Branch::hold ? o.time - rows.front()->time : std::log10(o.sigma_v / 1e3);
}

// The branches a figure shows: creep, the hold rows against time; else
// loading and unloading against stress.
std::vector<Branch> figure_branches(bool creep) {
  return creep ? std::vector<Branch>{Branch::hold} : std::vector<Branch>{Branch::load, Branch::unload};
}

std::string branch_label(Branch b) { return b == Branch::load ? "" : std::string(" ") + branch_name(b); }

// One observable: measured (solid), baseline (dashed), extended (solid,
// lighter); unloading rows as their own lines ("unload" in the legend).
// k0: K0 on the series with sigma_h, else e; creep: e on the hold rows
// against time, as the change since the first hold row.
cv::Mat3b fit_figure(const Diagnosis& d, const Dataset& data, bool k0, bool creep) {
  std::vector<app::Series> lines;
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  const Fit* ext = named_fit(d);
  int k = 0;
  for (const sg::Series& s : data.series) {
    if ((k0 && !s.has_sigma_h) || (creep && !s.has_hold())) continue;
    for (const Branch b : figure_branches(creep)) {
      const auto rows = branch_rows(s, b);
      if (rows.empty()) continue;
      app::Series m{s.name + branch_label(b) + " measured", {}, {}, palette(k), false};
      // creep: the change since the hold's first row, so holds at different levels share one axis
      const double base = creep ? rows.front()->void_ratio : 0;
      for (const Observation* o : rows) {
        m.x.push_back(abscissa(*o, rows)), m.y.push_back(k0 ? o->sigma_h / o->sigma_v : o->void_ratio - base);
        x0 = std::min(x0, m.x.back()), x1 = std::max(x1, m.x.back()), y0 = std::min(y0, m.y.back()), y1 = std::max(y1, m.y.back());
      }
      lines.push_back(m);
      for (const Fit* f : {&d.baseline, ext}) {
        if (!f) continue;
        const auto& predicted = predictions(f->all, b, k0);
        const auto it = predicted.find(s.name);
        if (it == predicted.end()) continue;
        app::Series p{s.name + branch_label(b) + (f == &d.baseline ? " baseline" : " extended"), {}, {}, palette(k) * 0.6, f == &d.baseline};
        const double from = creep && !it->second.empty() ? it->second.front() : 0;
        for (std::size_t i = 0; i < it->second.size(); ++i)
          if (std::isfinite(it->second[i]))
            p.x.push_back(m.x[i]), p.y.push_back(it->second[i] - from), y0 = std::min(y0, p.y.back()), y1 = std::max(y1, p.y.back());
        lines.push_back(p);
      }
    }
    ++k;
  }
  const double pad = 0.05 * (y1 - y0 + 1e-6);
  const std::string what = creep ? "creep: e - e(first hold row)" : k0 ? "K0 = sigma_h / sigma_v" : "void ratio";
  Axes a{what + ": measured, baseline (dashed)" + std::string(ext ? ", extended" : ""),
         creep ? "time since the hold's first row [s]" : "log10 sigma_v [kPa]", k0 ? "K0" : creep ? "de" : "e", x0, x1, y0 - pad, y1 + pad};
  return line_plot(a, lines, {900, 640});
}

// Residuals (model - measured) against log10 sigma_v, per series, on the
// loading and unloading rows (the hold rows' fit is creep.png).
cv::Mat3b residual_figure(const Diagnosis& d, const Dataset& data) {
  std::vector<app::Series> lines;
  double x0 = 1e9, x1 = -1e9, y = 1e-4;
  const Fit* ext = named_fit(d);
  int k = 0;
  for (const sg::Series& s : data.series) {
    for (const Branch b : figure_branches(false)) {
      const auto rows = branch_rows(s, b);
      if (rows.empty()) continue;
      for (const Fit* f : {&d.baseline, ext}) {
        if (!f) continue;
        const std::vector<double> r = branch_residuals(f->all, s, b, false);
        app::Series p{s.name + branch_label(b) + (f == &d.baseline ? " baseline" : " extended"), {}, {}, palette(k),
                      f == &d.baseline};
        for (std::size_t i = 0; i < r.size(); ++i)
          if (std::isfinite(r[i])) {
            p.x.push_back(std::log10(rows[i]->sigma_v / 1e3)), p.y.push_back(r[i]);
            x0 = std::min(x0, p.x.back()), x1 = std::max(x1, p.x.back()), y = std::max(y, std::abs(r[i]));
          }
        lines.push_back(p);
      }
    }
    ++k;
  }
  Axes a{"residual e(model) - e(measured): baseline dashed" + std::string(ext ? ", extended solid" : ""),
         "log10 sigma_v [kPa]", "residual", x0, x1, -1.1 * y, 1.1 * y};
  return line_plot(a, lines, {900, 640});
}

// curves.csv: every measured row beside the baseline's and the named
// extension's prediction (nan: none, or not reached), to plot in Python;
// time_s: of hold rows, since the hold began (nan on the others).
std::string curves_csv(const Diagnosis& d, const Dataset& data) {
  const Fit* ext = named_fit(d);
  std::ostringstream o;
  o.precision(8);
  o << "series,branch,sigma_v_Pa,measured_e,baseline_e,extended_e,measured_k0,baseline_k0,extended_k0,time_s\n";
  auto at = [](const std::map<std::string, std::vector<double>>& m, const std::string& s, std::size_t i) {
    const auto it = m.find(s);
    return it != m.end() && i < it->second.size() ? it->second[i] : std::nan("");
  };
  auto num = [&o](double v) { std::isfinite(v) ? o << ',' << v : o << ",nan"; };
  for (const sg::Series& s : data.series)
    for (const Branch b : kBranches) {
      const auto rows = branch_rows(s, b);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        o << s.name << ',' << branch_name(b);
        num(rows[i]->sigma_v), num(rows[i]->void_ratio);
        for (const Fit* f : {&d.baseline, ext}) num(f ? at(predictions(f->all, b, false), s.name, i) : std::nan(""));
        num(s.has_sigma_h && b != Branch::hold ? rows[i]->sigma_h / rows[i]->sigma_v : std::nan(""));
        for (const Fit* f : {&d.baseline, ext}) num(f ? at(predictions(f->all, b, true), s.name, i) : std::nan(""));
        num(b == Branch::hold ? rows[i]->time : std::nan(""));
        o << '\n';
      }
    }
  return o.str();
}

}  // namespace

void write_diagnosis_report(const Diagnosis& d, const Dataset& data, const std::string& out) {
  write_file_atomic(out + "/report.md", markdown(d, data));
  write_file_atomic(out + "/report.json", report_json(d).dump(2) + "\n");
  write_file_atomic(out + "/curves.csv", curves_csv(d, data));
  write_png(fit_figure(d, data, false, false), out + "/fit.png", true);
  if (has_k0(data))
    write_png(fit_figure(d, data, true, false), out + "/fit_k0.png", true);
  if (has_hold(data))
    write_png(fit_figure(d, data, false, true), out + "/creep.png", true);
  write_png(residual_figure(d, data), out + "/residuals.png", true);
}

}  // namespace sg::app
