#include "core/sweep.hpp"

#include "core/checkpoint.hpp"
#include "core/process_pool.hpp"
#include "core/run_output.hpp"
#include "core/signals.hpp"

#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace sg {
namespace {
constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

using Metrics = std::vector<std::pair<std::string, double>>;

// A child hands its numbers to the parent through a small TOML file in its
// run directory (full precision; nan where undefined).
void write_metrics(const std::string& path, const Metrics& m) {
  std::ostringstream o;
  o.precision(17);
  for (const auto& [k, v] : m) {
    if (std::isfinite(v)) o << k << " = " << v << "\n";
    else o << k << " = nan\n";
  }
  write_file_atomic(path, o.str());
}

Metrics read_metrics(const std::string& path, const std::vector<std::string>& names) {
  Metrics m;
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const std::exception&) {
    return m;
  }
  for (const std::string& k : names) m.emplace_back(k, t[k].value<double>().value_or(nan_v));
  return m;
}

// The last "error:" line of a run's log: the reason for the CSV row.
std::string last_error(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("error:", 0) == 0) last = line.substr(7);
  return last;
}


Metrics deposit_metrics(const DepositionResult& r, double d) {
  return {{"equilibrium", r.equilibrium ? 1.0 : 0.0}, {"e_hull", r.void_ratio.hull},
          {"e_window", r.void_ratio.window},          {"z", r.coordination.z},
          {"rattlers", static_cast<double>(r.coordination.rattlers)},
          {"max_depth_over_d", r.max_depth / d},      {"energy_residual", r.energy_residual},
          {"time_s", r.time},                         {"steps", static_cast<double>(r.steps)},
          {"wall_s", r.wall_seconds}};
}

Metrics oedometer_metrics(const OedometerResult& r, double d) {
  const OedometerRecord& t1 = r.records.front();
  const OedometerRecord& t2 = r.records.back();
  return {{"oedo_e_t1", t1.void_ratio},       {"oedo_e_t2", t2.void_ratio},
          {"oedo_e_hull_t1", t1.void_ratio_hull}, {"oedo_e_hull_t2", t2.void_ratio_hull},
          {"oedo_e_window_t1", t1.void_ratio_window}, {"oedo_e_window_t2", t2.void_ratio_window},
          {"oedo_dr_t2", t2.relative_density}, {"oedo_sigma_v_t2_Pa", t2.sigma_v},
          {"oedo_k0_t2", t2.k0},               {"oedo_z_t2", t2.z},
          {"oedo_index_log", r.index.slope_log}, {"oedo_index_linear_per_Pa", r.index.slope_linear},
          {"oedo_max_inertial", r.max_inertial}, {"oedo_max_depth_over_d", r.max_depth_run / d},
          {"oedo_wall_s", r.wall_seconds}};
}

std::vector<std::string> names_of(const Metrics& m) {
  std::vector<std::string> n;
  for (const auto& kv : m) n.push_back(kv.first);
  return n;
}
}  // namespace

double SweepOutcome::metric(const std::string& name) const {
  for (const auto& [k, v] : metrics)
    if (k == name) return v;
  return nan_v;
}

const std::vector<std::string>& deposit_metric_names() {
  static const std::vector<std::string> n = names_of(deposit_metrics(DepositionResult{}, 1));
  return n;
}

const std::vector<std::string>& oedometer_metric_names() {
  static const std::vector<std::string> n = [] {
    OedometerResult r;
    r.records.resize(1);
    return names_of(oedometer_metrics(r, 1));
  }();
  return n;
}

