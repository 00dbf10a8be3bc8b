#include "apps/micro_figures.hpp"

#include "apps/plot.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace sg::app {
namespace {
constexpr double pi = std::numbers::pi;

void label(cv::Mat& m, const std::string& s, cv::Point p, double scale = 0.5, const cv::Scalar& c = {0, 0, 0}) {
  cv::putText(m, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

// Direction of n folded into [0, pi).
double folded(const Vec2& n) {
  double t = std::atan2(n.y(), n.x());
  if (t < 0) t += pi;
  return t >= pi ? 0 : t;
}
}  // namespace

std::vector<double> normal_rose(const std::vector<Vec2>& normals, int bins) {
  std::vector<double> d(bins, 0.0);
  if (normals.empty()) return d;
  const double w = pi / bins;  // bins centred on k w, so that 0 and 90 degrees are bin centres
  for (const Vec2& n : normals) d[static_cast<int>(std::floor(folded(n) / w + 0.5)) % bins] += 1.0 / (normals.size() * w);
  return d;
}

namespace {
// Polar frame of the rose: centre and scale [px per 1/rad].
struct Polar {
  cv::Point2d c;
  double R;
  cv::Point at(double t, double rho) const {
    return {cvRound(c.x + R * rho * std::cos(t)), cvRound(c.y - R * rho * std::sin(t))};
  }
};

// One set: its rose (bins centred on k w, drawn at theta and theta + pi) and
// the dashed second-order curve of its fabric.
void draw_set(cv::Mat3b& img, const Polar& p, const std::vector<double>& rose, const Fabric& f, const cv::Scalar& c,
              int thickness) {
  const int bins = static_cast<int>(rose.size());
  const double w = pi / bins;
  std::vector<cv::Point> poly;
  for (int half = 0; half < 2; ++half)
    for (int k = 0; k < bins; ++k) {
      poly.push_back(p.at(half * pi + (k - 0.5) * w, rose[k]));
      poly.push_back(p.at(half * pi + (k + 0.5) * w, rose[k]));
    }
  cv::polylines(img, poly, true, c, thickness, cv::LINE_AA);
  std::vector<cv::Point> fit;
  for (int k = 0; k <= 360; ++k) {
    const double t = k * pi / 180;
    fit.push_back(p.at(t, f.count ? (1 + 2 * f.deviator * std::cos(2 * (t - f.angle))) / pi : 0));
  }
  for (std::size_t k = 0; k + 1 < fit.size(); k += 2) cv::line(img, fit[k], fit[k + 1], c, 1, cv::LINE_AA);
}
}  // namespace

cv::Mat3b fabric_figure(const ContactNetwork& n, const FabricSet& f, int bins) {
  std::vector<Vec2> all, strong, weak;
  contact_normals(n, all, strong, weak);
  const std::vector<double> rose[3] = {normal_rose(all, bins), normal_rose(strong, bins), normal_rose(weak, bins)};
  const Fabric* fab[3] = {&f.all, &f.strong, &f.weak};
  const cv::Scalar colour[3] = {{60, 60, 60}, {40, 39, 214}, {180, 119, 31}};
  const char* name[3] = {"all", "strong (fn > <fn>)", "weak"};
  double top = 1 / pi;
  for (const auto& r : rose)
    for (double v : r) top = std::max(top, v);
  cv::Mat3b img(700, 640, cv::Vec3b(255, 255, 255));
  const Polar p{{320, 370}, 260 / top};
  for (int k = 1; k <= 4; ++k) cv::circle(img, p.c, cvRound(k * 65.0), cv::Scalar(215, 215, 215), 1, cv::LINE_AA);
  cv::line(img, {40, 370}, {600, 370}, cv::Scalar(200, 200, 200));
  cv::line(img, {320, 90}, {320, 650}, cv::Scalar(200, 200, 200));
  for (int s = 0; s < 3; ++s) {
    draw_set(img, p, rose[s], *fab[s], colour[s], s == 0 ? 2 : 1);
    char b[160];
    std::snprintf(b, sizeof b, "%s: N = %d, phi1 - phi2 = %.3f, major at %.1f deg", name[s], fab[s]->count,
                  fab[s]->deviator, fab[s]->angle * 180 / pi);
    label(img, b, {20, 50 + 20 * s}, 0.48, colour[s]);
  }
  label(img, "Contact-normal rose (density, 1/rad; dashed: 2nd-order fabric fit)", {20, 25}, 0.5);
  char b[64];
  std::snprintf(b, sizeof b, "outer circle %.3g / rad", 4 * 65.0 / p.R);
  label(img, b, {440, 690}, 0.42);
  return img;
}

namespace {
struct Frame {
  double x0, y1, scale;  // [m], [m], [px/m]
  cv::Point px(const Vec2& p) const { return {cvRound((p.x() - x0) * scale), cvRound((y1 - p.y()) * scale)}; }
};

void draw_grains(cv::Mat3b& img, const ContactNetwork& n, const Frame& f) {
  for (std::size_t i = 0; i < n.size(); ++i) {
    std::vector<cv::Point> poly;
    for (int k = n.contour_start[i]; k < n.contour_start[i + 1]; ++k) poly.push_back(f.px(n.contour[k]));
    if (poly.size() < 3) continue;
    const bool soft = n.soft(static_cast<int>(i));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, soft ? cv::Scalar(250, 225, 200) : cv::Scalar(215, 215, 215),
                 cv::LINE_AA);
    cv::polylines(img, poly, true, cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  }
}
}  // namespace

cv::Mat3b force_chain_figure(const ContactNetwork& n, const Micromechanics& m, int max_side) {
  const Container& b = m.box;
  const double pad = 0.5 * m.d50;
  const double x0 = b.x0 - pad, x1 = b.x1 + pad, y0 = b.y0 - pad, y1 = b.y1 + pad;
  const double scale = (max_side - 60) / std::max(x1 - x0, y1 - y0);
  const Frame f{x0, y1, scale};
  cv::Mat3b img(cvRound((y1 - y0) * scale) + 40, cvRound((x1 - x0) * scale), cv::Vec3b(255, 255, 255));
  draw_grains(img, n, f);
  for (const NetWall& w : n.walls) cv::line(img, f.px(w.a), f.px(w.b), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  const double mean = m.share.mean;
  const cv::Scalar type_colour[3] = {{0, 0, 0}, {40, 39, 214}, {200, 90, 20}};
  for (const NetContact& k : n.contacts) {
    if (k.wall() || !(k.fn > 0) || !(mean > 0)) continue;
    const int width = std::clamp(cvRound(3 * k.fn / mean), 1, 12);
    cv::line(img, f.px(n.x[k.a]), f.px(n.x[k.b]), type_colour[static_cast<int>(k.type)], width, cv::LINE_AA);
  }
  char t[200];
  std::snprintf(t, sizeof t, "t = %.4g s: force chains, width 3 px x fn/<fn>, <fn> = %.3g N/m; black rigid-rigid, "
                             "red rigid-soft, blue soft-soft", n.time, mean);
  label(img, t, {10, img.rows - 14}, 0.42);
  return img;
}

cv::Mat3b force_pdf_figure(const ForcePdf& p) {
  Series s{"grain-grain contacts", {0}, {0}, palette(0), false};
  double top = 0;
  for (std::size_t k = 0; k < p.density.size(); ++k) {  // bins centred on k w, bin 0 from 0
    const double x0 = std::max(0.0, (k - 0.5) * p.bin), x1 = (k + 0.5) * p.bin;
    s.x.insert(s.x.end(), {x0, x1});
    s.y.insert(s.y.end(), {p.density[k], p.density[k]});
    top = std::max(top, p.density[k]);
  }
  s.x.push_back(s.x.back());
  s.y.push_back(0);
  Axes a;
  a.title = "Normal-force PDF";
  a.xlabel = "fn / <fn>";
  a.ylabel = "probability density";
  a.x1 = std::max(1.0, (p.density.size() + 0.5) * p.bin);
  a.y1 = top > 0 ? 1.1 * top : 1;
  return line_plot(a, {s});
}

}  // namespace sg::app
