#include "apps/commands.hpp"
#include "apps/mpi_farm.hpp"
#include "apps/run_figures.hpp"
#include "core/signals.hpp"
#include "core/sweep.hpp"

#include <cstdio>
#include <string>

namespace sg::app {
namespace {
struct SweepArgs {
  std::string config, out = "runs/sweep";
  bool force = false, quiet = false, plot = false, resume = false;
  int jobs = -1;
} args;
}  // namespace

void add_sweep(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "sweep", "A grid of depositions (config overrides x seeds), each its own process, optionally followed by "
               "oedometers; one CSV of means and std over seeds, and e_min/e_max (docs/sweep.md)");
  cmd->add_option("config", args.config, "sweep TOML (docs/sweep.md)")->required();
  cmd->add_option("-o,--output", args.out, "directory to create")->capture_default_str();
  cmd->add_option("-j,--jobs", args.jobs, "runs at once (default: sweep.jobs, 0 = one per core)");
  cmd->add_flag("--force", args.force, "overwrite a non-empty output directory");
  cmd->add_flag("--resume", args.resume,
                "continue the sweep in the output directory: keep its finished runs, continue the others from "
                "their checkpoints (docs/sweep.md)");
  cmd->add_flag("-q,--quiet", args.quiet, "no line per finished run on stderr");
  cmd->add_flag("--plot", args.plot, "also write void_ratio.png: mean e +- std against the limits axis (else the first)");
}

int run_sweep_command() {
  const SweepConfig s = read_sweep_config(args.config);
  const StopSignals stop;  // SIGINT/SIGTERM: the runs checkpoint and stop, then exit 5 (--resume continues)
  MpiFarm farm(nullptr, nullptr);  // `mpirun -np N softgrain sweep`: the runs spread over N ranks
  SweepOptions o{args.out, args.force, !args.quiet, args.jobs, args.resume};
  o.rank = farm.rank(), o.ranks = farm.ranks(), o.barrier = farm.barrier();
  if (o.ranks > 1 && args.jobs < 0) o.jobs = 1;  // one run per rank unless told otherwise
  const SweepResult r = run_sweep(s, o);
  if (o.rank != 0) return 0;
  int ok = 0;
  for (const SweepOutcome& d : r.deposit) ok += d.status == "ok";
  std::printf("sweep: %zu runs, %d in equilibrium, %d failed, %.1f s wall clock\n", r.runs.size(), ok, r.failed,
              r.wall_seconds);
  for (const SweepLimits& l : r.limits)
    if (l.valid) std::printf("  e_min %.4f (%s = %s), e_max %.4f (%s = %s)\n", l.e_min, s.limits_over.c_str(),
                             l.at_min.c_str(), l.e_max, s.limits_over.c_str(), l.at_max.c_str());
  const bool plot = args.plot && !s.grid.empty();
  if (plot) {
    std::vector<std::string> axes;
    for (const SweepAxis& a : s.grid) axes.push_back(a.key);
    const std::string x = s.limits_over.empty() ? axes.front() : s.limits_over;
    write_png(sweep_figure(args.out + "/sweep.csv", axes, x, s.limits_measure), args.out + "/void_ratio.png", true);
  }
  std::printf("results in %s/ (runs.csv, sweep.csv%s, summary.json, runs/%s)\n", args.out.c_str(),
              s.limits_over.empty() ? "" : ", limits.csv", plot ? ", void_ratio.png" : "");
  return r.failed > 0 ? 6 : 0;  // 6: finished, some runs failed (5 is a signal stop)
}

}  // namespace sg::app
