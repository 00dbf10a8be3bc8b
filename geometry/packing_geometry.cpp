#include "geometry/packing_geometry.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

namespace sg::geom {

Contour convex_hull(const std::vector<Vec2>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_2> in, out;
  in.reserve(points.size());
  for (const Vec2& p : points) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  Contour hull;
  hull.reserve(out.size());
  for (const auto& p : out) hull.emplace_back(p.x(), p.y());
  return hull;
}

}  // namespace sg::geom
