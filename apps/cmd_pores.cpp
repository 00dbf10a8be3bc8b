// softgrain pores: pore size distribution of a snapshot or of a binary image
// of a specimen section (seed 001 section 5; docs/pores.md). Every input,
// region and resolution is checked, and the memory need estimated, before
// any heavy work; the outputs are assembled in OUT.tmp-PID and renamed to OUT
// at the end, so a failed run leaves no half-written OUT.
#include "apps/commands.hpp"
#include "apps/pore_figures.hpp"
#include "core/run_output.hpp"
#include "core/snapshot.hpp"
#include "geometry/input_error.hpp"
#include "geometry/pore_report.hpp"
#include "geometry/pore_roi.hpp"
#include "geometry/pore_scene.hpp"
#include "geometry/raster.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace sg::app {
namespace {
namespace fs = std::filesystem;
using clk = std::chrono::steady_clock;
double since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

struct PoresArgs {
  std::string input;
  std::vector<std::string> compare, labels;
  std::string out;
  double px_per_mm = 0;        // [px/mm]; 0: recommended (snapshots)
  std::vector<double> roi;     // [m] x0, y0, x1, y1
  bool chambers = false, include_border = false, force = false, invert = false, write_mask = false;
  double min_radius = 0;       // [m]
  double bin = 0;              // [m]
  double max_memory_gb = 0;    // [GB]; 0: what the system has available
  double chamber_sigma = 0;    // [px]; 0: the default
  int peak_radius = 0;         // [px]; 0: the default
  int threshold = -1;
  int png_max = 3000;
  int threads = 0;             // OpenCV threads; 0: its default (all cores)
} args;
CLI::App* cmd = nullptr;

// One input, read and checked; its region and raster size decided.
struct Source {
  std::string path, label;
  bool image = false;
  double time = 0;             // [s] snapshot time
  int grains = 0, soft = 0, disks = 0;
  double d50 = 0;              // [m] median equivalent diameter
  geom::Solids solids;
  std::vector<Vec2> nodes;
  cv::Mat1b image_mask;        // images: the cropped region, 1 void
  geom::Roi roi;
  double pixel = 0;            // [m]
  double px_per_mm = 0;
  std::string resolution_rule;
  double raster_px = 0;
};

bool is_image_path(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".tif" || e == ".tiff" || e == ".bmp" || e == ".pgm" || e == ".pbm";
}

double available_memory_bytes() {
  double avail = INFINITY;
  std::ifstream mi("/proc/meminfo");
  for (std::string key; mi >> key;) {
    double kb = 0;
    mi >> kb;
    if (key == "MemAvailable:") avail = kb * 1024;
    mi.ignore(1 << 20, '\n');
  }
  std::ifstream lim("/sys/fs/cgroup/memory.max"), cur("/sys/fs/cgroup/memory.current");
  std::string l;
  double used = 0;
  if (lim >> l && l != "max" && cur >> used) avail = std::min(avail, std::stod(l) - used);
  return avail;
}

void load_snapshot(Source& s) {
  const SnapshotData d = read_snapshot(s.path);
  s.time = d.time;
  geom::PoreScene sc =
      geom::pore_scene(d.kind, d.area, d.position, d.contour_offset, d.contour, d.wall_a, d.wall_b, s.path);
  s.solids = std::move(sc.solids);
  s.nodes = std::move(sc.nodes);
  s.d50 = sc.d50;
  s.grains = sc.grains, s.soft = sc.soft, s.disks = sc.disks;
  const geom::Container box = sc.box;
  if (args.roi.empty()) {
    s.roi = geom::default_roi(box, s.nodes, s.d50, !args.compare.empty());
    if (s.roi.empty()) {
      char b[256];
      std::snprintf(b, sizeof b,
                    "empty region of interest: the packing's top (y = %.4g m) is not above its bottom (y = %.4g m); "
                    "give --roi X0,Y0,X1,Y1",
                    s.roi.hi.y(), s.roi.lo.y());
      throw InputError(s.path, 0, "roi", b);
    }
  } else {
    s.roi = geom::user_roi({args.roi[0], args.roi[1]}, {args.roi[2], args.roi[3]}, box);
    if (s.roi.empty()) throw InputError("--roi", 0, "", "the region of interest lies outside the container");
  }
}

// libpng and libtiff print their own complaints about a damaged file on
// stderr; the user gets our one error line instead.
cv::Mat read_image_quietly(const std::string& path) {
  std::fflush(stderr);
  const int saved = dup(2);
  FILE* null = std::fopen("/dev/null", "w");
  if (saved >= 0 && null) dup2(fileno(null), 2);
  cv::Mat im;
  try {
    im = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    im = cv::Mat();
  }
  if (saved >= 0) dup2(saved, 2), close(saved);
  if (null) std::fclose(null);
  return im;
}

void load_image(Source& s) {
  cv::Mat im = read_image_quietly(s.path);
  if (im.empty()) throw InputError(s.path, 0, "", "cannot read the image (PNG or TIFF expected)");
  if (im.channels() == 3) cv::cvtColor(im, im, cv::COLOR_BGR2GRAY);
  else if (im.channels() == 4) cv::cvtColor(im, im, cv::COLOR_BGRA2GRAY);
  if (im.depth() != CV_8U && im.depth() != CV_16U)
    throw InputError(s.path, 0, "", "unsupported pixel type (8- or 16-bit grey levels expected)");
  double lo = 0, hi = 0;
  cv::minMaxLoc(im, &lo, &hi);
  cv::Mat1b v;
  if (args.threshold < 0) {
    if (lo == hi) throw InputError(s.path, 0, "", "the image has one grey level: no solid or no void");
    if (cv::countNonZero((im != lo) & (im != hi)) > 0)
      throw InputError(s.path, 0, "", "not a binary image (more than two grey levels); give --threshold T (void: value >= T)");
    v = im == hi;
  } else {
    v = im >= args.threshold;
  }
  if (args.invert) cv::bitwise_not(v, v);
  const double px = s.pixel;
  cv::Rect crop(0, 0, v.cols, v.rows);
  if (!args.roi.empty()) {
    const int c0 = static_cast<int>(std::lround(args.roi[0] / px)), c1 = static_cast<int>(std::lround(args.roi[2] / px));
    const int r0 = v.rows - static_cast<int>(std::lround(args.roi[3] / px));
    const int r1 = v.rows - static_cast<int>(std::lround(args.roi[1] / px));
    crop = cv::Rect(cv::Point(c0, r0), cv::Point(c1, r1)) & cv::Rect(0, 0, v.cols, v.rows);
    if (crop.area() == 0) throw InputError("--roi", 0, "", "the region of interest lies outside the image");
  }
  s.image_mask = v(crop) & 1;  // 255 -> 1
  s.roi.lo = Vec2(crop.x * px, (v.rows - crop.y - crop.height) * px);
  s.roi.hi = s.roi.lo + Vec2(crop.width, crop.height) * px;
  s.roi.rule = args.roi.empty() ? "the whole image (all sides cuts)" : "--roi, clipped to the image (all sides cuts)";
  s.raster_px = static_cast<double>(crop.area());
}

// Reads the input and decides region and resolution; throws InputError.
Source prepare(const std::string& path, double px_per_mm) {
  Source s;
  s.path = path;
  s.label = fs::path(path).stem().string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "", "no such file");
  s.image = is_image_path(path);
  if (s.image) {
    if (!(px_per_mm > 0)) throw InputError("--px-per-mm", 0, "", "required for an image (its pixel size)");
    s.px_per_mm = px_per_mm;
    s.pixel = 1e-3 / px_per_mm;
    s.resolution_rule = "--px-per-mm (the image's pixel size)";
    load_image(s);
    return s;
  }
  load_snapshot(s);
  if (px_per_mm > 0) {
    s.px_per_mm = px_per_mm;
    s.resolution_rule = "--px-per-mm";
  } else {
    s.px_per_mm = geom::recommended_px_per_d50 / (s.d50 * 1e3);
    char b[128];
    std::snprintf(b, sizeof b, "recommended: %.0f px per median grain diameter d50", geom::recommended_px_per_d50);
    s.resolution_rule = b;
  }
  s.pixel = 1e-3 / s.px_per_mm;
  s.raster_px = geom::roi_raster_pixels(s.roi, s.pixel);
  return s;
}

