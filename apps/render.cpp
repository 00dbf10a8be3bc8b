#include "apps/render.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace sg::app {
namespace {
constexpr int shift = 4;  // sub-pixel drawing: coordinates carry 4 fractional bits
constexpr int top = 40, side = 150, margin = 12;

// World [m] to picture pixels, y up.
struct View {
  double x0 = 0, y1 = 0, scale = 1;  // left, top [m]; px per m
  double wall_lo = 0, wall_hi = 0;   // [m] walls are drawn within these heights
  cv::Point px(const Vec2& p) const {
    return {cvRound(((p.x() - x0) * scale + margin) * (1 << shift)),
            cvRound(((y1 - p.y()) * scale + margin + top) * (1 << shift))};
  }
  cv::Point whole(const Vec2& p) const {
    const cv::Point q = px(p);
    return {q.x >> shift, q.y >> shift};
  }
};

View fit(const SnapshotData& s, int width, int& height) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  auto add = [&](const Vec2& p) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  };
  for (const Vec2& p : s.contour) add(p);
  if (x1 < x0) x0 = y0 = 0, x1 = y1 = 1;  // nothing to draw
  // Walls only as far as the packing reaches (plus 5% headroom): a deposition
  // box is much taller than its packing, and the picture is about the grains.
  const double lo = y0 - 0.01 * (y1 - y0), hi = y1 + 0.05 * (y1 - y0);
  for (std::size_t w = 0; w < s.wall_a.size(); ++w)
    for (const Vec2& p : {s.wall_a[w], s.wall_b[w]}) add(Vec2(p.x(), std::clamp(p.y(), lo, hi)));
  View v;
  v.x0 = x0, v.y1 = y1, v.wall_lo = lo, v.wall_hi = hi;
  v.scale = (width - side - 2 * margin) / std::max(x1 - x0, 1e-12);
  height = top + 2 * margin + static_cast<int>(std::ceil((y1 - y0) * v.scale));
  return v;
}

cv::Scalar viridis(double t) {
  static cv::Mat lut;
  if (lut.empty()) {
    cv::Mat1b ramp(1, 256);
    for (int i = 0; i < 256; ++i) ramp(0, i) = static_cast<unsigned char>(i);
    cv::applyColorMap(ramp, lut, cv::COLORMAP_VIRIDIS);
  }
  const cv::Vec3b c = lut.at<cv::Vec3b>(0, std::clamp(static_cast<int>(std::lround(t * 255)), 0, 255));
  return {double(c[0]), double(c[1]), double(c[2])};
}

// Rigid polygons sand, rigid disks steel blue, soft (rubber) grains dark grey.
cv::Scalar kind_colour(std::uint8_t k) {
  static const cv::Scalar c[] = {{130, 180, 215}, {200, 160, 110}, {75, 75, 75}};
  return k < 3 ? c[k] : cv::Scalar(200, 0, 200);
}

struct Field {
  std::vector<double> value;
  double lo = 0, hi = 1;
  std::string label;
};

Field field(const SnapshotData& s, Colouring c) {
  Field f;
  for (std::size_t i = 0; i < s.kind.size(); ++i)
    f.value.push_back(c == Colouring::speed ? s.velocity[i].norm()
                      : c == Colouring::omega ? s.omega[i]
                                              : static_cast<double>(s.material[i]));
  f.label = c == Colouring::speed ? "|v| [m/s]" : c == Colouring::omega ? "omega [rad/s]" : "material";
  if (f.value.empty()) return f;
  f.lo = *std::min_element(f.value.begin(), f.value.end());
  f.hi = *std::max_element(f.value.begin(), f.value.end());
  if (c == Colouring::omega) f.hi = std::max(std::abs(f.lo), std::abs(f.hi)), f.lo = -f.hi;  // symmetric: 0 mid
  if (c == Colouring::speed) f.lo = 0;
  if (f.hi <= f.lo) f.hi = f.lo + 1;
  return f;
}

void text(cv::Mat& m, const std::string& s, cv::Point p, double scale = 0.45) {
  cv::putText(m, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

void draw_grains(cv::Mat3b& m, const SnapshotData& s, const View& v, const RenderOptions& o) {
  const Field f = o.colour == Colouring::kind ? Field{} : field(s, o.colour);
  for (std::size_t i = 0; i < s.kind.size(); ++i) {
    std::vector<cv::Point> poly;
    for (std::int64_t k = s.contour_offset[i]; k < s.contour_offset[i + 1]; ++k) poly.push_back(v.px(s.contour[k]));
    if (poly.size() < 3) continue;
    const cv::Scalar c =
        o.colour == Colouring::kind ? kind_colour(s.kind[i]) : viridis((f.value[i] - f.lo) / (f.hi - f.lo));
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{poly}, c, cv::LINE_AA, shift);
    cv::polylines(m, poly, true, cv::Scalar(40, 40, 40), 1, cv::LINE_AA, shift);
  }
}

// Pair forces as lines between centres (to the contact point for walls);
// width max_line at the largest force, pairs below half a pixel left out so
// the strong network reads at a glance.
void draw_forces(cv::Mat3b& m, const SnapshotData& s, const View& v, const RenderOptions& o) {
  double fmax = 0;
  for (const Vec2& f : s.contact_force) fmax = std::max(fmax, f.norm());
  if (fmax <= 0) return;
  std::vector<std::size_t> order(s.contact_a.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return s.contact_force[a].norm() < s.contact_force[b].norm(); });
  for (std::size_t k : order) {
    const int w = static_cast<int>(std::lround(o.max_line * s.contact_force[k].norm() / fmax));
    if (w < 1) continue;
    const Vec2 a = s.position[s.contact_a[k]];
    const Vec2 b = s.contact_b[k] >= 0 ? s.position[s.contact_b[k]] : s.contact_point[k];
    cv::line(m, v.px(a), v.px(b), cv::Scalar(30, 30, 210), w, cv::LINE_AA, shift);
  }
}

