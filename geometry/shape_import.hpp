#pragma once
// A grain outline from a photograph or scan (one grain per image): threshold
// (Otsu unless given), the outer contour of the largest grain component
// (OpenCV), each boundary-pixel centre moved along its normal onto the
// sub-pixel edge (the 50% grey level between grain and local background of
// the 1-px blurred image: exact for anti-aliased images, unbiased for binary
// ones), Gaussian smoothing along it, Douglas-Peucker simplification, and a
// CGAL validity check with repair of self-intersections. Accuracy and the
// limits of the roundness descriptor: docs/shapes.md.
#include "geometry/polygon.hpp"

#include <opencv2/core.hpp>

namespace sg::geom {

struct ImportOptions {
  double px_per_mm = 0;   // [px/mm] image resolution (required, > 0)
  int threshold = -1;     // grey level: grain where level < T (bright background); -1: Otsu
  bool invert = false;    // grain bright on a dark background
  double smooth = 2.0;    // [px] Gaussian sigma along the traced contour (removes the pixel
                          //      staircase, which the corner-circle roundness would read as corners)
  double simplify = 0.25; // [px] Douglas-Peucker tolerance; 0: keep every smoothed boundary point
};

struct ImportResult {
  Contour outline;             // [m] counter-clockwise, y up, centroid at the origin
  int threshold = 0;           // grey level used
  int boundary_pixels = 0;     // points of the traced contour
  int components = 0;          // grain components found (the largest is kept)
  int repairs = 0;             // self-intersection repairs (finer simplification, then opening)
};

// InputError (file = `name`) for an empty image, no grain, or a grain that
// touches the border (cut off).
ImportResult import_outline(const cv::Mat& grey, const ImportOptions& o, const std::string& name);

}  // namespace sg::geom