void check_memory(const Source& s) {
  const double budget = args.max_memory_gb > 0 ? args.max_memory_gb * 1e9 : available_memory_bytes();
  const double need = static_cast<double>(geom::pore_analysis_bytes(1, 1, args.chambers)) * s.raster_px;
  const double w = (s.roi.hi.x() - s.roi.lo.x()) / s.pixel, h = (s.roi.hi.y() - s.roi.lo.y()) / s.pixel;
  const double fits = s.px_per_mm * std::sqrt(std::min(budget / need, 2147483647.0 / s.raster_px));
  char b[320];
  if (s.raster_px > 2147483647.0) {
    std::snprintf(b, sizeof b, "%.4g px/mm gives a %.0f x %.0f px raster, more than 2^31 pixels (at most %.3g px/mm)",
                  s.px_per_mm, w, h, fits);
    throw InputError("--px-per-mm", 0, "", b);
  }
  if (need > budget) {
    std::snprintf(b, sizeof b,
                  "%.4g px/mm needs a %.0f x %.0f px raster and about %.3g GB; %.3g GB are available (at most %.3g px/mm "
                  "fits)",
                  s.px_per_mm, w, h, need / 1e9, budget / 1e9, fits);
    throw InputError(s.image ? s.path : "--px-per-mm", 0, "", b);
  }
}

