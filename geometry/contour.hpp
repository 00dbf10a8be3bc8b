#pragma once
// Contact nodes on a grain outline. Node-to-segment contact needs nodes along
// every edge, not only at the vertices: a long flat edge resting on a corner
// would otherwise pass through it. Every vertex stays a node (corners are
// where contacts concentrate) and each edge gets ceil(L/h) equal sub-segments.
#include "geometry/polygon.hpp"

namespace sg::geom {

struct ContourNodes {
  Contour nodes;                    // [m] in the frame of the input outline
  std::vector<double> tributary;    // [m] half of each adjacent sub-segment
};

// spacing [m] > 0: the largest allowed distance between neighbouring nodes.
ContourNodes discretise(const Contour& outline, double spacing);

// Ring of n equally spaced points on a circle of radius r [m] centred at 0.
Contour circle_polygon(double r, int n);

}  // namespace sg::geom