namespace {
namespace fs = std::filesystem;
using clk = std::chrono::steady_clock;

std::string exit_text(int code, const std::string& log) {
  const std::string why = last_error(log);
  if (!why.empty()) return why;
  if (code == 5) return "by a signal; its checkpoint is written and --resume continues it";
  if (code > 128) return "killed by signal " + std::to_string(code - 128);
  return "exit code " + std::to_string(code);
}

void classify(SweepOutcome& out, int code, const std::string& dir, const std::string& phase,
              const std::vector<std::string>& names) {
  out.code = code;
  if (code == 0) out.metrics = read_metrics(dir + "/" + phase + "_metrics.toml", names);
  if (code != 0 || out.metrics.empty()) {
    out.status = code == 5 ? "stopped" : "failed";
    out.message = exit_text(code, dir + "/" + phase + ".log");
  } else if (phase == "deposit" && out.metric("equilibrium") != 1) {
    out.status = "no_equilibrium";
    out.message = "equilibrium not reached by run.max_time";
  } else {
    out.status = "ok";
  }
}

void progress(const SweepOptions& o, const char* phase, std::size_t done, std::size_t total,
              const std::string& name, const SweepOutcome& out, const char* key, clk::time_point t0) {
  if (!o.progress) return;
  std::fprintf(stderr, "sweep: %s %zu/%zu %s: %s", phase, done, total, name.c_str(), out.status.c_str());
  if (out.status == "ok") std::fprintf(stderr, ", %s %.4f", key, out.metric(key));
  else std::fprintf(stderr, " (%s)", out.message.c_str());
  std::fprintf(stderr, "  [%.0f s]\n", std::chrono::duration<double>(clk::now() - t0).count());
}

struct Phase {
  const SweepConfig& s;
  const SweepOptions& o;
  SweepResult& res;
  std::string runs_dir;
  int jobs;
  clk::time_point t0;
  std::string dir(std::size_t i) const { return runs_dir + "/" + res.runs[i].name; }
};

// The next line of an effective config but its "# source:" comment (the
// same file may be named by another path); false at the end.
bool config_line(std::istream& in, std::string& line) {
  while (std::getline(in, line))
    if (line.rfind("# source:", 0) != 0) return true;
  return false;
}

// Where a stored effective config first differs from the one made now (""
// if nowhere); prefix: the stored file may go on after it (the oedometer's
// "# packing:" line).
std::string first_difference(const std::string& stored, const std::string& now, bool prefix = false) {
  std::istringstream a(stored), b(now);
  std::string x, y;
  for (;;) {
    const bool more_a = config_line(a, x), more_b = config_line(b, y);
    if (!more_b && (prefix || !more_a)) return "";
    if (!more_a) x = "(end)";
    if (!more_b) y = "(end)";
    if (!more_a || !more_b || x != y) return "'" + x + "' there, '" + y + "' now";
  }
}

// How a run's phase starts under --resume: kept (its metrics file reads
// back: it finished), continued from its newest checkpoint, or run afresh.
// A kept or continued run must have been made by this very config (the
// base config may have been edited since): else one error line, nothing runs.
enum class Restart { fresh, resume, kept };

Restart restart_of(const Phase& p, std::size_t i, const char* phase, const std::vector<std::string>& names,
                   const std::string& config) {
  if (!p.o.resume) return Restart::fresh;
  const std::string run = p.dir(i) + "/" + phase;
  const bool done = !read_metrics(p.dir(i) + "/" + phase + "_metrics.toml", names).empty();
  if (!done && CheckpointStore(run + "/checkpoints").files().empty()) return Restart::fresh;
  const std::string diff = first_difference(read_file_bytes(run + "/config.toml"), config, true);
  if (!diff.empty())
    throw InputError(run + "/config.toml", 0, "",
                     "differs from the config this sweep gives the run (" + diff +
                         "; was its base config edited?); --force starts the sweep again");
  return done ? Restart::kept : Restart::resume;
}

// Runs this rank's share of `tasks` (index i of task k: which[k]) and
// leaves each exit code in runs/NAME/PHASE.status; after the barrier every
// rank reads the outcome of every run in `all` (the tasks' and the runs
// kept by --resume) from the files, so all ranks agree.
void run_share(Phase& p, const char* phase, const std::vector<ProcessTask>& tasks,
               const std::vector<std::size_t>& which, const std::vector<std::size_t>& all,
               std::vector<SweepOutcome>& outs, const std::vector<std::string>& names, const char* key) {
  std::vector<ProcessTask> mine;
  std::vector<std::size_t> mine_i;
  for (std::size_t k = 0; k < tasks.size(); ++k)
    if (static_cast<int>(k % p.o.ranks) == p.o.rank) mine.push_back(tasks[k]), mine_i.push_back(which[k]);
  std::size_t done = 0;
  const auto ended = [&](std::size_t k, int code) {
    const std::size_t i = mine_i[k];
    write_file_atomic(p.dir(i) + "/" + phase + ".status", std::to_string(code) + "\n");
    SweepOutcome o;
    classify(o, code, p.dir(i), phase, names);
    progress(p.o, phase, ++done, mine.size(), p.res.runs[i].name, o, key, p.t0);
  };
  run_processes(mine, p.jobs, ended, true);  // a stop signal reaches each run once: it checkpoints (--resume)
  p.o.barrier();
  for (std::size_t i : all) {
    std::ifstream in(p.dir(i) + "/" + phase + ".status");
    int code = -1;
    if (!(in >> code)) code = -1;
    classify(outs[i], code, p.dir(i), phase, names);
    if (code < 0) outs[i].message = "no exit status: the process that ran it did not finish";
    if (outs[i].status == "failed") ++p.res.failed;
  }
}

// A --resume task continues its run from the newest checkpoint; one that
// cannot be continued (e.g. every checkpoint rejected) starts again, and
// its log says why.
template <class Fresh, class Continue>
auto continue_or_fresh(bool from_checkpoint, const Fresh& fresh, const Continue& resume) {
  if (from_checkpoint) try {
      return resume();
    } catch (const InputError& e) {
      std::fprintf(stderr, "warning: cannot continue this run (%s): running it again from the start\n", e.what());
    }
  return fresh();
}

// Under --resume, a kept run's outcome is read from its files; its status
// file is written here in case the sweep stopped between its end and that.
void keep(const Phase& p, std::size_t i, const char* phase) {
  if (p.o.rank == 0) write_file_atomic(p.dir(i) + "/" + phase + ".status", "0\n");
}

void report_resume(const Phase& p, const char* phase, std::size_t kept, std::size_t resumed, std::size_t runs) {
  if (p.o.resume && p.o.progress && p.o.rank == 0)
    std::fprintf(stderr, "sweep: resuming the %s: %zu of %zu finished before (kept), %zu continue from a checkpoint\n",
                 phase, kept, runs, resumed);
}

void deposit_phase(Phase& p) {
  std::vector<ProcessTask> tasks;
  std::vector<std::size_t> which, all;
  std::size_t kept = 0, resumed = 0;
  for (std::size_t i = 0; i < p.res.runs.size(); ++i) {
    const std::string dir = p.dir(i);
    const SweepRun& r = p.res.runs[i];
    all.push_back(i);
    const Restart how = restart_of(p, i, "deposit", deposit_metric_names(), to_toml(r.config));
    if (how == Restart::kept) {
      keep(p, i, "deposit"), ++kept;
      continue;
    }
    resumed += how == Restart::resume;
    if (p.o.rank == 0) fs::create_directories(dir);
    tasks.push_back({[&r, dir, threads = p.s.threads, from_checkpoint = how == Restart::resume] {
                       set_threads(threads);
                       const DepositionResult d = continue_or_fresh(
                           from_checkpoint, [&] { return run_deposition(r.config, {dir + "/deposit", true, false}); },
                           [&] { return resume_deposition({dir + "/deposit", true, false, true}); });
                       write_metrics(dir + "/deposit_metrics.toml", deposit_metrics(d, r.config.diameter));
                       return 0;
                     },
                     dir + "/deposit.log"});
    which.push_back(i);
  }
  report_resume(p, "depositions", kept, resumed, all.size());
  p.o.barrier();  // the run directories exist; every rank has decided what to rerun
  p.res.deposit.assign(all.size(), {});
  run_share(p, "deposit", tasks, which, all, p.res.deposit, deposit_metric_names(), "e_hull");
}

std::vector<int> group_of(const SweepRun& r, int axis) {
  std::vector<int> g = r.index;
  g[axis] = -1;
  return g;
}

int axis_index(const SweepConfig& s, const std::string& key) {
  for (std::size_t k = 0; k < s.grid.size(); ++k)
    if (s.grid[k].key == key) return static_cast<int>(k);
  return -1;
}

}  // namespace