geom::ChamberOptions chamber_options(const Source& s) {
  geom::ChamberOptions c = s.image ? geom::ChamberOptions{} : geom::chamber_options_for(s.d50, s.pixel);
  if (args.chamber_sigma > 0) c.sigma = args.chamber_sigma;
  if (args.peak_radius > 0) c.peak_radius = args.peak_radius;
  return c;
}

struct Analysis {
  geom::PoreReport rep;
  double raster_s = 0, total_s = 0;
};

Analysis analyse(const Source& s, double bin, int bins) {
  Analysis a;
  const auto t0 = clk::now();
  geom::PoreReportOptions o;
  o.analysis.chambers = args.chambers;
  o.analysis.chamber = chamber_options(s);
  // Snapshots: pores below 1% of d50 are contact slivers (never below 2 px).
  o.min_radius = args.min_radius > 0 ? args.min_radius : s.image ? 0 : geom::min_counted_radius_per_d50 * s.d50;
  o.include_border = args.include_border;
  o.bin_width = bin;
  o.bins = bins;
  geom::PixelGrid grid;
  cv::Rect inner;
  cv::Mat1b mask;
  if (s.image) {
    grid.lo = s.roi.lo;
    grid.pixel = s.pixel;
    grid.cols = s.image_mask.cols;
    grid.rows = s.image_mask.rows;
    inner = cv::Rect(0, 0, grid.cols, grid.rows);
    mask = s.image_mask;
  } else {
    const geom::RoiRaster rr = geom::roi_raster(s.roi, s.pixel);
    grid = rr.grid;
    inner = rr.inner;
    mask = geom::rasterise(s.solids, grid);
  }
  a.raster_s = since(t0);
  if (cv::countNonZero(mask) == mask.rows * mask.cols)
    throw InputError(s.path, 0, "roi", "no solid in the region of interest: the inscribed radius is unbounded");
  a.rep = geom::pore_report(mask, grid, inner, o);
  a.total_s = since(t0);
  return a;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string pores_csv(const geom::PoreReport& r) {
  std::ostringstream o;
  o << "id,component,x_m,y_m,r_m,r_edt_m,area_m2,r_eq_m,area_px,border,counted\n";
  for (std::size_t k = 0; k < r.pores.size(); ++k) {
    const geom::PoreRecord& p = r.pores[k];
    o << k + 1 << ',' << p.component << ',' << fmt(p.centre.x()) << ',' << fmt(p.centre.y()) << ',' << fmt(p.radius)
      << ',' << fmt(p.r_edt) << ',' << fmt(p.area) << ',' << fmt(p.r_eq) << ',' << p.area_px << ',' << p.border << ','
      << p.counted << '\n';
  }
  return o.str();
}

std::string psd_csv(const geom::Psd& h) {
  std::ostringstream o;
  o << "r_lo_m,r_hi_m,count,number_fraction,number_cdf,pore_area_m2,area_fraction,area_cdf\n";
  for (int k = 0; k < h.bins(); ++k)
    o << fmt(k * h.width) << ',' << fmt((k + 1) * h.width) << ',' << h.count[k] << ',' << fmt(h.number[k]) << ','
      << fmt(h.number_cdf[k]) << ',' << fmt(h.pore_area[k]) << ',' << fmt(h.area[k]) << ',' << fmt(h.area_cdf[k])
      << '\n';
  return o.str();
}

Json summary(const Source& s, const Analysis& a, double memory) {
  const geom::PoreReport& r = a.rep;
  Json j;
  j.str("input", s.path).str("kind", s.image ? "image" : "snapshot");
  if (!s.image) {
    j.num("time_s", s.time).integer("grains", s.grains).integer("soft_grains", s.soft).integer("disks", s.disks);
    j.num("d50_m", s.d50);
  }
  Json res;
  res.num("px_per_mm", s.px_per_mm).num("pixel_m", s.pixel).str("rule", s.resolution_rule);
  if (!s.image) res.num("px_per_d50", s.d50 / s.pixel);
  j.obj("resolution", res);
  Json roi, closed;
  closed.boolean("left", s.roi.closed[geom::roi_left]).boolean("right", s.roi.closed[geom::roi_right]);
  closed.boolean("bottom", s.roi.closed[geom::roi_bottom]).boolean("top", s.roi.closed[geom::roi_top]);
  const Vec2 lo = r.grid.centre(r.inner.y + r.inner.height - 0.5, r.inner.x - 0.5);
  const Vec2 hi = r.grid.centre(r.inner.y - 0.5, r.inner.x + r.inner.width - 0.5);
  roi.array("lo_m", {lo.x(), lo.y()}).array("hi_m", {hi.x(), hi.y()}).obj("on_wall", closed).str("rule", s.roi.rule);
  j.obj("roi", roi);
  Json ras;
  ras.integer("cols", r.grid.cols).integer("rows", r.grid.rows).integer("region_px", r.region_px);
  ras.integer("void_px", r.void_px);
  j.obj("raster", ras);
  Json m;
  m.str("solid", "pixel centre inside an outline (disks: exact circles)");
  m.str("distance", "OpenCV distanceTransform DIST_L2, DIST_MASK_PRECISE (exact EDT)");
  m.str("connectivity", "void 4-connected (solid 8-connected)");
  m.boolean("chambers", args.chambers);
  if (args.chambers) {
    const geom::ChamberOptions co = chamber_options(s);
    m.num("chamber_sigma_px", co.sigma).integer("chamber_peak_radius_px", co.peak_radius);
  }
  m.str("radius", "largest circle within 1.5 px of the EDT peak free of the sub-pixel boundary and of solid pixel centres");
  m.num("boundary_sigma_px", geom::boundary_sigma_px);
  j.obj("method", m);
  j.num("porosity", r.porosity);
  Json c;
  c.integer("components", r.map.components).integer("pores", static_cast<std::int64_t>(r.pores.size()));
  c.integer("border", r.border).integer("unresolved", r.unresolved).integer("counted", r.counted);
  j.obj("counts", c);
  j.num("min_radius_m", r.min_radius).boolean("include_border", args.include_border);
  Json rad;
  rad.num("mean", r.mean_radius).num("median", r.median_radius).num("max", r.max_radius);
  j.obj("radius_m", rad);
  j.num("fraction_below_1mm", r.below_1mm).num("fraction_below_2mm", r.below_2mm);
  j.num("area_fraction_below_1mm", r.below_1mm_area).num("area_fraction_below_2mm", r.below_2mm_area);
  Json p;
  p.num("bin_width_m", r.psd.width).integer("bins", r.psd.bins());
  j.obj("psd", p);
  Json t;
  t.num("raster", a.raster_s).num("edt", r.map.seconds.edt).num("components", r.map.seconds.components);
  t.num("chambers", r.map.seconds.chambers).num("pores", r.map.seconds.pores).num("total", a.total_s);
  j.obj("seconds", t);
  j.num("memory_estimate_bytes", memory);
  return j;
}

std::vector<unsigned char> png(const cv::Mat& m) {
  std::vector<unsigned char> b;
  if (!cv::imencode(".png", m, b)) throw std::runtime_error("cannot encode a PNG");
  return b;
}

struct Output {
  std::vector<std::pair<std::string, std::string>> files;  // relative name, content
  void add(const std::string& name, const std::string& s) { files.emplace_back(name, s); }
  void add(const std::string& name, const std::vector<unsigned char>& b) { files.emplace_back(name, std::string(b.begin(), b.end())); }
};

// The pictures of the rasters, then the rasters are released (a comparison
// holds one at a time).
void add_maps(Output& out, const std::string& prefix, const Source& s, Analysis& a) {
  const geom::PoreReport& r = a.rep;
  char t[256];
  std::snprintf(t, sizeof t, "%s: porosity %.4f, %d pores (%.3g px/mm)%s", s.label.c_str(), r.porosity, r.counted,
                s.px_per_mm, args.chambers ? ", chambers" : "");
  out.add(prefix + "pores.png", png(pore_map_figure(r, t, args.png_max)));
  if (args.write_mask) {
    const cv::Mat1b m = r.map.labels > 0;  // the analysed raster: 255 void, 0 solid
    out.add(prefix + "mask.png", png(m));
  }
  a.rep.map.labels.release();
  a.rep.map.dist.release();
}

void add_tables(Output& out, const std::string& prefix, const Source& s, const Analysis& a) {
  const geom::PoreReport& r = a.rep;
  out.add(prefix + "pores.csv", pores_csv(r));
  out.add(prefix + "psd.csv", psd_csv(r.psd));
  out.add(prefix + "summary.json", summary(s, a, geom::pore_analysis_bytes(1, 1, args.chambers) * s.raster_px).dump() + "\n");
  out.add(prefix + "psd.png", png(psd_figure({{s.label, &r.psd}}, s.label + ": pore size distribution")));
}

// Creates OUT.tmp-PID (checking OUT first); commit() renames it to OUT.
class Staging {
 public:
  explicit Staging(const std::string& out) : out_(out), tmp_(out + ".tmp-" + std::to_string(getpid())) {
    std::error_code ec;
    if (fs::exists(out, ec)) {
      if (!fs::is_directory(out, ec)) throw InputError(out, 0, "", "output path exists and is not a directory");
      if (!fs::is_empty(out, ec) && !args.force)
        throw InputError(out, 0, "", "output directory exists and is not empty (use --force to overwrite)");
    }
    fs::remove_all(tmp_, ec);
    fs::create_directories(tmp_, ec);
    if (ec) throw InputError(out, 0, "", "cannot create the output directory: " + ec.message());
  }
  ~Staging() {
    std::error_code ec;
    if (!done_) fs::remove_all(tmp_, ec);
  }
  void commit(const Output& o) {
    for (const auto& [name, content] : o.files) {
      const fs::path p = fs::path(tmp_) / name;
      fs::create_directories(p.parent_path());
      write_file_atomic(p.string(), content);
    }
    std::error_code ec;
    fs::remove_all(out_, ec);
    fs::rename(tmp_, out_, ec);
    if (ec) throw std::runtime_error("cannot rename " + tmp_ + " to " + out_ + ": " + ec.message());
    done_ = true;
  }

 private:
  std::string out_, tmp_;
  bool done_ = false;
};

void print(const Source& s, const Analysis& a) {
  const geom::PoreReport& r = a.rep;
  std::printf("%s: %.4g px/mm (%s), raster %d x %d, porosity %.4f\n", s.path.c_str(), s.px_per_mm,
              s.resolution_rule.c_str(), r.grid.cols, r.grid.rows, r.porosity);
  std::printf("  %zu pores (%d components): %d counted, %d border, %d below %.3g mm\n", r.pores.size(), r.map.components,
              r.counted, r.border, r.unresolved, r.min_radius * 1e3);
  std::printf("  inscribed radius: mean %.3f mm, median %.3f mm, max %.3f mm; below 1 mm %.1f%%, below 2 mm %.1f%%\n",
              r.mean_radius * 1e3, r.median_radius * 1e3, r.max_radius * 1e3, 100 * r.below_1mm, 100 * r.below_2mm);
  std::printf("  %.2f s (raster %.2f, EDT %.2f, components %.2f, chambers %.2f, pores %.2f)\n", a.total_s, a.raster_s,
              r.map.seconds.edt, r.map.seconds.components, r.map.seconds.chambers, r.map.seconds.pores);
}

void check_args() {
  if (args.input.empty() == args.compare.empty())
    throw InputError("pores", 0, "", "give one input (SNAPSHOT.h5 or IMAGE) or --compare A B");
  if (args.px_per_mm < 0 || !std::isfinite(args.px_per_mm)) throw InputError("--px-per-mm", 0, "", "must be > 0");
  if (!args.roi.empty()) {
    if (args.roi.size() != 4) throw InputError("--roi", 0, "", "expected X0,Y0,X1,Y1 in m");
    for (double v : args.roi)
      if (!std::isfinite(v)) throw InputError("--roi", 0, "", "not a finite number");
    if (!(args.roi[2] > args.roi[0]) || !(args.roi[3] > args.roi[1]))
      throw InputError("--roi", 0, "", "empty region of interest (needs X1 > X0 and Y1 > Y0)");
  }
  if (args.min_radius < 0) throw InputError("--min-radius", 0, "", "must be >= 0");
  if (args.bin < 0) throw InputError("--bin", 0, "", "must be > 0");
  if (args.chamber_sigma < 0) throw InputError("--chamber-sigma", 0, "", "must be >= 0");
  if (args.peak_radius < 0) throw InputError("--peak-radius", 0, "", "must be >= 1");
  if (args.threads < 0) throw InputError("--threads", 0, "", "must be >= 1");
  if (args.png_max < 16) throw InputError("--png-max", 0, "", "must be >= 16");
  if (!args.labels.empty() && args.labels.size() != 2) throw InputError("--labels", 0, "", "expected two labels");
}
}  // namespace

