#pragma once
// Polygons of rigid grains. Simplicity and orientation are decided by CGAL
// (exact predicates), the mass properties by the closed-form Green's-theorem
// sums, which are exact for straight-edged polygons (no quadrature error).
#include <Eigen/Core>
#include <vector>

namespace sg::geom {

using Vec2 = Eigen::Vector2d;
using Contour = std::vector<Vec2>;  // closed; last vertex joins the first

struct PolygonProps {
  double area = 0;        // [m^2] (positive)
  Vec2 centroid{0, 0};    // [m]
  double Ixx = 0;         // [m^4] int (y-yc)^2 dA
  double Iyy = 0;         // [m^4] int (x-xc)^2 dA
  double Ixy = 0;         // [m^4] int (x-xc)(y-yc) dA
  double polar() const { return Ixx + Iyy; }  // [m^4] about centroid
};

double signed_area(const Contour& c);          // CGAL; > 0 for counter-clockwise
bool is_simple(const Contour& c);              // CGAL: no self-intersection
bool is_counterclockwise(const Contour& c);    // CGAL orientation
Contour counterclockwise(Contour c);           // reversed if clockwise
PolygonProps polygon_props(const Contour& c);  // any orientation, simple polygon
double perimeter(const Contour& c);
// Even-odd rule; valid for non-convex polygons.
bool contains(const Contour& c, const Vec2& p);
// Distance from p to the polygon boundary.
double boundary_distance(const Contour& c, const Vec2& p);
// Rigid motion: rotate by theta [rad] about the origin then translate.
Contour transformed(const Contour& c, double theta, const Vec2& t);
// Area of the part of the polygon inside the axis-aligned rectangle [lo, hi].
// Sutherland-Hodgman against a convex window keeps the area exact for
// non-convex subjects (degenerate bridging edges carry zero area).
double clipped_area(const Contour& c, const Vec2& lo, const Vec2& hi);

}  // namespace sg::geom
