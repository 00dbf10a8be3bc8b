#pragma once
// Signed distance queries against a rigid outline in its own body frame.
//
// A node-to-segment contact needs, for a node of another body, the closest
// point of this outline and whether the node is inside. Both come from the
// closest feature: an edge interior decides by the edge normal, a vertex by
// its pseudo-normal (sum of the two adjacent edge normals), which is correct
// for non-convex outlines too. A uniform grid in the body frame lists, per
// cell, the edges that can lie within `reach` of a point of the cell, so a
// query touches a handful of edges instead of all of them.
//
// The depth is a smooth minimum of the distances to the listed edges,
// d_s = -eps ln sum exp(-d_i / eps), not the plain minimum: a node that
// crosses the medial axis of a corner region (equally far from two faces)
// would otherwise see its force turn by the corner angle within one step,
// which an explicit integrator turns into an energy error per event. With
// the smooth minimum the penalty potential 1/2 k L d_s^2 is C1 and its force
// k L d_s grad(d_s) turns gradually; far from corners d_s equals the
// distance to the nearest face to round-off. eps is set by the caller.
#include "geometry/polygon.hpp"

#include <cstdint>
#include <vector>

namespace sg {

struct ShapeHit {
  double depth = 0;             // [m] > 0: the point is inside, by this much
  geom::Vec2 closest{0, 0};     // [m] p + depth * normal (body frame)
  geom::Vec2 normal{0, 0};      // outward unit direction of -grad(depth)
  double grad = 1;              // |grad(depth)| <= 1 (< 1 only near a medial axis)
};

class ShapeQuery {
 public:
  ShapeQuery() = default;
  // outline: counter-clockwise, body frame. reach [m]: deepest penetration
  // that is still found (deeper points count as outside: the run's
  // penetration monitor stops long before that).
  // smooth [m]: width eps of the smooth minimum (0: plain minimum).
  ShapeQuery(const geom::Contour& outline, double reach, double smooth = 0);
  // True and fills hit when p (body frame) is inside by 0 < depth <= reach.
  bool inside(const geom::Vec2& p, ShapeHit& hit) const;
  double reach() const { return reach_; }

 private:
  geom::Contour v_;                   // vertices
  std::vector<geom::Vec2> edge_n_;    // outward unit normal of edge i -> i+1
  std::vector<geom::Vec2> vert_n_;    // pseudo-normal at vertex i
  std::vector<std::int32_t> cell_start_, cell_edges_;
  geom::Vec2 lo_{0, 0};
  double cell_ = 1, reach_ = 0, smooth_ = 0;
  int nx_ = 0, ny_ = 0;
};

}  // namespace sg