void add_pores(CLI::App& app) {
  cmd = app.add_subcommand("pores", "Pore size distribution of a snapshot or of a binary section image (seed 001, section 5)");
  cmd->add_option("input", args.input, "snapshot (.h5) or binary image (.png, .tif; void bright, grains dark)");
  cmd->add_option("--compare", args.compare, "two inputs (t1 t2) analysed alike, their PSDs in one plot")->expected(2);
  cmd->add_option("-o,--output", args.out, "output directory")->required();
  cmd->add_option("--px-per-mm", args.px_per_mm,
                  "resolution [px/mm]; snapshots: default 200 px per median grain diameter, images: required");
  cmd->add_option("--roi", args.roi, "region X0,Y0,X1,Y1 [m] (images: from the lower-left corner); default: the "
                                     "container below the packing surface or the piston")->delimiter(',')->expected(4);
  cmd->add_flag("--chambers", args.chambers, "split connected void into chambers (SNOW-like marker watershed; "
                                             "images: PoreSpy's 0.4 px smoothing and 4 px peak disk)");
  cmd->add_option("--chamber-sigma", args.chamber_sigma, "chambers: Gaussian smoothing of the distance map [px]; default: "
                  "0.4 px (images), scaled with d50 (snapshots, summary.json states it)");
  cmd->add_option("--peak-radius", args.peak_radius, "chambers: a marker is the maximum over a disk of this radius [px]; "
                  "default: 4 px (images), scaled with d50 (snapshots)");
  cmd->add_option("--min-radius", args.min_radius, "smallest inscribed radius counted [m]; default 0.01 d50 (snapshots), never below 2 px");
  cmd->add_option("--bin", args.bin, "PSD bin width [m]; default from 1-2-5 steps, ~30 bins");
  cmd->add_flag("--include-border", args.include_border, "count pores touching a cut of the region");
  cmd->add_option("--threshold", args.threshold, "images: void where the grey level >= T [0, 255]; default: none, the "
                  "image must be binary");
  cmd->add_flag("--invert", args.invert, "images: grains bright, void dark");
  cmd->add_option("--labels", args.labels, "names of the two --compare inputs")->delimiter(',')->expected(2);
  cmd->add_option("--max-memory", args.max_memory_gb, "memory budget [GB]; default: what the system has available");
  cmd->add_option("--png-max", args.png_max, "longest side of the pore map PNG [px]")->capture_default_str();
  cmd->add_option("--threads", args.threads, "threads of OpenCV's distance map, labelling and blur (default: all)");
  cmd->add_flag("--write-mask", args.write_mask, "also write mask.png, the analysed raster (255 void)");
  cmd->add_flag("--force", args.force, "overwrite a non-empty output directory");
}

