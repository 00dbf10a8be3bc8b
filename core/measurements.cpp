#include "core/measurements.hpp"

#include "core/micromechanics.hpp"
#include "geometry/packing_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sg {

namespace {
void container_x(const World& w, double& x0, double& x1) {
  // The side walls are the vertical walls; fall back to the grains' extent.
  x0 = INFINITY;
  x1 = -INFINITY;
  for (const Wall& wl : w.walls())
    if (std::abs(wl.normal.x()) > 0.99) {
      (wl.normal.x() > 0 ? x0 : x1) = wl.a.x();
    }
  if (!std::isfinite(x0) || !std::isfinite(x1)) {
    x0 = INFINITY;
    x1 = -INFINITY;
    for (std::size_t i = 0; i < w.bodies().size(); ++i) {
      x0 = std::min(x0, w.box(i).lo.x());
      x1 = std::max(x1, w.box(i).hi.x());
    }
  }
}

double base_y(const World& w) {
  for (const Wall& wl : w.walls())
    if (wl.normal.y() > 0.99) return wl.a.y();
  double y = INFINITY;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) y = std::min(y, w.box(i).lo.y());
  return y;
}
}  // namespace

double packing_surface(const World& w, double d) {
  double x0, x1;
  container_x(w, x0, x1);
  const int strips = std::max(1, static_cast<int>((x1 - x0) / d));
  std::vector<double> top(strips, -INFINITY);
  for (std::size_t i = 0; i < w.bodies().size(); ++i) {
    const Vec2* p = w.nodes(i);
    for (int k = 0; k < w.node_count(i); ++k) {
      const int s = std::clamp(static_cast<int>((p[k].x() - x0) / (x1 - x0) * strips), 0, strips - 1);
      top[s] = std::max(top[s], p[k].y());
    }
  }
  double sum = 0;
  int n = 0;
  for (double t : top)
    if (std::isfinite(t)) sum += t, ++n;
  return n ? sum / n : base_y(w);
}

VoidRatio void_ratio(const World& w, double d) {
  VoidRatio r;
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) {
    r.solid_area += w.area(i);
    pts.insert(pts.end(), w.nodes(i), w.nodes(i) + w.node_count(i));
  }
  if (pts.size() < 3 || r.solid_area <= 0) return r;
  r.hull_area = geom::polygon_props(geom::convex_hull(pts)).area;
  r.hull = (r.hull_area - r.solid_area) / r.solid_area;
  double x0, x1;
  container_x(w, x0, x1);
  r.window_lo = Vec2(x0 + d, base_y(w) + d);
  r.window_hi = Vec2(x1 - d, packing_surface(w, d) - d);
  if (r.window_hi.x() <= r.window_lo.x() || r.window_hi.y() <= r.window_lo.y()) return r;
  double solid = 0;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) {
    const Aabb b = w.box(i);
    if (b.hi.x() < r.window_lo.x() || b.lo.x() > r.window_hi.x() || b.hi.y() < r.window_lo.y() ||
        b.lo.y() > r.window_hi.y())
      continue;
    // Disks: their outline is the node ring; clip it (area error O(h^2/r^2)).
    solid += geom::clipped_area(w.outline_world(static_cast<int>(i)), r.window_lo, r.window_hi);
  }
  const double window = (r.window_hi - r.window_lo).prod();
  r.window = solid > 0 ? (window - solid) / solid : 0;
  return r;
}

// One definition of a contact (core/contact_network.hpp) for every count.
Coordination coordination(const World& w) {
  const ContactNetwork n = contact_network(w);
  const CoordinationStats s = coordination_stats(n);
  Coordination c;
  c.contacts = s.contacts;
  c.z = s.z;
  std::vector<int> with_walls = s.per_grain;
  for (const NetContact& k : n.contacts) with_walls[k.a] += k.wall();
  for (int m : with_walls) c.rattlers += m < 2;
  return c;
}

}  // namespace sg
