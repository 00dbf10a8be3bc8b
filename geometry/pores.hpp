#pragma once
// Pores of a binary void mask (seed 001 section 5, fig. 5): exact Euclidean
// distance map of the void (OpenCV distanceTransform, DIST_L2 with
// DIST_MASK_PRECISE: the distance from every void pixel centre to the nearest
// solid pixel centre, no chamfer error), void components, optionally cut into
// chambers (geometry/chambers.hpp), and per pore the largest inscribed circle.
//
// Connectivity: void pixels are 4-connected (so the solid is 8-connected). Two
// grains touching at a point leave, at worst, a diagonal chain of void pixels
// at the contact; with 8-connected void that chain would merge the pores on
// either side of every contact.
//
// Inscribed radius. The EDT maximum over the pore's pixels (r_edt) is off by
// up to ~0.7 px: its samples sit at pixel centres, not at the circle's centre
// (the map is a cone at its peak), and the solid pixel centres it measures to
// lie inside the grains. `radius_px` is the largest circle, centred within
// 1.5 px of the EDT peak, that contains no point of the sub-pixel boundary
// (the 1/2 isoline of the mask blurred by a Gaussian of boundary_sigma_px,
// interpolated linearly between pixel centres) and no solid pixel centre
// (so solids thinner than the blur still count), found by a grid search of
// step 1/4 px refined to 1/256 px. On lattices of discs its mean error is
// within 0.3%, its worst 1.35% (square, 100 px per diameter) and 1.6%
// (hexagonal, 200 px per diameter) where the EDT maximum is off by up to 2.0%
// and 3.0% (tests/unit/test_pores.cpp); on a deposited packing its error is
// ~0.2 px at any resolution (docs/pores.md).
// A pore thinner than the blur (its peak outside the isoline) keeps r_edt.
#include "geometry/chambers.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace sg::geom {

constexpr double boundary_sigma_px = 1.0;  // [px] blur that defines the sub-pixel boundary

struct PoreOptions {
  bool chambers = false;  // watershed partition of connected void (SNOW-like)
  ChamberOptions chamber;
};

struct Pore {
  int component = 0;           // connected void component (1-based) holding the pore
  std::int64_t area_px = 0;    // [px]
  double r_edt_px = 0;         // [px] maximum of the EDT over the pore's pixels
  cv::Point peak;              // pixel (x = column, y = row) of that maximum
  double radius_px = 0;        // [px] largest inscribed radius (to the sub-pixel boundary)
  cv::Point2d centre_px;       // (column, row) of its centre, fractional
  bool border = false;         // touches the edge of the raster (a cut of the region)
};

struct PoreMap {
  cv::Mat1i labels;            // 0 solid, k >= 1: pore k (pores[k - 1])
  cv::Mat1f dist;              // [px] Euclidean distance map (0 on solid)
  int components = 0;          // connected void components
  std::vector<Pore> pores;
  std::int64_t void_px = 0;
  struct Seconds { double edt = 0, components = 0, chambers = 0, pores = 0; } seconds;
};

// void_mask: 1 void, 0 solid. Throws std::invalid_argument for other values
// or without a solid pixel (the distance map would be unbounded).
PoreMap analyse_pores(const cv::Mat1b& void_mask, const PoreOptions& o);

// Bytes the analysis of a rows x cols mask needs at its peak (mask, distance
// map, labels; with chambers the smoothed map, markers and the flood queue);
// measured on deposited packings plus a margin, see docs/pores.md.
std::int64_t pore_analysis_bytes(std::int64_t rows, std::int64_t cols, bool chambers);

// The exact EDT of the void (1) to the solid (0): OpenCV's DIST_L2,
// DIST_MASK_PRECISE, with a work-around for OpenCV < 4.8, whose result is
// wrong beyond 4096 columns (see pores.cpp).
cv::Mat1f exact_distance_map(const cv::Mat1b& void_mask);

// The largest inscribed circle near `peak` (used by analyse_pores).
cv::Point2d refine_inscribed_circle(const cv::Mat1b& void_mask, cv::Point peak, double d_peak, double& radius);

}  // namespace sg::geom