int run_pores() {
  check_args();
  if (args.threads > 0) cv::setNumThreads(args.threads);
  const auto t0 = clk::now();
  if (args.compare.empty()) {
    const Source s = prepare(args.input, args.px_per_mm);
    check_memory(s);
    Staging st(args.out);
    Analysis a = analyse(s, args.bin, 0);
    print(s, a);
    Output out;
    add_maps(out, "", s, a);
    add_tables(out, "", s, a);
    st.commit(out);
    std::printf("results in %s/ (pores.csv, psd.csv, summary.json, pores.png, psd.png) after %.1f s\n",
                args.out.c_str(), since(t0));
    return 0;
  }
  // Both read and checked before either is analysed; the second uses the
  // first's resolution so the two distributions are comparable.
  Source A = prepare(args.compare[0], args.px_per_mm);
  const bool both_snapshots = !A.image && !is_image_path(args.compare[1]);
  Source B = prepare(args.compare[1], args.px_per_mm > 0 ? args.px_per_mm : both_snapshots ? A.px_per_mm : 0);
  if (both_snapshots && args.px_per_mm <= 0) B.resolution_rule = "that of " + A.path + " (" + A.resolution_rule + ")";
  if (!args.labels.empty()) A.label = args.labels[0], B.label = args.labels[1];
  check_memory(A);
  check_memory(B);
  Staging st(args.out);
  Output out;
  Analysis a = analyse(A, args.bin, 0);
  add_maps(out, "a/", A, a);
  Analysis b = analyse(B, args.bin, 0);
  add_maps(out, "b/", B, b);
  // A common grid: the finer of the automatic widths, bins up to the larger radius.
  const double w = args.bin > 0 ? args.bin : geom::nice_bin_width(std::max(a.rep.max_radius, b.rep.max_radius));
  const int bins = static_cast<int>(std::floor(std::max(a.rep.max_radius, b.rep.max_radius) / w)) + 1;
  a.rep.psd = geom::pore_size_distribution(a.rep.radius, a.rep.area, w, bins);
  b.rep.psd = geom::pore_size_distribution(b.rep.radius, b.rep.area, w, bins);
  print(A, a);
  print(B, b);
  add_tables(out, "a/", A, a);
  add_tables(out, "b/", B, b);
  std::ostringstream csv;
  csv << "r_lo_m,r_hi_m,number_fraction_a,number_fraction_b,number_cdf_a,number_cdf_b,area_fraction_a,area_fraction_b,"
         "area_cdf_a,area_cdf_b\n";
  for (int k = 0; k < bins; ++k)
    csv << fmt(k * w) << ',' << fmt((k + 1) * w) << ',' << fmt(a.rep.psd.number[k]) << ',' << fmt(b.rep.psd.number[k])
        << ',' << fmt(a.rep.psd.number_cdf[k]) << ',' << fmt(b.rep.psd.number_cdf[k]) << ','
        << fmt(a.rep.psd.area[k]) << ',' << fmt(b.rep.psd.area[k]) << ',' << fmt(a.rep.psd.area_cdf[k]) << ','
        << fmt(b.rep.psd.area_cdf[k]) << '\n';
  out.add("compare.csv", csv.str());
  out.add("psd_compare.png", png(psd_figure({{A.label, &a.rep.psd}, {B.label, &b.rep.psd}},
                                            A.label + " vs " + B.label + ": pore size distribution")));
  Json j, ja, jb;
  ja.str("label", A.label).str("input", A.path).num("porosity", a.rep.porosity).integer("counted", a.rep.counted);
  ja.num("median_radius_m", a.rep.median_radius).num("fraction_below_2mm", a.rep.below_2mm);
  jb.str("label", B.label).str("input", B.path).num("porosity", b.rep.porosity).integer("counted", b.rep.counted);
  jb.num("median_radius_m", b.rep.median_radius).num("fraction_below_2mm", b.rep.below_2mm);
  j.obj("a", ja).obj("b", jb).num("bin_width_m", w);
  j.num("median_shift_m", b.rep.median_radius - a.rep.median_radius);
  j.num("ks_distance", geom::ks_distance(a.rep.radius, b.rep.radius));
  out.add("summary.json", j.dump() + "\n");
  st.commit(out);
  std::printf("median radius %s %.3f mm -> %s %.3f mm; KS distance %.3f\n", A.label.c_str(), a.rep.median_radius * 1e3,
              B.label.c_str(), b.rep.median_radius * 1e3, geom::ks_distance(a.rep.radius, b.rep.radius));
  std::printf("results in %s/ (compare.csv, psd_compare.png, summary.json, a/, b/) after %.1f s\n", args.out.c_str(),
              since(t0));
  return 0;
}

}  // namespace sg::app
