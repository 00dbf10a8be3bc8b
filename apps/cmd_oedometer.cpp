#include "apps/commands.hpp"
#include "apps/run_figures.hpp"
#include "core/oedometer.hpp"
#include "core/signals.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace sg::app {
namespace {
struct OedometerArgs {
  std::string config, packing, out = "runs/oedometer", resume;
  bool force = false, quiet = false, plot = false;
} args;
}  // namespace

void add_oedometer(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("oedometer", "Oedometer compaction of a deposited packing (seed 001, section 4)");
  cmd->add_option("config", args.config, "TOML config (docs/oedometer.md); omitted: piston at 5 cm/s to 25% strain");
  cmd->add_option("--packing", args.packing, "run directory of a finished `softgrain deposit`; required unless --resume (no default)");
  cmd->add_option("-o,--output", args.out, "run directory to create")->capture_default_str();
  cmd->add_option("--resume", args.resume,
                  "continue RUN_DIR exactly from its newest good checkpoint (config: RUN_DIR/config.toml, packing: "
                  "RUN_DIR/packing; only stop.max_time may be raised); default: a fresh run");
  cmd->add_flag("--force", args.force, "overwrite a non-empty run directory");
  cmd->add_flag("-q,--quiet", args.quiet, "no progress line on stderr");
  cmd->add_flag("--plot", args.plot, "also write timeseries.png (e against log10 sigma_v, K0 and Z against sigma_v)");
}

int run_oedometer() {
  RunOptions o{args.out, args.force, !args.quiet};
  if (!args.resume.empty()) {
    if (!args.config.empty() || !args.packing.empty())
      throw InputError(args.resume, 0, "--resume", "takes the configuration and packing from RUN_DIR; give neither");
    o.out_dir = args.resume, o.resume = true;
  } else if (args.packing.empty()) {
    throw InputError("--packing", 0, "", "required: the run directory of a finished `softgrain deposit`");
  }
  const OedometerConfig c = args.config.empty() || o.resume ? OedometerConfig{} : read_oedometer_config(args.config);
  const StopSignals stop;  // SIGINT/SIGTERM: checkpoint and the record so far, then exit 5
  const OedometerResult r = sg::run_oedometer(c, args.packing, o);
  const OedometerRecord& t1 = r.records.front();
  const OedometerRecord& t2 = r.records.back();
  std::printf("oedometer: %lld steps in %.1f s wall clock, stopped by %s\n", static_cast<long long>(r.steps),
              r.wall_seconds, r.stop_reason.c_str());
  std::printf("  t1: e = %.4f   t2: e = %.4f, sigma_v = %.4g Pa, K0 = %.3f, Z = %.2f\n", t1.void_ratio,
              t2.void_ratio, t2.sigma_v, t2.k0, t2.z);
  std::printf("  compaction index -de/dlog10(sigma_v) = %.4f over [%.3g, %.3g] Pa (%d points)\n", r.index.slope_log,
              r.index.stress_min, r.index.stress_max, r.index.points);
  std::printf("  largest inertial number %.2e; max penetration %.2e m\n", r.max_inertial, r.max_depth_run);
  if (args.plot) write_png(oedometer_figure(o.out_dir + "/timeseries.csv"), o.out_dir + "/timeseries.png", true);
  std::printf("results in %s/ (summary.json, timeseries.csv, snapshots/t1.h5, t2.h5%s)\n", o.out_dir.c_str(),
              args.plot ? ", timeseries.png" : "");
  return 0;
}

}  // namespace sg::app
