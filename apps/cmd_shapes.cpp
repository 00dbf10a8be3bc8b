#include "apps/commands.hpp"
#include "geometry/descriptors.hpp"
#include "geometry/shape_generator.hpp"
#include "geometry/shape_io.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

namespace sg::app {
namespace {
struct ShapesArgs {
  geom::ShapeTarget target;
  std::string out, file;
} args;
CLI::App *gen = nullptr, *desc = nullptr;

void print(const geom::ShapeDescriptors& d) {
  std::printf("  roundness %.4f (Wadell, corner circles / inscribed circle)\n", d.roundness);
  std::printf("  sphericity %.4f (circle ratio R_inscribed / R_circumscribed)\n", d.sphericity);
  std::printf("  aspect ratio %.4f, convexity %.4f, corners %d\n", d.aspect_ratio, d.convexity, d.corner_count);
  std::printf("  area %.6e m^2, perimeter %.6e m, equivalent diameter %.6e m\n", d.area, d.perimeter,
              d.equivalent_diameter);
}
}  // namespace

void add_shapes(CLI::App& app) {
  CLI::App* s = app.add_subcommand("shapes", "Grain outlines: generate and describe shape files");
  s->require_subcommand(1);
  gen = s->add_subcommand("generate", "Generate an angular outline with target roundness and sphericity");
  gen->add_option("--roundness", args.target.roundness, "target Wadell roundness [-]")->capture_default_str();
  gen->add_option("--sphericity", args.target.sphericity, "target circle-ratio sphericity [-]")->capture_default_str();
  gen->add_option("--diameter", args.target.equivalent_diameter, "equivalent diameter [m]")->capture_default_str();
  gen->add_option("--seed", args.target.seed, "random seed")->capture_default_str();
  gen->add_option("--tolerance", args.target.tolerance,
                  "accept when |roundness - target| and |sphericity - target| are below this [-] "
                  "(data/shapes used 0.01)")->capture_default_str();
  gen->add_option("-o,--output", args.out, "shape file to write (TOML)")->required();
  desc = s->add_subcommand("describe", "Measure the descriptors of a shape file");
  desc->add_option("file", args.file, "shape file (TOML)")->required();
}

int run_shapes() {
  if (gen->parsed()) {
    const geom::GeneratedShape g = geom::generate_shape(args.target);
    geom::ShapeFile f;
    f.name = std::filesystem::path(args.out).stem().string();
    f.outline = g.outline;
    f.descriptors = g.measured;
    f.seed = args.target.seed;
    char src[160];
    std::snprintf(src, sizeof src, "generated: seed %llu, target roundness %.2f, sphericity %.2f",
                  static_cast<unsigned long long>(args.target.seed), args.target.roundness,
                  args.target.sphericity);
    f.source = src;
    geom::write_shape_file(args.out, f);
    std::printf("wrote %s (%zu vertices, %d candidates tried)\n", args.out.c_str(), g.outline.size(),
                g.candidates_tried);
    print(g.measured);
    return 0;
  }
  const geom::ShapeFile f = geom::read_shape_file(args.file);
  std::printf("%s: %zu vertices\n", args.file.c_str(), f.outline.size());
  print(geom::describe(f.outline));
  return 0;
}

}  // namespace sg::app