std::vector<SweepLimits> sweep_limits(const SweepConfig& s, const SweepResult& res) {
  const int ax = axis_index(s, s.limits_over);
  if (ax < 0) return {};
  std::map<std::vector<int>, std::map<int, std::pair<double, int>>> sums;  // group -> value -> (sum e, n)
  for (std::size_t i = 0; i < res.runs.size(); ++i) {
    auto& cell = sums[group_of(res.runs[i], ax)];
    if (res.deposit[i].status != "ok") continue;
    auto& [sum, n] = cell[res.runs[i].index[ax]];
    sum += res.deposit[i].metric("e_" + s.limits_measure);
    ++n;
  }
  std::vector<SweepLimits> out;
  for (const auto& [group, values] : sums) {
    SweepLimits l;
    l.index = group;
    for (const auto& [v, sn] : values) {
      const double e = sn.first / sn.second;
      if (!l.valid || e < l.e_min) l.e_min = e, l.at_min = s.grid[ax].labels[v];
      if (!l.valid || e > l.e_max) l.e_max = e, l.at_max = s.grid[ax].labels[v];
      l.valid = true;
    }
    l.valid = values.size() >= 2 && l.e_max > l.e_min;
    out.push_back(l);
  }
  return out;
}

namespace {
const SweepLimits* limits_for(const SweepConfig& s, const SweepResult& res, const SweepRun& r) {
  const int ax = axis_index(s, s.limits_over);
  if (ax < 0) return nullptr;
  for (const SweepLimits& l : res.limits)
    if (l.index == group_of(r, ax)) return &l;
  return nullptr;
}

bool oedometer_wanted(const SweepConfig& s, const SweepRun& r) {
  if (!s.oedometer) return false;
  for (const auto& [axis, value] : s.oedo_at)
    if (s.grid[axis].numbers[r.index[axis]] != value) return false;
  return true;
}

void oedometer_phase(Phase& p) {
  std::vector<ProcessTask> tasks;
  std::vector<std::size_t> which, all;
  std::size_t kept = 0, resumed = 0;
  p.res.oedometer.assign(p.res.runs.size(), {});
  for (std::size_t i = 0; i < p.res.runs.size(); ++i) {
    const SweepRun& r = p.res.runs[i];
    SweepOutcome& out = p.res.oedometer[i];
    if (!oedometer_wanted(p.s, r)) continue;
    if (p.res.deposit[i].status != "ok") {
      out.status = "skipped", out.message = "its deposition did not finish in equilibrium";
      continue;
    }
    OedometerConfig c = p.s.oedo;
    if (!p.s.oedo_sets_limits) {
      const SweepLimits* l = limits_for(p.s, p.res, r);
      if (!l || !l->valid) {
        out.status = "skipped", out.message = "no e_min/e_max: fewer than two finished " + p.s.limits_over + " values";
        continue;
      }
      c.e_min = l->e_min, c.e_max = l->e_max;
      c.measure = p.s.limits_measure;
    }
    const std::string dir = p.dir(i);
    all.push_back(i);
    const Restart how = restart_of(p, i, "oedometer", oedometer_metric_names(), to_toml(c) + "\n");
    if (how == Restart::kept) {
      keep(p, i, "oedometer"), ++kept;
      continue;
    }
    resumed += how == Restart::resume;
    tasks.push_back({[c, dir, d = r.config.diameter, threads = p.s.threads, from_checkpoint = how == Restart::resume] {
                       set_threads(threads);
                       const OedometerResult o = continue_or_fresh(
                           from_checkpoint, [&] { return run_oedometer(c, dir + "/deposit", {dir + "/oedometer", true, false}); },
                           [&] { return resume_oedometer({dir + "/oedometer", true, false, true}); });
                       write_metrics(dir + "/oedometer_metrics.toml", oedometer_metrics(o, d));
                       return 0;
                     },
                     dir + "/oedometer.log"});
    which.push_back(i);
  }
  report_resume(p, "oedometers", kept, resumed, all.size());
  p.o.barrier();  // every rank has decided what to rerun before any run starts
  run_share(p, "oedometer", tasks, which, all, p.res.oedometer, oedometer_metric_names(), "oedo_index_log");
}

// --resume continues only the sweep that made out_dir: its sweep.toml is
// this sweep's effective config.
void check_resumable(const SweepConfig& s, const SweepOptions& o) {
  const std::string file = o.out_dir + "/sweep.toml";
  if (o.force) throw InputError(o.out_dir, 0, "--resume", "cannot be given with --force");
  if (!fs::is_regular_file(file)) throw InputError(o.out_dir, 0, "--resume", "no sweep.toml: not a sweep's output directory");
  const std::string diff = first_difference(read_file_bytes(file), to_toml(s));
  if (!diff.empty())
    throw InputError(file, 0, "--resume", "differs from the effective config of " + s.source + " (" + diff +
                                              "): only the sweep that made this directory can be resumed");
}

// A stop signal (the command's StopSignals) ends the sweep after its running
// runs have written their checkpoints, before the tables: they would be
// partial. Collective over MPI ranks: each rank marks its stop in runs/
// before a barrier, and every rank stops if any is marked (a rank that went
// on alone would wait at the next barrier for ever).
std::string stop_mark(const SweepOptions& o, int rank) { return o.out_dir + "/runs/.stop_rank" + std::to_string(rank); }

void clear_stop_marks(const SweepOptions& o) {
  std::error_code ec;
  for (int r = 0; r < o.ranks; ++r) fs::remove(stop_mark(o, r), ec);
}

void stop_if_requested(const SweepConfig& s, const SweepOptions& o) {
  if (stop_requested()) write_file_atomic(stop_mark(o, o.rank), "stop\n");
  o.barrier();
  bool any = false;
  for (int r = 0; r < o.ranks; ++r) any = any || fs::exists(stop_mark(o, r));
  if (any)
    throw RunInterrupted("the sweep was stopped by a signal; its finished runs and checkpoints are in " + o.out_dir +
                         "/runs: continue it with `softgrain sweep " + s.source + " -o " + o.out_dir + " --resume`");
}
}  // namespace

