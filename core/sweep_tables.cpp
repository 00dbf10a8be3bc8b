// The tables of a sweep: runs.csv (one row per run), sweep.csv (mean and
// sample standard deviation over the seeds of each grid point), limits.csv
// (e_min/e_max per group) and summary.json.
#include "core/run_output.hpp"
#include "core/sweep.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace sg {
namespace {
std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string axis_header(const SweepConfig& s, int skip = -1) {
  std::string h;
  for (std::size_t k = 0; k < s.grid.size(); ++k)
    if (static_cast<int>(k) != skip) h += s.grid[k].key + ",";
  return h;
}

std::string axis_cells(const SweepConfig& s, const std::vector<int>& index) {
  std::string c;
  for (std::size_t k = 0; k < s.grid.size(); ++k)
    if (index[k] >= 0) c += quoted(s.grid[k].labels[index[k]]) + ",";
  return c;
}

struct Stats {
  double mean = NAN, std = NAN;
  int n = 0;
};

Stats stats(const std::vector<const SweepOutcome*>& outs, const std::string& metric) {
  Stats st;
  double sum = 0, sq = 0;
  for (const SweepOutcome* o : outs) {
    const double v = o->metric(metric);
    if (std::isfinite(v)) sum += v, sq += v * v, ++st.n;
  }
  if (st.n == 0) return st;
  st.mean = sum / st.n;
  if (st.n > 1) st.std = std::sqrt(std::max(0.0, (sq - st.n * st.mean * st.mean) / (st.n - 1)));
  return st;
}

// Finished (status ok) outcomes of one grid point.
std::vector<const SweepOutcome*> ok_of(const SweepResult& r, const std::vector<SweepOutcome>& outs, int point) {
  std::vector<const SweepOutcome*> v;
  for (std::size_t i = 0; i < outs.size(); ++i)
    if (r.runs[i].point == point && outs[i].status == "ok") v.push_back(&outs[i]);
  return v;
}

// Not averaged: the equilibrium flag (only finished runs count), and wall
// times, which depend on the machine, so that sweep.csv is the same from a
// local and an MPI sweep (the times stay in runs.csv).
bool averaged(const std::string& m) { return m != "equilibrium" && m != "wall_s" && m != "oedo_wall_s"; }

std::string stat_cells(const std::vector<const SweepOutcome*>& outs, const std::vector<std::string>& names) {
  std::string c = std::to_string(outs.size());
  for (const std::string& m : names) {
    if (!averaged(m)) continue;
    const Stats st = stats(outs, m);
    c.append(",").append(cell(st.mean)).append(",").append(cell(st.std));
  }
  return c;
}

std::string stat_header(const std::string& ok, const std::vector<std::string>& names) {
  std::string h = ok;
  for (const std::string& m : names)
    if (averaged(m)) h.append(",").append(m).append("_mean,").append(m).append("_std");
  return h;
}
}  // namespace

std::string runs_csv(const SweepConfig& s, const SweepResult& r) {
  std::ostringstream o;
  o << "run," << axis_header(s) << "seed,deposit_status";
  for (const std::string& m : deposit_metric_names()) o << "," << m;
  if (s.oedometer) {
    o << ",oedometer_status";
    for (const std::string& m : oedometer_metric_names()) o << "," << m;
  }
  o << ",message\n";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const SweepOutcome& d = r.deposit[i];
    o << r.runs[i].name << "," << axis_cells(s, r.runs[i].index) << r.runs[i].seed << "," << d.status;
    for (const std::string& m : deposit_metric_names()) o << "," << cell(d.metric(m));
    std::string msg = d.message;
    if (s.oedometer) {
      const SweepOutcome& e = r.oedometer[i];
      o << "," << e.status;
      for (const std::string& m : oedometer_metric_names()) o << "," << cell(e.metric(m));
      if (!e.message.empty()) msg += (msg.empty() ? "" : "; ") + ("oedometer: " + e.message);
    }
    o << "," << quoted(msg) << "\n";
  }
  return o.str();
}

std::string sweep_csv(const SweepConfig& s, const SweepResult& r) {
  std::ostringstream o;
  o << axis_header(s) << "seeds," << stat_header("deposit_ok", deposit_metric_names());
  if (s.oedometer) o << "," << stat_header("oedometer_ok", oedometer_metric_names());
  o << "\n";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (i > 0 && r.runs[i].point == r.runs[i - 1].point) continue;
    const int pt = r.runs[i].point;
    o << axis_cells(s, r.runs[i].index) << s.seeds.size() << ","
      << stat_cells(ok_of(r, r.deposit, pt), deposit_metric_names());
    if (s.oedometer) o << "," << stat_cells(ok_of(r, r.oedometer, pt), oedometer_metric_names());
    o << "\n";
  }
  return o.str();
}

std::string limits_csv(const SweepConfig& s, const SweepResult& r) {
  int ax = 0;
  for (std::size_t k = 0; k < s.grid.size(); ++k)
    if (s.grid[k].key == s.limits_over) ax = static_cast<int>(k);
  std::ostringstream o;
  o << axis_header(s, ax) << "e_min,at_min,e_max,at_max\n";
  for (const SweepLimits& l : r.limits)
    o << axis_cells(s, l.index) << (l.valid ? cell(l.e_min) + "," + quoted(l.at_min) + "," + cell(l.e_max) + "," + quoted(l.at_max) : ",,,") << "\n";
  return o.str();
}

std::string sweep_summary_json(const SweepConfig& s, const SweepResult& r) {
  int ok = 0;
  for (const SweepOutcome& d : r.deposit) ok += d.status == "ok";
  Json limits;
  for (const SweepLimits& l : r.limits) {
    std::string name;
    for (std::size_t k = 0; k < s.grid.size(); ++k)
      if (l.index[k] >= 0) name += (name.empty() ? "" : ", ") + s.grid[k].key + " = " + s.grid[k].labels[l.index[k]];
    limits.obj(name.empty() ? "all" : name, Json().boolean("valid", l.valid).num("e_min", l.valid ? l.e_min : NAN)
                                                 .str("at_min", l.at_min).num("e_max", l.valid ? l.e_max : NAN)
                                                 .str("at_max", l.at_max));
  }
  Json j;
  j.str("command", "sweep").str("softgrain_version", SOFTGRAIN_VERSION).str("config", s.source)
      .integer("runs", static_cast<std::int64_t>(r.runs.size())).integer("deposits_ok", ok)
      .integer("failed", r.failed).num("wall_clock_s", r.wall_seconds)
      .str("limits_over", s.limits_over)
      .str("limits_measure", s.limits_measure)
      .str("limits_method", "mean over seeds of the void ratio (limits_measure: hull = seed 001's convex hull, "
                            "window = away from walls and surface) at each value of limits_over; e_min the "
                            "densest, e_max the loosest")
      .obj("limits", limits)
      .str("tables", "runs.csv (each run), sweep.csv (mean and sample std over seeds), limits.csv");
  return j.dump(2) + "\n";
}

}  // namespace sg
