#include "geometry/pores.hpp"

#include <opencv2/core/version.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace sg::geom {
namespace {
using clk = std::chrono::steady_clock;
double since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

bool is_boundary_solid(const cv::Mat1b& m, int r, int c) {
  if (m(r, c)) return false;
  return (r > 0 && m(r - 1, c)) || (c > 0 && m(r, c - 1)) || (c + 1 < m.cols && m(r, c + 1)) ||
         (r + 1 < m.rows && m(r + 1, c));
}
}  // namespace

cv::Mat1f exact_distance_map(const cv::Mat1b& mask) {
  cv::Mat1f d;
#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 8)
  cv::distanceTransform(mask, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
#else
  // OpenCV < 4.8 forms q^2 - p^2 from float squares of column indices in its
  // row pass: wrong beyond ~4096 columns (opencv/opencv#22732; Debian 12 has
  // 4.6). Its column pass is exact at any height, so a wide raster goes
  // through transposed, or, wide both ways, in strips of 4096 columns whose
  // inner 2048 are kept: exact wherever a pixel's distance is below the
  // 1024-column overlap, which is checked.
  const int safe = 4096, overlap = 1024;
  if (mask.cols <= safe) {
    cv::distanceTransform(mask, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  } else if (mask.rows <= safe) {
    cv::Mat1b t;
    cv::transpose(mask, t);
    cv::Mat1f dt;
    cv::distanceTransform(t, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::transpose(dt, d);
  } else {
    d.create(mask.size());
    const int core = safe - 2 * overlap;
    for (int c0 = 0; c0 < mask.cols; c0 += core) {
      const int a = std::max(0, c0 - overlap), b = std::min(mask.cols, c0 + core + overlap);
      cv::Mat1f part;
      cv::distanceTransform(mask.colRange(a, b), part, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
      const int k1 = std::min(mask.cols, c0 + core);
      double top = 0;
      cv::minMaxLoc(part.colRange(c0 - a, k1 - a), nullptr, &top);
      if (top > overlap)
        throw std::runtime_error("distance map: a pore wider than 1024 px in a raster over 4096 px each way; OpenCV < 4.8 "
                                 "cannot map it exactly (opencv#22732): lower --px-per-mm");
      part.colRange(c0 - a, k1 - a).copyTo(d.colRange(c0, k1));
    }
  }
#endif
  return d;
}

cv::Point2d refine_inscribed_circle(const cv::Mat1b& mask, cv::Point peak, double d_peak, double& radius) {
  // Within `box` px of the peak, the distance to the boundary is at most
  // d_peak + 1 + |x - peak| (the boundary lies within a pixel of the solid
  // centres), so only points closer than `reach` to the peak can be nearest.
  const double box = 1.5;
  const double reach = d_peak + 1 + 2 * box * std::sqrt(2.0) + 0.5;
  const int w = static_cast<int>(std::ceil(reach)) + 1;
  const int pad = static_cast<int>(4 * boundary_sigma_px + 0.5) + 1;  // the blur's support
  const int r0 = std::max(0, peak.y - w - pad), r1 = std::min(mask.rows - 1, peak.y + w + pad);
  const int c0 = std::max(0, peak.x - w - pad), c1 = std::min(mask.cols - 1, peak.x + w + pad);
  cv::Mat1f f;
  mask(cv::Range(r0, r1 + 1), cv::Range(c0, c1 + 1)).convertTo(f, CV_32F);
  const int k = static_cast<int>(4 * boundary_sigma_px + 0.5);
  cv::GaussianBlur(f, f, cv::Size(2 * k + 1, 2 * k + 1), boundary_sigma_px, boundary_sigma_px, cv::BORDER_REFLECT);
  if (f(peak.y - r0, peak.x - c0) < 0.5f) {  // thinner than the blur: no sub-pixel boundary around it
    radius = d_peak;
    return cv::Point2d(peak.x, peak.y);
  }
  std::vector<cv::Point2d> s;
  auto keep = [&](double x, double y) {
    if ((x - peak.x) * (x - peak.x) + (y - peak.y) * (y - peak.y) <= reach * reach) s.emplace_back(x, y);
  };
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      const double a = f(r, c) - 0.5;
      if (c + 1 < f.cols) {
        const double b = f(r, c + 1) - 0.5;
        if ((a < 0) != (b < 0)) keep(c0 + c + a / (a - b), r0 + r);
      }
      if (r + 1 < f.rows) {
        const double b = f(r + 1, c) - 0.5;
        if ((a < 0) != (b < 0)) keep(c0 + c, r0 + r + a / (a - b));
      }
      if (is_boundary_solid(mask, r0 + r, c0 + c)) keep(c0 + c, r0 + r);  // a hard limit (thin solids)
    }
  auto D = [&](double x, double y) {
    double m = INFINITY;
    for (const cv::Point2d& p : s) m = std::min(m, (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y));
    return m;
  };
  cv::Point2d best(peak.x, peak.y);
  double best_d2 = D(best.x, best.y);
  // Coarse-to-fine: 13 x 13 points of step 1/4 over +-1.5 px, then 9 x 9
  // points of step h around the best so far, h = 1/16, 1/64, 1/256.
  struct Level { double step; int half; };
  const Level levels[] = {{0.25, 6}, {1.0 / 16, 4}, {1.0 / 64, 4}, {1.0 / 256, 4}};
  for (const Level& L : levels) {
    const cv::Point2d o = best;
    for (int i = -L.half; i <= L.half; ++i)
      for (int j = -L.half; j <= L.half; ++j) {
        const double x = o.x + j * L.step, y = o.y + i * L.step;
        if (std::abs(x - peak.x) > box || std::abs(y - peak.y) > box) continue;
        const double d2 = D(x, y);
        if (d2 > best_d2) best_d2 = d2, best = {x, y};
      }
  }
  radius = std::sqrt(best_d2);
  return best;
}

PoreMap analyse_pores(const cv::Mat1b& mask, const PoreOptions& o) {
  if (!mask.isContinuous()) throw std::invalid_argument("pore mask must be continuous");
  PoreMap p;
  const std::int64_t total = static_cast<std::int64_t>(mask.rows) * mask.cols;
  p.void_px = cv::countNonZero(mask);
  if (p.void_px == total) throw std::invalid_argument("the mask holds no solid pixel");
  if (cv::countNonZero(mask > 1)) throw std::invalid_argument("the mask must hold 0 (solid) and 1 (void)");

  auto t0 = clk::now();
  p.dist = exact_distance_map(mask);
  p.seconds.edt = since(t0);

  t0 = clk::now();
  cv::Mat1i comp;
  p.components = label_components(mask, comp, 4);
  p.seconds.components = since(t0);

  t0 = clk::now();
  if (o.chambers && p.components > 0) {
    cv::Mat1f s = smooth_distance(p.dist, o.chamber.sigma);
    int markers = 0;
    const cv::Mat1i m = snow_markers(s, comp, p.components, o.chamber, markers);
    s *= -1.0f;  // flood from the highest smoothed distance down
    p.labels = watershed(s, m, comp, p.components);
  } else {
    p.labels = comp;
  }
  p.seconds.chambers = since(t0);

  t0 = clk::now();
  int n = 0;
  for (std::int64_t i = 0; i < total; ++i) n = std::max(n, p.labels.ptr<int>(0)[i]);
  p.pores.assign(n, Pore{});
  std::vector<float> top(n, -1.0f);
  for (int r = 0; r < mask.rows; ++r) {
    const int* l = p.labels.ptr<int>(r);
    const float* d = p.dist.ptr<float>(r);
    const bool edge_row = r == 0 || r == mask.rows - 1;
    for (int c = 0; c < mask.cols; ++c) {
      if (!l[c]) continue;
      Pore& q = p.pores[l[c] - 1];
      ++q.area_px;
      if (d[c] > top[l[c] - 1]) top[l[c] - 1] = d[c], q.peak = {c, r};
      if (edge_row || c == 0 || c == mask.cols - 1) q.border = true;
    }
  }
  for (int k = 0; k < n; ++k) {
    Pore& q = p.pores[k];
    q.r_edt_px = top[k];
    q.component = comp(q.peak.y, q.peak.x);
    q.centre_px = refine_inscribed_circle(mask, q.peak, q.r_edt_px, q.radius_px);
  }
  p.seconds.pores = since(t0);
  return p;
}

std::int64_t pore_analysis_bytes(std::int64_t rows, std::int64_t cols, bool chambers) {
  // mask 1 + distance 4 + components 4 + OpenCV's labelling scratch ~8;
  // chambers: smoothed 4 + peaks 1 + plateaus 4 + markers 4 + labels 4 + queue.
  const std::int64_t per_px = chambers ? 40 : 20;
  return rows * cols * per_px;
}

}  // namespace sg::geom
