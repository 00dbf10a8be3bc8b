#include "meshfree/node_cloud.hpp"

#include "geometry/contour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sg::mf {
namespace {

void check_input(const geom::Contour& contour, double h) {
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("node cloud: spacing h must be a finite value > 0 [m], got " +
                                std::to_string(h));
  if (contour.size() < 3)
    throw std::invalid_argument("node cloud: contour needs >= 3 vertices, got " +
                                std::to_string(contour.size()));
  for (const geom::Vec2& v : contour)
    if (!v.allFinite()) throw std::invalid_argument("node cloud: contour vertex is not finite");
  if (!geom::is_simple(contour))
    throw std::invalid_argument("node cloud: contour is not simple (it self-intersects)");
  const double area = geom::polygon_props(contour).area;
  if (!(area > 0)) throw std::invalid_argument("node cloud: contour has zero area");
  const double estimate = area / (h * h * std::sqrt(3.0) / 2) + geom::perimeter(contour) / h;
  if (estimate > max_cloud_nodes)
    throw std::invalid_argument("node cloud: h = " + std::to_string(h) + " m would give ~" +
                                std::to_string(static_cast<long long>(estimate)) +
                                " nodes; increase h");
}

// Triangular lattice points of pitch h (rows h sqrt(3)/2 apart, odd rows
// shifted by h/2) that lie at least 0.5 h inside the contour. Anchored at the
// centroid so symmetric outlines get symmetric clouds.
std::vector<geom::Vec2> interior_lattice(const geom::Contour& contour, double h) {
  const geom::Vec2 c = geom::polygon_props(contour).centroid;
  geom::Vec2 lo = contour.front(), hi = contour.front();
  for (const geom::Vec2& v : contour) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double dy = h * std::sqrt(3.0) / 2;
  const int j0 = static_cast<int>(std::floor((lo.y() - c.y()) / dy));
  const int j1 = static_cast<int>(std::ceil((hi.y() - c.y()) / dy));
  const int i0 = static_cast<int>(std::floor((lo.x() - c.x()) / h)) - 1;
  const int i1 = static_cast<int>(std::ceil((hi.x() - c.x()) / h)) + 1;
  std::vector<geom::Vec2> out;
  for (int j = j0; j <= j1; ++j) {
    const double shift = (j % 2 != 0) ? 0.5 * h : 0.0;
    for (int i = i0; i <= i1; ++i) {
      const geom::Vec2 p(c.x() + i * h + shift, c.y() + j * dy);
      if (geom::contains(contour, p) && geom::boundary_distance(contour, p) >= 0.5 * h)
        out.push_back(p);
    }
  }
  return out;
}

}  // namespace

std::vector<double> nearest_distances(const std::vector<geom::Vec2>& p) {
  const std::size_t n = p.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a].x() < p[b].x(); });
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  // Each point scans outwards both ways in x until the x-gap alone exceeds
  // its best distance so far.
  auto scan = [&](std::size_t i, std::size_t b) {
    const double gap = std::abs(p[b].x() - p[i].x());
    if (gap >= best[i]) return false;
    best[i] = std::min(best[i], (p[b] - p[i]).norm());
    return true;
  };
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t i = order[a];
    std::size_t b = a + 1;
    while (b < n && scan(i, order[b])) ++b;
    b = a;
    while (b > 0 && scan(i, order[b - 1])) --b;
  }
  return best;
}

NodeCloud make_node_cloud(const geom::Contour& contour, double h) {
  check_input(contour, h);
  const geom::Contour ccw = geom::counterclockwise(contour);
  NodeCloud cloud;
  cloud.x = geom::discretise(ccw, h).nodes;
  cloud.boundary_count = static_cast<int>(cloud.x.size());
  const std::vector<geom::Vec2> inner = interior_lattice(ccw, h);
  cloud.x.insert(cloud.x.end(), inner.begin(), inner.end());
  cloud.spacing = nearest_distances(cloud.x);
  return cloud;
}

NodeCloud make_disc_cloud(double radius, double h) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("disc cloud: radius must be a finite value > 0 [m], got " +
                                std::to_string(radius));
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("disc cloud: spacing h must be a finite value > 0 [m], got " +
                                std::to_string(h));
  // A chord 2 r sin(pi/n) is shorter than the arc 2 pi r / n <= h; at least a
  // hexagon so a coarse h still gives a recognisable disc.
  const double arcs = std::ceil(2 * std::numbers::pi * radius / h);
  if (arcs > max_cloud_nodes)
    throw std::invalid_argument("disc cloud: h = " + std::to_string(h) + " m is too small for r = " +
                                std::to_string(radius) + " m");
  const int n = std::max(6, static_cast<int>(arcs));
  return make_node_cloud(geom::circle_polygon(radius, n), h);
}

}  // namespace sg::mf
