// softgrain export-vtk: ParaView files (core/vtk_output.hpp) for the
// snapshots of a finished run.
#include "apps/commands.hpp"
#include "core/vtk_output.hpp"

#include <cstdio>
#include <string>

namespace sg::app {
namespace {
struct ExportArgs {
  std::string run_dir, packing;
  bool force = false;
} args;
}  // namespace

void add_export_vtk(CLI::App& app) {
  CLI::App* c = app.add_subcommand("export-vtk", "ParaView files of a run: RUN_DIR/vtk/*.vtp (one per snapshot) and "
                                                 "vtk/series.pvd (time series); SI units, fields in docs/vtk_output.md");
  c->add_option("run_dir", args.run_dir, "run directory with snapshots/*.h5 (deposit or oedometer)")->required();
  c->add_option("--packing", args.packing, "deposition run whose config.toml describes the soft grains (needed for "
                                           "an oedometer run with soft grains); default: RUN_DIR");
  c->add_flag("--force", args.force, "replace an existing RUN_DIR/vtk/");
}

int run_export_vtk() {
  const ExportResult r = export_vtk(args.run_dir, args.packing.empty() ? args.run_dir : args.packing, args.force);
  std::printf("export-vtk: %d snapshots -> %s/ (series.pvd: open it in ParaView)\n", r.files, r.dir.c_str());
  return 0;
}

}  // namespace sg::app
