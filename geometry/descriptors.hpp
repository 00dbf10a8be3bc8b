#pragma once
// Shape descriptors of rigid grain outlines (2D morphology): roundness by the
// corner-circle method, circle-ratio sphericity, aspect ratio, convexity.
// All descriptors are measured from the polygon itself; they are invariant
// under rigid motion and uniform scaling (up to round-off).
#include "geometry/polygon.hpp"

namespace sg::geom {

struct Circle {
  Vec2 centre{0, 0};  // [m]
  double radius = 0;  // [m]
};

// Largest circle inside a simple (possibly non-convex) polygon: grid search
// of boundary_distance over interior points, then a local ascent; the
// radius is accurate to ~1e-8 relative (see descriptors.cpp).
Circle max_inscribed_circle(const Contour& c);

// Smallest circle containing all vertices (CGAL::Min_circle_2, exact kernel).
Circle min_enclosing_circle(const Contour& c);

struct ShapeDescriptors {
  double area = 0;                 // [m^2]
  double perimeter = 0;            // [m]
  double equivalent_diameter = 0;  // [m] d_eq = sqrt(4 A / pi)
  double roundness = 0;            // Wadell roundness, corner-circle method, in [0, 1]
  double sphericity = 0;           // circle ratio R_inscribed / R_circumscribed, in [0, 1]
  double aspect_ratio = 0;         // length / width of the minimum-area bounding rectangle, >= 1
  double convexity = 0;            // area / convex hull area, in (0, 1]
  double inscribed_radius = 0;     // [m]
  double circumscribed_radius = 0; // [m]
  int corner_count = 0;            // convex corners found by the roundness method
};

// Any orientation; the polygon must be simple with non-zero area.
ShapeDescriptors describe(const Contour& c);

}  // namespace sg::geom