SweepResult run_sweep(const SweepConfig& s, const SweepOptions& o) {
  SweepResult res;
  res.runs = expand_sweep(s);
  if (o.resume) {
    check_resumable(s, o);
    if (o.rank == 0) clear_stop_marks(o);  // of the stop being resumed; before the first barrier
  } else if (o.rank == 0) {
    const RunDirectory out(o.out_dir, o.force);
    std::error_code ec;
    fs::remove(out.file("snapshots"), ec);  // made by RunDirectory; a sweep's snapshots are in its runs
    out.write("sweep.toml", to_toml(s));
  }
  const int jobs = o.jobs >= 0 ? o.jobs : s.jobs;
  Phase p{s, o, res, o.out_dir + "/runs", jobs > 0 ? jobs : hardware_jobs(), clk::now()};
  deposit_phase(p);
  stop_if_requested(s, o);
  res.limits = sweep_limits(s, res);
  if (s.oedometer) oedometer_phase(p);
  stop_if_requested(s, o);
  res.wall_seconds = std::chrono::duration<double>(clk::now() - p.t0).count();
  if (o.rank != 0) return res;
  const std::string dir = o.out_dir + "/";
  write_file_atomic(dir + "runs.csv", runs_csv(s, res));
  write_file_atomic(dir + "sweep.csv", sweep_csv(s, res));
  if (!s.limits_over.empty()) write_file_atomic(dir + "limits.csv", limits_csv(s, res));
  write_file_atomic(dir + "summary.json", sweep_summary_json(s, res));
  return res;
}

}  // namespace sg
