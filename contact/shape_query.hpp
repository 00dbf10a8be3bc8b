#pragma once
// Signed depth queries against a rigid outline in its own body frame.
//
// A node-to-segment contact needs, for a node of another body, how deep it
// is inside this outline (or how far outside, for the neighbours of
// penetrating nodes) and the direction that pushes it out. The sign comes
// from the closest feature: an edge interior decides by the edge normal, a
// vertex by its pseudo-normal (sum of the adjacent edge normals), which is
// correct for non-convex outlines too. A uniform grid in the body frame, one
// reach wider than the outline on every side, lists per cell the edges that
// can lie within `reach` of a point of the cell, so a query touches a handful
// of edges instead of all of them.
//
// The depth is not the plain distance to the nearest edge: at the medial
// axis of a corner region (equally far from two faces) that distance has a
// kink, the force would turn by the corner angle within one step, and an
// explicit integrator turns each such event into an energy error. The query
// blends the edges within reach of the point with a smooth minimum of width
// eps,
//   d_s = d_min - eps ln(S) (1 - exp(-d_min/eps)),  S = sum_i exp(-(d_i - d_min)/eps),
// which is the smooth minimum d_min - eps ln S (C-infinity) plus a part that
// carries the kink of d_min damped by exp(-d_min/eps), zero on the outline
// (so the signed depth sigma * d_s is continuous from inside to outside) and
// equal to the distance to the nearest face away from corners. The side
// sigma always comes from the closest feature: within about eps of a vertex
// where three or more edges are nearly equidistant, the formula can dip
// below zero; the depth is then 0 (on the outline, not in contact), so a
// blended value never moves a point to the other side.
#include "geometry/polygon.hpp"

#include <cstdint>
#include <vector>

namespace sg {

struct ShapeHit {
  double depth = 0;             // [m] signed: > 0 inside, < 0 outside
  geom::Vec2 normal{0, 0};      // outward unit direction of -grad(depth)
  double grad = 1;              // |grad(depth)|, 1 away from corners
  int edge = -1;                // nearest edge (vertex edge -> edge + 1) of the outline
  double t = 0;                 // [-] parameter of the nearest point on that edge
};

class ShapeQuery {
 public:
  ShapeQuery() = default;
  // outline: counter-clockwise, body frame. reach [m]: deepest penetration
  // and farthest outside distance that are still resolved. smooth [m]: eps.
  // classify_cells: mark the cells wholly outside the outline (a fast path
  // for inside(); O(cells x edges) to build, worth it for rigid shapes built
  // once, not for soft outlines rebuilt every step).
  ShapeQuery(const geom::Contour& outline, double reach, double smooth = 0, bool classify_cells = true);
  // The same for the n points at outline, reusing this query's storage.
  void assign(const geom::Vec2* outline, int n, double reach, double smooth, bool classify_cells);
  // Signed depth of p (body frame); false if p is farther than reach from
  // the outline (then nothing is filled).
  bool signed_depth(const geom::Vec2& p, ShapeHit& hit) const;
  // Listed edges of a cell whose offsets nearest() keeps for finish()'s
  // blend (longer lists are recomputed there).
  static constexpr int kKept = 16;
  struct Nearest {  // the nearest edge of a point and its side
    geom::Vec2 q{0, 0}, feature_n{0, 0};
    double dmin = 0, second = 0, sigma = 1, t = 0;
    int edge = -1;
    int kept = 0;                  // offsets kept: all listed edges of the cell, or 0
    geom::Vec2 off[kKept];         // [m] nearest point on listed edge k minus p
    double off2[kKept];            // [m^2] its squared length
  };
  // The distance search inside() did for a point it found outside within
  // the reach: signed_depth(probe) then needs no second search.
  struct Probe {
    geom::Vec2 p{0, 0};
    std::size_t cell = 0;
    Nearest m;
    bool valid = false;
  };
  // True when p is inside by depth > 0. Cells that lie wholly outside the
  // outline answer at once (most nodes tested by the narrow phase are there).
  // probe (optional): filled (valid) when p is outside within the reach.
  bool inside(const geom::Vec2& p, ShapeHit& hit, Probe* probe = nullptr) const;
  // signed_depth(probe.p, hit), the same bits, from a valid probe.
  bool signed_depth(const Probe& probe, ShapeHit& hit) const;
  // False when p is certainly more than margin (<= reach) outside.
  bool within(const geom::Vec2& p, double margin) const;
  double reach() const { return reach_; }

 private:
  struct Edge {  // edge i -> i+1: start, vector to the end, its squared length
    geom::Vec2 a{0, 0}, ab{0, 0};
    double len2 = 0;
  };
  bool nearest(const geom::Vec2& p, std::size_t cell, Nearest& m) const;
  void finish(const geom::Vec2& p, std::size_t cell, const Nearest& m, ShapeHit& hit) const;
  void classify_fine_cells();
  bool fine_outside(double fx, double fy) const;
  bool locate(const geom::Vec2& p, std::size_t& cell, double& fx, double& fy) const;

  // Fine cells per cell side for the outside bits: most nodes a narrow phase
  // tests lie outside within a few mm of the outline, in cells that hold
  // edges; a fine cell whose centre is outside by more than its half
  // diagonal answers them without a distance search.
  static constexpr int kFine = 8;

  geom::Contour v_;                   // vertices
  std::vector<Edge> edges_;           // edge i -> i+1, in index order
  std::vector<geom::Vec2> edge_n_;    // outward unit normal of edge i -> i+1
  std::vector<geom::Vec2> vert_n_;    // pseudo-normal at vertex i
  std::vector<std::int32_t> cell_start_, cell_edges_;
  std::vector<std::int32_t> edge_cells_, fill_;  // build scratch: cell range per edge, fill cursors
  std::vector<std::uint8_t> cell_outside_;  // 1: the cell holds no point of the polygon
  std::vector<std::uint64_t> fine_outside_;  // bit per fine cell (row-major, nx_ kFine per row): wholly outside
  geom::Vec2 lo_{0, 0};
  geom::Vec2 inner_lo_{0, 0}, inner_hi_{0, 0};  // the outline's own box
  double cell_ = 1, reach_ = 0, smooth_ = 0;
  int nx_ = 0, ny_ = 0;
};

}  // namespace sg