// Each wall clipped to the heights of the picture (a side wall of the box
// would otherwise run through the title).
void draw_walls(cv::Mat3b& m, const SnapshotData& s, const View& v) {
  for (std::size_t w = 0; w < s.wall_a.size(); ++w) {
    Vec2 a = s.wall_a[w], b = s.wall_b[w];
    if (a.y() > b.y()) std::swap(a, b);
    if (b.y() < v.wall_lo || a.y() > v.wall_hi) continue;
    const double dy = b.y() - a.y();
    const Vec2 a1 = dy > 0 && a.y() < v.wall_lo ? Vec2(a + (b - a) * ((v.wall_lo - a.y()) / dy)) : a;
    const Vec2 b1 = dy > 0 && b.y() > v.wall_hi ? Vec2(a + (b - a) * ((v.wall_hi - a.y()) / dy)) : b;
    cv::line(m, v.px(a1), v.px(b1), cv::Scalar(0, 0, 0), 3, cv::LINE_AA, shift);
  }
}

void legend(cv::Mat3b& m, const SnapshotData& s, const RenderOptions& o) {
  const int x = m.cols - side + 16;
  int y = top + 20;
  if (o.colour == Colouring::kind) {
    const char* names[] = {"rigid polygon", "rigid disk", "soft (EFG)"};
    for (std::uint8_t k = 0; k < 3; ++k) {
      if (std::find(s.kind.begin(), s.kind.end(), k) == s.kind.end()) continue;
      cv::rectangle(m, cv::Rect(x, y - 11, 16, 14), kind_colour(k), cv::FILLED);
      cv::rectangle(m, cv::Rect(x, y - 11, 16, 14), cv::Scalar(40, 40, 40), 1);
      text(m, names[k], {x + 22, y}, 0.42);
      y += 22;
    }
  } else {
    const Field f = field(s, o.colour);
    const int h = std::min(220, std::max(60, m.rows - top - 80));
    for (int r = 0; r < h; ++r) cv::line(m, {x, y + r}, {x + 16, y + r}, viridis(1.0 - double(r) / (h - 1)), 1);
    cv::rectangle(m, cv::Rect(x, y, 17, h), cv::Scalar(0, 0, 0), 1);
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", f.hi);
    text(m, b, {x + 22, y + 8}, 0.4);
    std::snprintf(b, sizeof b, "%.3g", f.lo);
    text(m, b, {x + 22, y + h}, 0.4);
    text(m, f.label, {x - 6, y - 8}, 0.42);
    y += h + 24;
  }
  if (o.forces) {
    cv::line(m, {x, y - 4}, {x + 16, y - 4}, cv::Scalar(30, 30, 210), 3, cv::LINE_AA);
    text(m, "pair force", {x + 22, y}, 0.42);
  }
}

std::string default_title(const SnapshotData& s) {
  int n[3] = {0, 0, 0};
  for (std::uint8_t k : s.kind) n[std::min<int>(k, 2)]++;
  char b[200];
  std::snprintf(b, sizeof b, "t = %.3f s: %zu grains (%d polygons, %d disks, %d soft), %zu contacts", s.time,
                s.kind.size(), n[0], n[1], n[2], s.contact_a.size());
  return b;
}
}  // namespace

bool parse_colouring(const std::string& name, Colouring& c) {
  if (name == "kind") c = Colouring::kind;
  else if (name == "speed") c = Colouring::speed;
  else if (name == "omega") c = Colouring::omega;
  else if (name == "material") c = Colouring::material;
  else return false;
  return true;
}

cv::Mat3b render_snapshot(const SnapshotData& s, const RenderOptions& o) {
  int height = 0;
  const View v = fit(s, o.width, height);
  cv::Mat3b m(height, o.width, cv::Vec3b(255, 255, 255));
  draw_grains(m, s, v, o);
  if (o.forces) draw_forces(m, s, v, o);
  draw_walls(m, s, v);
  legend(m, s, o);
  text(m, o.title.empty() ? default_title(s) : o.title, {margin, 26}, 0.55);
  return m;
}

}  // namespace sg::app
