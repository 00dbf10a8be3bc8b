#pragma once
// Geometry of a whole packing: the convex hull used by the void-ratio method
// of seed 001 (a tight convex polygon around all grain contours).
#include "geometry/polygon.hpp"

namespace sg::geom {

// Counter-clockwise convex hull (CGAL convex_hull_2) of a point cloud.
Contour convex_hull(const std::vector<Vec2>& points);

}  // namespace sg::geom
