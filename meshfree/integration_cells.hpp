#pragma once
// Background integration cells for EFG. The weak form is integrated over
// triangles of a constrained Delaunay triangulation of the field nodes whose
// constraints are the boundary ring, so the cells tile exactly the polygon of
// the ring (the discretised contour) - no cell straddles the outline and the
// quadrature weights sum to its area.
#include "meshfree/node_cloud.hpp"

#include <array>
#include <vector>

namespace sg::mf {

struct QuadraturePoint {
  geom::Vec2 x;  // [m] reference position
  double w;      // [m^2] weight, per unit thickness
  int cell;      // index into Cells::tri
};

struct Cells {
  std::vector<std::array<int, 3>> tri;  // node indices, counter-clockwise
  std::vector<QuadraturePoint> qp;
};

// order 1: one point per triangle (centroid, exact for linear integrands);
// order 2: three points at barycentric (2/3, 1/6, 1/6) and permutations,
// weights area/3 (exact for quadratics).
// Throws std::invalid_argument for another order, a ring of < 3 nodes,
// mismatched sizes or coincident nodes.
Cells make_cells(const NodeCloud& c, int order);

}  // namespace sg::mf
