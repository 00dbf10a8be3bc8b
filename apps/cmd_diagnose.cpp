// softgrain diagnose DATASET.toml --model BASELINE.toml -o OUT (issue 7;
// docs/discrepancy.md). Every input is read and every simulation config
// built before OUT is created, so bad input leaves nothing behind.
#include "apps/commands.hpp"
#include "apps/diagnose.hpp"
#include "core/run_output.hpp"
#include "geometry/input_error.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

namespace sg::app {
namespace {
namespace fs = std::filesystem;

struct DiagnoseArgs {
  std::string dataset, model, out = "runs/diagnose";
  bool force = false, quiet = false, check = false;
  int jobs = -1;
} args;
}  // namespace

void add_diagnose(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "diagnose", "Measured data in, cause out: calibrate a baseline on the calibration series, show its misfit, rank "
                  "candidate mechanisms by residual signature, extend and recalibrate, name the cause by held-out "
                  "error and BIC (docs/discrepancy.md)");
  cmd->add_option("dataset", args.dataset, "dataset manifest TOML (docs/dataset.md)")->required();
  cmd->add_option("-m,--model", args.model, "baseline model TOML (docs/discrepancy.md)")->required();
  cmd->add_option("-o,--output", args.out, "directory to create")->capture_default_str();
  cmd->add_option("-j,--jobs", args.jobs, "simulations at once (default: diagnose.jobs of the model, 0 = one per core)");
  cmd->add_flag("--force", args.force, "overwrite a non-empty output directory");
  cmd->add_flag("-q,--quiet", args.quiet, "no line per evaluation on stderr");
  cmd->add_flag("--check", args.check, "read and check the dataset and the model (every series' config built), "
                                       "then stop: nothing runs, no output directory");
}

int run_diagnose() {
  const Dataset data = read_dataset(args.dataset);
  DiagnoseModel model = read_diagnose_model(args.model);
  if (args.jobs >= 0) model.jobs = args.jobs;
  if (args.check) {
    check_diagnosis_inputs(data, model);
    input_warnings(model);
    std::printf("diagnose --check: %zu series, %zu for calibration; inputs are valid\n", data.series.size(),
                model.calibration.size());
    return 0;
  }
  check_output_dir(args.out, args.force);
  std::error_code ec;
  check_diagnosis_inputs(data, model);  // before OUT exists
  fs::remove_all(args.out + "/sims", ec);
  fs::create_directories(args.out, ec);
  if (ec) throw InputError(args.out, 0, "", "cannot create the output directory: " + ec.message());
  const Diagnosis d = run_diagnosis(data, model, args.out, args.quiet);
  write_diagnosis_report(d, data, args.out);
  std::printf("diagnose: %s\n  baseline RMSE calibration %.4f, held-out %.4f; %d simulations, %.1f s wall clock\n",
              d.verdict.c_str(), d.baseline.rmse_cal, d.baseline.rmse_held, d.simulations, d.wall_seconds);
  std::printf("results in %s/ (report.md, report.json, curves.csv, fit.png, residuals.png, sims/)\n", args.out.c_str());
  return 0;
}

}  // namespace sg::app
