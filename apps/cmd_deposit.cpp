#include "apps/commands.hpp"
#include "apps/run_figures.hpp"
#include "core/deposition.hpp"
#include "core/signals.hpp"
#include "geometry/input_error.hpp"

#include <cstdio>
#include <string>

namespace sg::app {
namespace {
struct DepositArgs {
  std::string config, out = "runs/deposit", resume;
  bool force = false, quiet = false, plot = false;
} args;
CLI::App* cmd = nullptr;
}  // namespace

void add_deposit(CLI::App& app) {
  cmd = app.add_subcommand("deposit", "Gravity deposition of angular grains in a box (seed 001, section 3)");
  cmd->add_option("config", args.config, "TOML config (docs/config.md); omitted: the built-in default, "
                                         "300 angular grains of d = 4 cm, mu = 0.5");
  cmd->add_option("-o,--output", args.out, "run directory to create")->capture_default_str();
  cmd->add_flag("--force", args.force, "overwrite a non-empty run directory");
  cmd->add_flag("-q,--quiet", args.quiet, "no progress line on stderr");
  cmd->add_option("--resume", args.resume,
                  "continue RUN_DIR exactly from its newest good checkpoint (config: RUN_DIR/config.toml, "
                  "where only run.max_time may be changed); default: a fresh run");
  cmd->add_flag("--plot", args.plot, "also write timeseries.png (kinetic energy, void ratio, Z against time)");
}

int run_deposit() {
  if (!args.resume.empty() && !args.config.empty())
    throw InputError(args.config, 0, "", "--resume takes its configuration from RUN_DIR/config.toml; give no config file");
  const StopSignals stop;  // SIGINT/SIGTERM: checkpoint, then exit 5 (apps/main.cpp)
  RunOptions o{args.out, args.force, !args.quiet};
  if (!args.resume.empty()) o.out_dir = args.resume, o.resume = true;
  DepositionConfig c = o.resume             ? read_deposition_config(o.out_dir + "/config.toml")
                       : args.config.empty() ? DepositionConfig{}
                                             : read_deposition_config(args.config);
  const DepositionResult r = run_deposition(c, o);
  std::printf("deposit: %d grains, %lld steps, %.3f s simulated in %.1f s wall clock\n", c.count,
              static_cast<long long>(r.steps), r.time, r.wall_seconds);
  std::printf("  equilibrium %s (kinetic ratio %.2e, unbalanced ratio %.4f)\n",
              r.equilibrium ? "reached" : "NOT reached by run.max_time", r.kinetic_ratio, r.unbalanced_ratio);
  std::printf("  void ratio: hull %.4f, window %.4f; Z = %.2f; max penetration %.2e m (%.3f%% of d)\n",
              r.void_ratio.hull, r.void_ratio.window, r.coordination.z, r.max_depth,
              100 * r.max_depth / c.diameter);
  std::printf("  energy balance residual %.3f%% of the gravitational energy released\n", 100 * r.energy_residual);
  std::printf("  step stability ratio %.3f at the end, %.3f at most (t = %.3f s)\n", r.stability_ratio,
              r.max_stability_ratio, r.max_stability_time);
  if (r.max_stability_ratio > 1)
    std::fprintf(stderr,
                 "warning: the time step was beyond the linear stability limit of the contact dashpots (ratio %.2f > 1 "
                 "at t = %.3f s): some grains oscillate with period 2 dt, which keeps the unbalanced force up; "
                 "a smaller time.safety removes it (docs/design.md, \"Stable step\")\n",
                 r.max_stability_ratio, r.max_stability_time);
  if (args.plot)
    write_png(deposition_figure(o.out_dir + "/timeseries.csv", c.kinetic_ratio), o.out_dir + "/timeseries.png", true);
  std::printf("results in %s/ (summary.json, timeseries.csv, final.h5, snapshots/%s)\n", o.out_dir.c_str(),
              args.plot ? ", timeseries.png" : "");
  return r.equilibrium ? 0 : 4;
}

int run_selected(CLI::App& app) {
  if (app.got_subcommand("deposit")) return run_deposit();
  if (app.got_subcommand("shapes")) return run_shapes();
  if (app.got_subcommand("pores")) return run_pores();
  if (app.got_subcommand("oedometer")) return run_oedometer();
  if (app.got_subcommand("biaxial")) return run_biaxial();
  if (app.got_subcommand("sweep")) return run_sweep_command();
  if (app.got_subcommand("render")) return run_render();
  if (app.got_subcommand("export-vtk")) return run_export_vtk();
  if (app.got_subcommand("config-reference")) return run_config_reference();
  if (app.got_subcommand("analyze")) return run_analyze();
  if (app.got_subcommand("diagnose")) return run_diagnose();
  if (app.got_subcommand("permeability")) return run_permeability();
  return 1;
}

}  // namespace sg::app
