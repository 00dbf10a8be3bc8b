#pragma once
// Reproducible generator of angular, possibly non-convex grain outlines with
// a target roundness and sphericity (as measured by describe()). The
// algorithm is described in shape_generator.cpp and docs/shapes.md.
#include <cstdint>

#include "geometry/descriptors.hpp"

namespace sg::geom {

struct ShapeTarget {
  double roundness = 0.3;             // target of describe().roundness, in (0, 1)
  double sphericity = 0.55;           // target of describe().sphericity, in (0, 1)
  double equivalent_diameter = 0.04;  // [m] the outline is scaled so d_eq matches exactly
  bool allow_concave = true;          // a few re-entrant (concave) vertices
  std::uint64_t seed = 1;
  double tolerance = 0.03;            // accept when |R - Rt| and |S - St| are both below
  int max_candidates = 4000;
};

struct GeneratedShape {
  Contour outline;              // [m] counter-clockwise, simple, centroid at the origin
  ShapeDescriptors measured;    // describe(outline)
  std::uint64_t seed = 0;       // the target's seed
  int candidates_tried = 0;     // including the accepted one
};

// Deterministic for a given target: bit for bit on one platform. Across
// platforms, last-ulp differences of std::sin/cos/atan2/pow can move the
// vertices by ~1e-10 relative (or, in a borderline case, change which
// candidate is accepted); the random stream itself is portable. Throws
// std::invalid_argument for a meaningless target and std::runtime_error when
// no candidate within tolerance is found in max_candidates tries.
GeneratedShape generate_shape(const ShapeTarget& t);

}  // namespace sg::geom
