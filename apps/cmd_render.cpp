// softgrain render: a PNG picture of a snapshot (apps/render.hpp).
#include "apps/commands.hpp"
#include "apps/render.hpp"
#include "apps/run_figures.hpp"
#include "geometry/input_error.hpp"

#include <cstdio>
#include <string>

namespace sg::app {
namespace {
struct RenderArgs {
  std::string snapshot, out = "packing.png", colour = "kind", title;
  bool forces = false, force = false;
  int width = 1000;
  double max_line = 6;
} args;
}  // namespace

void add_render(CLI::App& app) {
  CLI::App* c = app.add_subcommand("render", "Picture of a snapshot: grains (soft grains deformed), walls, "
                                             "optional force chains (PNG)");
  c->add_option("snapshot", args.snapshot, "snapshot (.h5, docs/snapshot_schema.md)")->required();
  c->add_option("-o,--output", args.out, "PNG to write")->capture_default_str();
  c->add_option("--colour,--color", args.colour,
                "fill: kind (rigid polygon / disk / soft), speed (|v| [m/s]), omega [rad/s], material")
      ->capture_default_str();
  c->add_flag("--forces", args.forces, "draw force chains: centre-to-centre lines, width proportional to the "
                                       "pair force (pairs under half a pixel left out)");
  c->add_option("--max-line", args.max_line, "force-chain width of the largest pair force [px]")->capture_default_str();
  c->add_option("--width", args.width, "picture width [px] (height from the packing's aspect)")->capture_default_str();
  c->add_option("--title", args.title, "title line; default: time, grain and contact counts");
  c->add_flag("--force", args.force, "overwrite an existing PNG");
}

int run_render() {
  RenderOptions o;
  if (!parse_colouring(args.colour, o.colour))
    throw InputError("--colour", 0, "", "unknown colouring '" + args.colour + "' (kind, speed, omega, material)");
  if (args.width < 200 || args.width > 20000) throw InputError("--width", 0, "", "must be in [200, 20000] px");
  if (!(args.max_line >= 1 && args.max_line <= 100)) throw InputError("--max-line", 0, "", "must be in [1, 100] px");
  o.forces = args.forces, o.width = args.width, o.max_line = args.max_line, o.title = args.title;
  const SnapshotData s = read_snapshot(args.snapshot);
  const cv::Mat3b m = render_snapshot(s, o);
  write_png(m, args.out, args.force);
  std::printf("render: %s (%d x %d px, %zu grains, %zu contacts)\n", args.out.c_str(), m.cols, m.rows, s.kind.size(),
              s.contact_a.size());
  return 0;
}

}  // namespace sg::app
