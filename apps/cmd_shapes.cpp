#include "apps/commands.hpp"
#include "geometry/descriptors.hpp"
#include "geometry/input_error.hpp"
#include "geometry/shape_generator.hpp"
#include "geometry/shape_import.hpp"
#include "geometry/shape_io.hpp"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <string>

namespace sg::app {
namespace {
struct ShapesArgs {
  geom::ShapeTarget target;
  geom::ImportOptions import;
  std::string out, file, photo;
  bool force = false;
} args;
CLI::App *gen = nullptr, *desc = nullptr, *imp = nullptr;

void print(const geom::ShapeDescriptors& d) {
  std::printf("  roundness %.4f (Wadell, corner circles / inscribed circle)\n", d.roundness);
  std::printf("  sphericity %.4f (circle ratio R_inscribed / R_circumscribed)\n", d.sphericity);
  std::printf("  aspect ratio %.4f, convexity %.4f, corners %d\n", d.aspect_ratio, d.convexity, d.corner_count);
  std::printf("  area %.6e m^2, perimeter %.6e m, equivalent diameter %.6e m\n", d.area, d.perimeter,
              d.equivalent_diameter);
}
}  // namespace

void add_shapes(CLI::App& app) {
  CLI::App* s = app.add_subcommand("shapes", "Grain outlines: generate, import from a photograph, describe shape files");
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
  imp = s->add_subcommand("import", "Outline of one grain from a photograph or scan (threshold, contour, "
                                    "sub-pixel edge at the 50% grey level, smoothing, simplification, CGAL "
                                    "validity check and repair) written as a shape file (docs/shapes.md)");
  imp->add_option("photo", args.photo, "image of one grain (.png, .jpg, .tif, ...)")->required();
  imp->add_option("--px-per-mm", args.import.px_per_mm, "image resolution [px/mm]")->required();
  imp->add_option("--threshold", args.import.threshold, "grey level [0, 255]: grain where level < T; "
                                                        "default: Otsu's level between the two modes (the "
                                                        "edge itself is placed at the 50% level)");
  imp->add_flag("--invert", args.import.invert, "grain bright on a dark background");
  imp->add_option("--smooth", args.import.smooth, "Gaussian sigma along the traced contour [px] (removes the pixel "
                                                  "staircase; 0: none)")->capture_default_str();
  imp->add_option("--simplify", args.import.simplify, "Douglas-Peucker tolerance [px]; 0 keeps every boundary "
                                                      "point")->capture_default_str();
  imp->add_option("-o,--output", args.out, "shape file to write (TOML, e.g. data/shapes/NAME.toml)")->required();
  imp->add_flag("--force", args.force, "overwrite an existing shape file");
  desc = s->add_subcommand("describe", "Measure the descriptors of a shape file");
  desc->add_option("file", args.file, "shape file (TOML)")->required();
}

int run_import() {
  if (!args.force && std::filesystem::exists(args.out))
    throw InputError(args.out, 0, "", "exists (use --force to overwrite)");
  if (args.import.simplify < 0) throw InputError("--simplify", 0, "", "must be >= 0");
  if (args.import.smooth < 0 || args.import.smooth > 50) throw InputError("--smooth", 0, "", "must be in [0, 50] px");
  if (args.import.threshold > 256) throw InputError("--threshold", 0, "", "must be in [0, 256]");
  // Checked first: OpenCV would print its own warning for a missing file.
  if (!std::filesystem::is_regular_file(args.photo)) throw InputError(args.photo, 0, "", "no such image file");
  const cv::Mat img = cv::imread(args.photo, cv::IMREAD_GRAYSCALE);
  const geom::ImportResult r = geom::import_outline(img, args.import, args.photo);
  geom::ShapeFile f;
  f.name = std::filesystem::path(args.out).stem().string();
  f.outline = r.outline;
  char src[400];
  std::snprintf(src, sizeof src, "imported: %s at %.6g px/mm, threshold %d, smooth %.3g px, simplify %.3g px",
                std::filesystem::path(args.photo).filename().string().c_str(), args.import.px_per_mm, r.threshold,
                args.import.smooth, args.import.simplify);
  f.source = src;
  geom::write_shape_file(args.out, f);
  std::printf("wrote %s (%zu vertices from %d boundary pixels; %d%s, %d repair%s)\n", args.out.c_str(),
              r.outline.size(), r.boundary_pixels, r.components, r.components == 1 ? " component" : " components, the largest kept",
              r.repairs, r.repairs == 1 ? "" : "s");
  print(geom::describe(r.outline));
  return 0;
}

int run_shapes() {
  if (imp->parsed()) return run_import();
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
