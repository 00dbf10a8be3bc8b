#pragma once
// Broad phase: candidate body pairs whose boxes, inflated by a margin, overlap.
// A uniform cell list (cell >= largest inflated box) finds them in O(N); the
// list is kept until some body has moved more than half the margin (Verlet
// idea), so most steps only re-check exact boxes of known candidates.
#include "geometry/polygon.hpp"

#include <cstdint>
#include <vector>

namespace sg {

struct Aabb {
  geom::Vec2 lo{0, 0}, hi{0, 0};  // [m]
  bool overlaps(const Aabb& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y();
  }
  Aabb inflated(double m) const { return {lo.array() - m, hi.array() + m}; }
};

struct CandidatePair {
  std::int32_t a, b;  // body indices, a < b; b < 0 is wall -(b+1)
  bool operator<(const CandidatePair& o) const { return a != o.a ? a < o.a : b < o.b; }
  bool operator==(const CandidatePair& o) const { return a == o.a && b == o.b; }
};

// Sorted candidates: body-body pairs then body-wall pairs (walls are given as
// their boxes). margin [m] >= 0.
std::vector<CandidatePair> find_candidates(const std::vector<Aabb>& bodies,
                                           const std::vector<Aabb>& walls, double margin);

}  // namespace sg
