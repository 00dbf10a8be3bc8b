// Pore pixelization: benchmark against the scipy/scikit-image peer and the
// resolution study of docs/pores.md.
#include "bench_pores.hpp"
#include "bench_process.hpp"

#include "core/snapshot.hpp"
#include "geometry/pore_report.hpp"
#include "geometry/pore_roi.hpp"
#include "geometry/pore_scene.hpp"
#include "geometry/psd.hpp"
#include "geometry/raster.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace sg::bench {
namespace {
namespace fs = std::filesystem;
using clk = std::chrono::steady_clock;
double since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

struct CsvPore {
  double x, y, r, area;
  bool border;
};

std::vector<CsvPore> read_pores(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> col;
  {
    std::stringstream h(line);
    int i = 0;
    for (std::string c; std::getline(h, c, ',');) col[c] = i++;
  }
  std::vector<CsvPore> v;
  while (std::getline(in, line)) {
    std::vector<double> f;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) f.push_back(std::atof(c.c_str()));
    v.push_back({f[col["x_m"]], f[col["y_m"]], f[col["r_m"]], f[col["area_m2"]], f[col["border"]] != 0});
  }
  return v;
}

}  // namespace

std::vector<Row> pores_rows(const std::string& snapshot, const std::string& work_dir) {
  std::vector<Row> rows;
  fs::create_directories(work_dir);
  const std::string snap_out = work_dir + "/snapshot", img_out = work_dir + "/image", peer_csv = work_dir + "/peer.csv";
  // 1. The whole command on the snapshot.
  const Proc s = run({SOFTGRAIN_BINARY, "pores", snapshot, "--chambers", "--write-mask", "--force", "-o", snap_out},
                     work_dir + "/snapshot.log");
  if (s.code != 0) {
    rows.push_back({"pores_snapshot", 0, 0, 0, "softgrain pores failed: " + s.out.substr(0, 200)});
    return rows;
  }
  const std::string sj = slurp(snap_out + "/summary.json");
  const double ppm = json_value(sj, "px_per_mm"), cols = json_value(sj, "cols"), rws = json_value(sj, "rows");
  const long long px = static_cast<long long>(cols * rws);
  const int grains = static_cast<int>(json_value(sj, "grains"));
  rows.push_back({"pores_snapshot", grains, px, s.seconds,
                  fmt("whole command (OpenCV threads: all), %.4g px/mm, %.0f x %.0f px, peak RSS %.0f MB, ", ppm, cols, rws, s.peak_mb) +
                      fmt("analysis %.2f s, %.0f pores counted", json_value(sj, "total", "seconds"),
                          json_value(sj, "counted")),
                  1e9 * s.seconds / px});
  // 2. The same mask through the C++ image path and the Python peer.
  // Same mask, same chamber parameters (the snapshot run's, scaled with d50).
  char ppm_s[32], sig_s[32], rad_s[32];
  std::snprintf(ppm_s, sizeof ppm_s, "%.17g", ppm);
  std::snprintf(sig_s, sizeof sig_s, "%.17g", json_value(sj, "chamber_sigma_px"));
  std::snprintf(rad_s, sizeof rad_s, "%.0f", json_value(sj, "chamber_peak_radius_px"));
  // One thread, as scipy's EDT and skimage's watershed use.
  const Proc c = run({SOFTGRAIN_BINARY, "pores", snap_out + "/mask.png", "--px-per-mm", ppm_s, "--chambers",
                      "--chamber-sigma", sig_s, "--peak-radius", rad_s, "--threads", "1", "--force", "-o", img_out},
                     work_dir + "/image.log");
  const std::string cj = slurp(img_out + "/summary.json");
  const double c_edt = json_value(cj, "edt", "seconds"), c_cc = json_value(cj, "components", "seconds"),
               c_ch = json_value(cj, "chambers", "seconds"), c_po = json_value(cj, "pores", "seconds");
  const double c_an = c_edt + c_cc + c_ch + c_po;
  rows.push_back({"pores_mask_cpp", grains, px, c_an,
                  fmt("1 thread: EDT %.2f, components %.2f, chambers %.2f, pores %.2f s; whole process %.2f s, ", c_edt,
                      c_cc, c_ch, c_po, c.seconds) +
                      fmt("peak RSS %.0f MB", c.peak_mb),
                  1e9 * c_an / px});
  const std::string peer = std::string(SOFTGRAIN_SOURCE_DIR) + "/tests/bench/pores_peer.py";
  if (!fs::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import scipy, skimage, PIL' > /dev/null 2>&1") != 0) {
    rows.push_back({"pores_mask_scipy", grains, 0, 0, "python3-scipy python3-skimage python3-pil not installed"});
    return rows;
  }
  const Proc p = run({"/usr/bin/python3", peer, snap_out + "/mask.png", "--px-per-mm", ppm_s, "--chambers", "--sigma",
                      sig_s, "--peak-radius", rad_s, "--out", peer_csv},
                     work_dir + "/peer.log");
  if (p.code != 0) {
    rows.push_back({"pores_mask_scipy", grains, 0, 0, "peer failed: " + p.out.substr(0, 200)});
    return rows;
  }
  const double p_an = json_value(p.out, "total");
  // Agreement: counted pores (no border, radius >= the C++ run's threshold).
  const double r_min = json_value(cj, "min_radius_m");
  const std::vector<CsvPore> a = read_pores(img_out + "/pores.csv"), b = read_pores(peer_csv);
  std::vector<double> ra, rb, aa, ab;
  for (const CsvPore& q : a)
    if (!q.border && q.r >= r_min) ra.push_back(q.r), aa.push_back(q.area);
  for (const CsvPore& q : b)
    if (!q.border && q.r >= r_min) rb.push_back(q.r), ab.push_back(q.area);
  const double w = geom::nice_bin_width(std::max(*std::max_element(ra.begin(), ra.end()), *std::max_element(rb.begin(), rb.end())));
  const geom::Psd ha = geom::pore_size_distribution(ra, aa, w), hb = geom::pore_size_distribution(rb, ab, w, ha.bins());
  const geom::Psd ha2 = geom::pore_size_distribution(ra, aa, w, hb.bins());
  double dn = 0, da = 0;
  for (int k = 0; k < hb.bins(); ++k)
    dn = std::max(dn, std::abs(ha2.number_cdf[k] - hb.number_cdf[k])), da = std::max(da, std::abs(ha2.area_cdf[k] - hb.area_cdf[k]));
  const double pixel = 1e-3 / ppm;
  int matched = 0;
  std::vector<double> dr;
  for (const CsvPore& q : a) {  // same pore: centres within a pixel
    double best = INFINITY, r = 0;
    for (const CsvPore& o : b)
      if (std::abs(o.x - q.x) < pixel && std::abs(o.y - q.y) < pixel && std::hypot(o.x - q.x, o.y - q.y) < best)
        best = std::hypot(o.x - q.x, o.y - q.y), r = o.r;
    if (best < pixel) ++matched, dr.push_back(std::abs(r - q.r) / pixel);
  }
  std::sort(dr.begin(), dr.end());
  const std::string agree =
      (fmt("pores %.0f vs %.0f (%.0f matched within 1 px, |dr| median %.3f px, ", double(a.size()),
                      double(b.size()), matched, dr.empty() ? NAN : dr[dr.size() / 2])) +
      fmt("max %.3f px); counted %.0f vs %.0f, KS %.4f, ", dr.empty() ? NAN : dr.back(), double(ra.size()),
          double(rb.size()), geom::ks_distance(ra, rb)) +
      fmt("max |dCDF| number %.4f area %.4f on %.2g mm bins; median r %.4f vs %.4f mm", dn, da, w * 1e3,
          geom::median(ra) * 1e3, geom::median(rb) * 1e3);
  rows.push_back({"pores_mask_scipy", grains, px, p_an,
                  fmt("EDT %.2f, components %.2f, chambers %.2f, pores %.2f s; whole process %.2f s, ",
                      json_value(p.out, "edt"), json_value(p.out, "components"), json_value(p.out, "chambers"),
                      json_value(p.out, "pores"), p.seconds) +
                      fmt("peak RSS %.0f MB; time ratio scipy/C++ %.2f; ", p.peak_mb, p_an / c_an) + agree,
                  1e9 * p_an / px});
  std::printf("pores: scipy+skimage / softgrain analysis time ratio %.2f (same %lld px mask); %s\n", p_an / c_an, px,
              agree.c_str());
  return rows;
}

