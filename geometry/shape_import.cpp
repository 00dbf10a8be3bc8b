#include "geometry/shape_import.hpp"

#include "geometry/input_error.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sg::geom {
namespace {

// Grain = 255. Otsu picks the level between the two modes of a photograph.
cv::Mat1b binarise(const cv::Mat& grey, const ImportOptions& o, int& level) {
  cv::Mat1b g;
  if (grey.channels() == 3) cv::cvtColor(grey, g, cv::COLOR_BGR2GRAY);
  else grey.convertTo(g, CV_8U);
  cv::Mat1b b;
  const int type = o.invert ? cv::THRESH_BINARY : cv::THRESH_BINARY_INV;
  if (o.threshold < 0) level = static_cast<int>(cv::threshold(g, b, 0, 255, type | cv::THRESH_OTSU));
  else {
    // THRESH_BINARY_INV keeps level <= T; the grain is level < T.
    level = o.threshold;
    cv::threshold(g, b, level - 1, 255, type);  // strict: "grain where level < T" (>= T inverted)
  }
  return b;
}

// Largest outer contour, its pixel count and the number of components.
std::vector<cv::Point> largest(const cv::Mat1b& mask, double& pixels, int& components, const std::string& name) {
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(mask.clone(), cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  components = static_cast<int>(cs.size());
  if (cs.empty()) throw InputError(name, 0, "", "no grain found (check --threshold / --invert)");
  const auto it = std::max_element(cs.begin(), cs.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  const cv::Rect box = cv::boundingRect(*it);
  if (box.x == 0 || box.y == 0 || box.br().x >= mask.cols || box.br().y >= mask.rows)
    throw InputError(name, 0, "", "the grain touches the image border (cut off, or the background is the grain: "
                                  "try --invert)");
  cv::Mat1b one = cv::Mat1b::zeros(mask.size());
  cv::drawContours(one, cs, static_cast<int>(it - cs.begin()), 255, cv::FILLED);
  pixels = cv::countNonZero(one & mask);  // holes of the grain are not solid
  return *it;
}

// Circular Gaussian smoothing of the pixel chain (sigma in points = px, the
// chain steps one pixel); a corner of radius r shrinks by ~sigma^2 / (2 r).
std::vector<cv::Point2f> smoothed(const std::vector<cv::Point>& raw, double sigma) {
  const int n = static_cast<int>(raw.size());
  const int h = sigma > 0 ? std::min(n / 2, static_cast<int>(std::ceil(3 * sigma))) : 0;
  std::vector<double> w(h + 1);
  for (int k = 0; k <= h; ++k) w[k] = sigma > 0 ? std::exp(-0.5 * k * k / (sigma * sigma)) : 1;
  std::vector<cv::Point2f> out(n);
  for (int i = 0; i < n; ++i) {
    double x = 0, y = 0, ws = 0;
    for (int k = -h; k <= h; ++k) {
      const cv::Point& q = raw[((i + k) % n + n) % n];
      x += w[std::abs(k)] * q.x, y += w[std::abs(k)] * q.y, ws += w[std::abs(k)];
    }
    out[i] = cv::Point2f(static_cast<float>(x / ws), static_cast<float>(y / ws));
  }
  return out;
}

Contour simplified(const std::vector<cv::Point>& raw, const ImportOptions& o, double eps) {
  const std::vector<cv::Point2f> sm = smoothed(raw, o.smooth);
  std::vector<cv::Point2f> s;
  if (eps > 0) cv::approxPolyDP(sm, s, eps, true);
  else s = sm;
  Contour c;
  const double f = 1e-3 / o.px_per_mm;  // pixel (col, row) to metres, y up
  for (const cv::Point2f& q : s) c.emplace_back(q.x * f, -q.y * f);
  return c;
}

// About the centroid to the pixel-count area (descriptors are scale-free).
Contour scaled_to_area(const Contour& c, double area) {
  const PolygonProps p = polygon_props(c);
  const double f = std::sqrt(area / std::abs(p.area));
  Contour out;
  for (const Vec2& v : c) out.push_back(p.centroid + f * (v - p.centroid));
  return counterclockwise(out);
}
}  // namespace

ImportResult import_outline(const cv::Mat& grey, const ImportOptions& o, const std::string& name) {
  if (grey.empty()) throw InputError(name, 0, "", "empty or unreadable image");
  if (!(o.px_per_mm > 0)) throw InputError("--px-per-mm", 0, "", "must be > 0");
  ImportResult r;
  cv::Mat1b mask = binarise(grey, o, r.threshold);
  double pixels = 0;
  std::vector<cv::Point> raw = largest(mask, pixels, r.components, name);
  // Repair: a finer tolerance first (simplification cuts across thin necks),
  // then a 3x3 opening (one-pixel spurs make the traced contour retrace
  // itself), until CGAL finds the polygon simple.
  double eps = o.simplify;
  Contour c = simplified(raw, o, eps);
  while (c.size() < 3 || !is_simple(c)) {
    if (++r.repairs > 8) throw InputError(name, 0, "", "cannot repair the grain outline into a simple polygon");
    if (eps > 0.02) eps *= 0.5;
    else {
      cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
      raw = largest(mask, pixels, r.components, name);
      eps = o.simplify;
    }
    c = simplified(raw, o, eps);
  }
  r.boundary_pixels = static_cast<int>(raw.size());
  const double px_area = std::pow(1e-3 / o.px_per_mm, 2);  // [m^2]
  c = scaled_to_area(c, pixels * px_area);
  const PolygonProps p = polygon_props(c);
  for (Vec2& v : c) v -= p.centroid;
  r.outline = c;
  return r;
}

}  // namespace sg::geom
