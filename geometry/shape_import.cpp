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

// Largest outer contour and the number of components.
std::vector<cv::Point> largest(const cv::Mat1b& mask, int& components, const std::string& name) {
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
  return *it;
}

// Circular Gaussian smoothing of a closed chain (sigma in points = px: the
// chain steps about one pixel); a corner of radius r shrinks by ~sigma^2 / (2 r).
std::vector<cv::Point2d> smoothed(const std::vector<cv::Point2d>& raw, double sigma) {
  const int n = static_cast<int>(raw.size());
  const int h = sigma > 0 ? std::min(n / 2, static_cast<int>(std::ceil(3 * sigma))) : 0;
  std::vector<double> w(h + 1);
  for (int k = 0; k <= h; ++k) w[k] = sigma > 0 ? std::exp(-0.5 * k * k / (sigma * sigma)) : 1;
  std::vector<cv::Point2d> out(n);
  for (int i = 0; i < n; ++i) {
    cv::Point2d sum(0, 0);
    double ws = 0;
    for (int k = -h; k <= h; ++k) sum += w[std::abs(k)] * raw[((i + k) % n + n) % n], ws += w[std::abs(k)];
    out[i] = sum / ws;
  }
  return out;
}

// The grey image with the grain dark, blurred so that the staircase of a
// hard-edged (binary) image becomes a ramp whose half-way level lies on the
// drawn edge; an anti-aliased photograph barely changes.
constexpr double kEdgeBlur = 1.0;    // [px] Gaussian sigma of the edge image
constexpr double kEdgeSearch = 2.0;  // [px] search half-length along the normal

struct EdgeImage {
  cv::Mat1f grey;     // grain dark
  double level = 0;   // half-way between grain and background: 50% coverage
};

// Grain and background levels: means over the mask eroded by 3 px and over
// a ring 3-8 px outside it (the local background, not the whole frame).
EdgeImage edge_image(const cv::Mat& grey, const cv::Mat1b& mask, bool invert) {
  cv::Mat1f g;
  if (grey.channels() == 3) {
    cv::Mat1b t;
    cv::cvtColor(grey, t, cv::COLOR_BGR2GRAY);
    t.convertTo(g, CV_32F);
  } else grey.convertTo(g, CV_32F);
  if (invert) g = 255.0f - g;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  cv::Mat1b in, near, far;
  cv::erode(mask, in, k);
  cv::dilate(mask, near, k);
  cv::dilate(mask, far, cv::getStructuringElement(cv::MORPH_ELLIPSE, {17, 17}));
  const double a = cv::countNonZero(in) > 0 ? cv::mean(g, in)[0] : cv::mean(g, mask)[0];
  const double b = cv::mean(g, far & ~near)[0];
  EdgeImage e;
  cv::GaussianBlur(g, e.grey, cv::Size(0, 0), kEdgeBlur);
  e.level = 0.5 * (a + b);
  return e;
}

double bilinear(const cv::Mat1f& g, const cv::Point2d& p) {
  const int i = std::clamp(static_cast<int>(std::floor(p.x)), 0, g.cols - 2);
  const int j = std::clamp(static_cast<int>(std::floor(p.y)), 0, g.rows - 2);
  const double fx = std::clamp(p.x - i, 0.0, 1.0), fy = std::clamp(p.y - j, 0.0, 1.0);
  return (1 - fx) * (1 - fy) * g(j, i) + fx * (1 - fy) * g(j, i + 1) + (1 - fx) * fy * g(j + 1, i) +
         fx * fy * g(j + 1, i + 1);
}

// Sub-pixel edge: each boundary-pixel centre (half a pixel inside the grain)
// moves along the local normal to where the edge image crosses its level,
// the crossing nearest to it within kEdgeSearch; none found (a one-pixel
// spur, fainter than the level once blurred): the point stays.
std::vector<cv::Point2d> on_edge(const std::vector<cv::Point>& raw, const EdgeImage& e) {
  std::vector<cv::Point2d> c(raw.begin(), raw.end());
  const std::vector<cv::Point2d> dir = smoothed(c, 2.0);  // normals from the chain, 2 px smoothed
  const int n = static_cast<int>(c.size());
  const double du = 0.125;  // [px] search step; linear interpolation between steps
  std::vector<cv::Point2d> out(c);
  for (int i = 0; i < n; ++i) {
    const cv::Point2d t = dir[(i + 1) % n] - dir[(i + n - 1) % n];
    const double len = std::hypot(t.x, t.y);
    if (!(len > 0)) continue;
    const cv::Point2d nn(t.y / len, -t.x / len);
    double best = 0, prev = bilinear(e.grey, c[i] - kEdgeSearch * nn) - e.level;
    bool found = false;
    for (double u = -kEdgeSearch + du; u <= kEdgeSearch + 1e-9; u += du) {
      const double cur = bilinear(e.grey, c[i] + u * nn) - e.level;
      if ((prev < 0) != (cur < 0)) {
        const double x = u - du + du * prev / (prev - cur);
        if (!found || std::abs(x) < std::abs(best)) best = x;
        found = true;
      }
      prev = cur;
    }
    out[i] = c[i] + best * nn;
  }
  return out;
}

Contour simplified(const std::vector<cv::Point2d>& edge, const ImportOptions& o, double eps) {
  const std::vector<cv::Point2d> sm = smoothed(edge, o.smooth);
  std::vector<cv::Point2f> s, f32;
  for (const cv::Point2d& q : sm) f32.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  if (eps > 0) cv::approxPolyDP(f32, s, eps, true);
  else s = f32;
  Contour c;
  const double f = 1e-3 / o.px_per_mm;  // pixel (col, row) to metres, y up
  for (const cv::Point2f& q : s) c.emplace_back(q.x * f, -q.y * f);
  return c;
}

}  // namespace

ImportResult import_outline(const cv::Mat& grey, const ImportOptions& o, const std::string& name) {
  if (grey.empty()) throw InputError(name, 0, "", "empty or unreadable image");
  if (!(o.px_per_mm > 0)) throw InputError("--px-per-mm", 0, "", "must be > 0");
  ImportResult r;
  cv::Mat1b mask = binarise(grey, o, r.threshold);
  std::vector<cv::Point> raw = largest(mask, r.components, name);
  // Repair: a finer tolerance first (simplification cuts across thin necks),
  // then a 3x3 opening (one-pixel spurs make the traced contour retrace
  // itself), until CGAL finds the polygon simple.
  // The edge image: the grey image; after an opening, the opened mask (the
  // grey image still holds the spur the opening removed).
  EdgeImage e = edge_image(grey, mask, o.invert);
  double eps = o.simplify;
  std::vector<cv::Point2d> edge = on_edge(raw, e);
  Contour c = simplified(edge, o, eps);
  while (c.size() < 3 || !is_simple(c)) {
    if (++r.repairs > 8) throw InputError(name, 0, "", "cannot repair the grain outline into a simple polygon");
    if (eps > 0.02) eps *= 0.5;
    else {
      cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
      raw = largest(mask, r.components, name);
      e = edge_image(mask, mask, true);  // the mask has the grain bright
      edge = on_edge(raw, e);
      eps = o.simplify;
    }
    c = simplified(edge, o, eps);
  }
  r.boundary_pixels = static_cast<int>(raw.size());
  c = counterclockwise(c);
  const PolygonProps p = polygon_props(c);
  for (Vec2& v : c) v -= p.centroid;
  r.outline = c;
  return r;
}

}  // namespace sg::geom