namespace {
// Signed distance from x to the solids (negative inside), exact for the
// polygons and circles the raster was made of; walls as lines.
struct Exact {
  const geom::PoreScene& sc;
  std::vector<int> poly, disk;  // candidates near the current pore
  void select(const geom::Vec2& x, double reach) {
    poly.clear(), disk.clear();
    for (std::size_t i = 0; i < sc.solids.polygons.size(); ++i) {
      geom::Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
      for (const geom::Vec2& p : sc.solids.polygons[i]) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      const geom::Vec2 d = (lo - x).cwiseMax(x - hi).cwiseMax(geom::Vec2(0, 0));
      if (d.norm() < reach) poly.push_back(static_cast<int>(i));
    }
    for (std::size_t i = 0; i < sc.solids.disks.size(); ++i)
      if ((sc.solids.disks[i].centre - x).norm() - sc.solids.disks[i].radius < reach) disk.push_back(static_cast<int>(i));
  }
  double operator()(const geom::Vec2& x) const {
    double d = std::min({x.x() - sc.box.left, sc.box.right - x.x(), x.y() - sc.box.base, sc.box.lid - x.y()});
    for (int i : poly) {
      const geom::Contour& c = sc.solids.polygons[i];
      const double b = geom::boundary_distance(c, x);
      d = std::min(d, geom::contains(c, x) ? -b : b);
    }
    for (int i : disk) d = std::min(d, (x - sc.solids.disks[i].centre).norm() - sc.solids.disks[i].radius);
    return d;
  }
  // Local maximum from x0 within +-box: grid of 21 x 21, then 9 x 9 at a
  // quarter of the step, down to 1e-5 of the pixel.
  double max_near(geom::Vec2 x0, double box, double pixel, geom::Vec2& at) const {
    at = x0;
    double best = (*this)(x0), step = box / 10;
    int half = 10;
    while (step > 1e-5 * pixel) {
      const geom::Vec2 o = at;
      for (int i = -half; i <= half; ++i)
        for (int j = -half; j <= half; ++j) {
          const geom::Vec2 x = o + geom::Vec2(j, i) * step;
          if ((x - x0).cwiseAbs().maxCoeff() > box) continue;
          const double v = (*this)(x);
          if (v > best) best = v, at = x;
        }
      step /= 4, half = 4;
    }
    return best;
  }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}
}  // namespace

