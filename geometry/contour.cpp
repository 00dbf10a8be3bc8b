#include "geometry/contour.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sg::geom {

ContourNodes discretise(const Contour& outline, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument("contour node spacing must be > 0");
  ContourNodes out;
  const std::size_t n = outline.size();
  std::vector<double> seg_len;  // length of the sub-segment leaving each node
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = outline[i];
    const Vec2& b = outline[(i + 1) % n];
    const double len = (b - a).norm();
    const int parts = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    for (int k = 0; k < parts; ++k) {
      out.nodes.push_back(a + (b - a) * (static_cast<double>(k) / parts));
      seg_len.push_back(len / parts);
    }
  }
  const std::size_t m = out.nodes.size();
  out.tributary.resize(m);
  for (std::size_t i = 0; i < m; ++i) out.tributary[i] = 0.5 * (seg_len[i] + seg_len[(i + m - 1) % m]);
  return out;
}

Contour circle_polygon(double r, int n) {
  Contour c;
  c.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    c.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return c;
}

}  // namespace sg::geom
