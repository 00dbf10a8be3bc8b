#include "geometry/polygon.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>

namespace sg::geom {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPolygon = CGAL::Polygon_2<K>;

CgalPolygon to_cgal(const Contour& c) {
  CgalPolygon p;
  for (const Vec2& v : c) p.push_back(K::Point_2(v.x(), v.y()));
  return p;
}

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
}  // namespace

double signed_area(const Contour& c) { return to_cgal(c).area(); }

bool is_simple(const Contour& c) { return c.size() >= 3 && to_cgal(c).is_simple(); }

bool is_counterclockwise(const Contour& c) {
  return to_cgal(c).orientation() == CGAL::COUNTERCLOCKWISE;
}

Contour counterclockwise(Contour c) {
  if (!is_counterclockwise(c)) std::reverse(c.begin(), c.end());
  return c;
}

PolygonProps polygon_props(const Contour& c) {
  // Moments about the first vertex keep the sums well conditioned far from
  // the origin; then the parallel-axis theorem moves them to the centroid.
  const Vec2 o = c.front();
  double a2 = 0, cx = 0, cy = 0, ixx = 0, iyy = 0, ixy = 0;
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = c[i] - o, q = c[(i + 1) % n] - o;
    const double w = p.x() * q.y() - q.x() * p.y();
    a2 += w;
    cx += (p.x() + q.x()) * w;
    cy += (p.y() + q.y()) * w;
    ixx += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * w;
    iyy += (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) * w;
    ixy += (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) * w;
  }
  const double s = a2 > 0 ? 1.0 : -1.0;  // orientation-independent magnitudes
  PolygonProps r;
  r.area = 0.5 * a2 * s;
  const Vec2 g(cx / (3 * a2), cy / (3 * a2));
  r.centroid = o + g;
  r.Ixx = s * ixx / 12 - r.area * g.y() * g.y();
  r.Iyy = s * iyy / 12 - r.area * g.x() * g.x();
  r.Ixy = s * ixy / 24 - r.area * g.x() * g.y();
  return r;
}

double perimeter(const Contour& c) {
  double l = 0;
  for (std::size_t i = 0; i < c.size(); ++i) l += (c[(i + 1) % c.size()] - c[i]).norm();
  return l;
}

bool contains(const Contour& c, const Vec2& p) {
  bool inside = false;
  const std::size_t n = c.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = c[i];
    const Vec2& b = c[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double boundary_distance(const Contour& c, const Vec2& p) {
  double d = INFINITY;
  for (std::size_t i = 0; i < c.size(); ++i)
    d = std::min(d, segment_distance(c[i], c[(i + 1) % c.size()], p));
  return d;
}

Contour transformed(const Contour& c, double theta, const Vec2& t) {
  const double cs = std::cos(theta), sn = std::sin(theta);
  Contour out;
  out.reserve(c.size());
  for (const Vec2& v : c) out.emplace_back(cs * v.x() - sn * v.y() + t.x(), sn * v.x() + cs * v.y() + t.y());
  return out;
}

namespace {
// One Sutherland-Hodgman pass against the half plane dir*(p[axis]) <= dir*bound.
Contour clip_half(const Contour& in, int axis, double bound, double dir) {
  Contour out;
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = in[i];
    const Vec2& b = in[(i + 1) % n];
    const bool ain = dir * a[axis] <= dir * bound, bin = dir * b[axis] <= dir * bound;
    if (ain) out.push_back(a);
    if (ain != bin) {
      const double t = (bound - a[axis]) / (b[axis] - a[axis]);
      out.push_back(a + t * (b - a));
    }
  }
  return out;
}
}  // namespace

double clipped_area(const Contour& c, const Vec2& lo, const Vec2& hi) {
  Contour p = c;
  p = clip_half(p, 0, hi.x(), 1.0);
  if (p.size() >= 3) p = clip_half(p, 0, lo.x(), -1.0);
  if (p.size() >= 3) p = clip_half(p, 1, hi.y(), 1.0);
  if (p.size() >= 3) p = clip_half(p, 1, lo.y(), -1.0);
  if (p.size() < 3) return 0.0;
  double a2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a2 += u.x() * v.y() - v.x() * u.y();
  }
  return std::abs(0.5 * a2);
}

}  // namespace sg::geom
