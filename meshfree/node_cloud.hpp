#pragma once
// Field nodes of an Element-Free Galerkin soft grain: a boundary ring on the
// outline (contact nodes and the constraint edges of the integration cells)
// plus interior nodes on a triangular lattice, the densest regular packing, so
// every MLS support holds a similar, well-spread set of neighbours.
#include "geometry/polygon.hpp"

#include <vector>

namespace sg::mf {

struct NodeCloud {
  std::vector<geom::Vec2> x;    // [m] reference positions, boundary nodes first
  int boundary_count = 0;       // nodes [0, boundary_count) lie on the contour, CCW
  std::vector<double> spacing;  // [m] local nodal spacing per node (distance to nearest other node)
};

// Boundary ring at spacing <= h [m] along any closed simple contour (every
// contour vertex is a ring node, see geom::discretise); interior nodes on a
// triangular lattice of pitch h centred on the centroid, clipped to points at
// least 0.5 h inside the contour so none crowds the ring.
// Throws std::invalid_argument for h not > 0, fewer than 3 vertices, a
// self-intersecting or zero-area contour, or h so small that the cloud would
// exceed max_cloud_nodes.
NodeCloud make_node_cloud(const geom::Contour& contour, double h);

// Disc of radius [m] centred at the origin: the contour is a circle_polygon
// with enough vertices that its chords are <= h.
NodeCloud make_disc_cloud(double radius, double h);

// Guard against a mistyped h allocating gigabytes.
inline constexpr double max_cloud_nodes = 1e7;

// Distance [m] from each point to its nearest other point (infinity for a
// single point). Sweep over x-sorted points: about O(N sqrt N) for clouds.
std::vector<double> nearest_distances(const std::vector<geom::Vec2>& p);

}  // namespace sg::mf