void pores_resolution_study(const std::string& snapshot, const std::string& csv) {
  const SnapshotData d = read_snapshot(snapshot);
  const geom::PoreScene sc =
      geom::pore_scene(d.kind, d.area, d.position, d.contour_offset, d.contour, d.wall_a, d.wall_b, snapshot);
  const geom::Roi roi = geom::default_roi(sc.box, sc.nodes, sc.d50);
  double solid = 0;  // sum of clipped grain areas (contact overlaps counted twice)
  for (const geom::Contour& c : sc.solids.polygons) solid += geom::clipped_area(c, roi.lo, roi.hi);
  const double exact_porosity = 1 - solid / (roi.hi - roi.lo).prod();
  const std::vector<double> ppd = {50, 75, 100, 150, 200, 300, 400, 600};
  std::printf("resolution study: %s, %d grains (%d soft), d50 %.4g m, ROI %.3g x %.3g m, porosity from the outlines "
              "%.5f\n",
              snapshot.c_str(), sc.grains, sc.soft, sc.d50, roi.hi.x() - roi.lo.x(), roi.hi.y() - roi.lo.y(),
              exact_porosity);
  std::ofstream out(csv);
  out << "chambers,px_per_d50,px_per_mm,porosity,counted,err_mean_pct,err_median_abs_pct,err_p95_abs_pct,err_max_abs_pct,"
         "err_p95_abs_px,edt_err_mean_pct,edt_err_p95_abs_pct,median_r_mm,fraction_below_2mm,ks_vs_finest,seconds\n";
  for (const bool chambers : {false, true}) {
    std::vector<std::vector<double>> radii;
    std::vector<std::string> lines;
    std::printf("%-8s %6s %6s %8s %7s %8s %8s %8s %8s %7s %9s %9s %8s %7s %7s\n", "chambers", "px/d50", "px/mm",
                "porosity", "counted", "err mean", "|err|med", "|err|p95", "|err|max", "p95 px", "EDT mean",
                "EDT p95", "med r mm", "<2mm", "s");
    std::vector<std::vector<double>> cols;
    for (double n : ppd) {
      const double pixel = sc.d50 / n;
      const auto t0 = clk::now();
      const geom::RoiRaster rr = geom::roi_raster(roi, pixel);
      const cv::Mat1b mask = geom::rasterise(sc.solids, rr.grid);
      geom::PoreReportOptions o;
      o.analysis.chambers = chambers;
      o.analysis.chamber = geom::chamber_options_for(sc.d50, pixel);
      o.min_radius = geom::min_counted_radius_per_d50 * sc.d50;
      const geom::PoreReport rep = geom::pore_report(mask, rr.grid, rr.inner, o);
      const double secs = since(t0);
      Exact ex{sc, {}, {}};
      std::vector<double> e, e_abs, e_px, edt;
      for (const geom::PoreRecord& p : rep.pores) {
        if (!p.counted) continue;
        ex.select(p.centre, p.radius + 0.2 * p.radius + 10 * pixel);
        geom::Vec2 at;
        const double r = ex.max_near(p.centre, 2 * pixel + 0.1 * p.radius, pixel, at);
        e.push_back((p.radius - r) / r);
        e_abs.push_back(std::abs(e.back()));
        e_px.push_back(std::abs(p.radius - r) / pixel);
        edt.push_back((p.r_edt - r) / r);
      }
      std::vector<double> edt_abs;
      for (double v : edt) edt_abs.push_back(std::abs(v));
      radii.push_back(rep.radius);
      cols.push_back({n, n / (sc.d50 * 1e3), rep.porosity, double(rep.counted), 100 * geom::mean(e),
                      100 * percentile(e_abs, 0.5), 100 * percentile(e_abs, 0.95), 100 * percentile(e_abs, 1.0),
                      percentile(e_px, 0.95), 100 * geom::mean(edt), 100 * percentile(edt_abs, 0.95),
                      rep.median_radius * 1e3, rep.below_2mm, secs});
      std::fflush(stdout);
    }
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const std::vector<double>& c = cols[i];
      const double ks = geom::ks_distance(radii[i], radii.back());
      std::printf("%-8s %6.0f %6.3g %8.5f %7.0f %+7.2f%% %7.2f%% %7.2f%% %7.2f%% %7.2f %+8.2f%% %8.2f%% %8.3f %7.3f %7.3f  "
                  "KS %.3f\n",
                  chambers ? "yes" : "no", c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11],
                  c[12], c[13], ks);
      out << (chambers ? 1 : 0);
      for (int k = 0; k < 13; ++k) out << ',' << c[k];
      out << ',' << ks << ',' << c[13] << '\n';
    }
  }
  std::printf("wrote %s\n", csv.c_str());
}

}  // namespace sg::bench
