#pragma once
// Running a sweep (core/sweep_config.hpp): every deposition of the grid as
// an independent process, then e_min/e_max per group, then the oedometers,
// then one CSV per level (runs.csv: each run; sweep.csv: mean and sample
// standard deviation over the seeds of each grid point; limits.csv).
// A failed run is reported in its row and leaves the others untouched.
#include "core/sweep_config.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sg {

struct SweepOutcome {
  int code = -1;           // exit code of the run's process; -1: not run
  std::string status;      // ok, no_equilibrium, failed, skipped
  std::string message;     // why it failed or was skipped
  std::vector<std::pair<std::string, double>> metrics;
  double metric(const std::string& name) const;  // NaN when absent
};

// Densest and loosest mean void ratio (hull method, seed 001) over the
// `limits_over` axis for one combination of the other axes.
struct SweepLimits {
  std::vector<int> index;  // value index per axis; -1 on the limits axis
  double e_min = 0, e_max = 0;
  std::string at_min, at_max;  // the limits-axis values that gave them
  bool valid = false;          // at least two values with a finished run
};

struct SweepResult {
  std::vector<SweepRun> runs;
  std::vector<SweepOutcome> deposit, oedometer;
  std::vector<SweepLimits> limits;
  int failed = 0;            // runs (deposition or oedometer) that failed
  double wall_seconds = 0;
};

struct SweepOptions {
  std::string out_dir;
  bool force = false;
  bool progress = true;  // one line on stderr per finished run
  int jobs = -1;         // overrides sweep.jobs when >= 0
  // Continue out_dir, a sweep stopped before its end (docs/sweep.md,
  // "Resuming"): finished runs are kept, runs with a checkpoint continue
  // from it, the others start again.
  bool resume = false;
  // Task farming over processes on several machines (MPI, apps/mpi_farm):
  // this process runs the runs with index % ranks == rank; barrier() waits
  // for every rank (the output directory is on a shared file system); rank 0
  // makes the directory and writes the tables. One rank: a local sweep.
  int rank = 0, ranks = 1;
  std::function<void()> barrier = [] {};
};

// Runs the sweep and writes OUT (sweep.toml, runs/, runs.csv, sweep.csv,
// limits.csv, summary.json).
SweepResult run_sweep(const SweepConfig& s, const SweepOptions& o);

// e_min/e_max per group from the finished depositions (status ok).
std::vector<SweepLimits> sweep_limits(const SweepConfig& s, const SweepResult& r);

// The tables run_sweep writes (CSV with a header row; SI units in the
// column names; empty cells where a value does not apply).
std::string runs_csv(const SweepConfig& s, const SweepResult& r);
std::string sweep_csv(const SweepConfig& s, const SweepResult& r);
std::string limits_csv(const SweepConfig& s, const SweepResult& r);
std::string sweep_summary_json(const SweepConfig& s, const SweepResult& r);

// The names of the per-run metrics, in CSV column order.
const std::vector<std::string>& deposit_metric_names();
const std::vector<std::string>& oedometer_metric_names();

}  // namespace sg
