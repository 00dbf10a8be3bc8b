// shapes import: a known outline drawn into an image comes back within 1% in
// area, sphericity and aspect ratio and within a quarter pixel (rms) of the
// drawn edge, anti-aliased or hard-edged; roundness within 2% for the
// anti-aliased drawing (not 1%: see the round-trip test); bad images are
// input errors.
#include "geometry/shape_import.hpp"

#include "geometry/descriptors.hpp"
#include "geometry/input_error.hpp"
#include "geometry/shape_io.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

namespace sg::geom {
namespace {

enum class Drawing {
  kAntiAliased,  // grey level = area coverage of the pixel (8 x 8 supersampled), as a camera sees it
  kBinary,       // hard-edged from the coverage: dark when at least half the pixel is grain
};

// The outline filled dark (40) on a light background (230) at px_per_mm, with a margin.
cv::Mat1b photograph(const Contour& c, double px_per_mm, Drawing d, int margin = 40) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Vec2& v : c) {
    x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
  }
  const int ss = 8;                        // supersampling
  const double s = px_per_mm * 1e3 * ss;   // supersampled px per m
  const int rows = static_cast<int>((y1 - y0) * px_per_mm * 1e3) + 2 * margin;
  const int cols = static_cast<int>((x1 - x0) * px_per_mm * 1e3) + 2 * margin;
  cv::Mat1b img(rows * ss, cols * ss, uchar(230));
  std::vector<cv::Point> p;
  const int sh = 8;  // sub-pixel vertices: the drawing is the polygon, not a rounded copy
  for (const Vec2& v : c)
    p.emplace_back(cvRound(((v.x() - x0) * s + margin * ss) * (1 << sh)),
                   cvRound(((y1 - v.y()) * s + margin * ss) * (1 << sh)));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{p}, cv::Scalar(40), cv::LINE_8, sh);
  cv::Mat1b grey;
  cv::resize(img, grey, cv::Size(cols, rows), 0, 0, cv::INTER_AREA);
  if (d == Drawing::kAntiAliased) return grey;
  cv::Mat1b light;
  cv::threshold(grey, light, 135, 1, cv::THRESH_BINARY);  // 135: half-way between 40 and 230
  return light * 190 + 40;
}

void expect_within(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

// Distance of the imported vertices to the drawn outline [px].
struct EdgeError {
  double rms = 0, max = 0;
};
EdgeError edge_error(const Contour& got, const Contour& drawn, double px_per_mm) {
  EdgeError e;
  for (const Vec2& v : got) {
    const double d = boundary_distance(drawn, v) * px_per_mm * 1e3;
    e.rms += d * d, e.max = std::max(e.max, d);
  }
  e.rms = std::sqrt(e.rms / static_cast<double>(got.size()));
  return e;
}

ShapeDescriptors round_trip(const Contour& drawn, double px_per_mm, Drawing d) {
  const ImportResult r = import_outline(photograph(drawn, px_per_mm, d), {px_per_mm}, "drawn.png");
  EXPECT_TRUE(is_simple(r.outline));
  EXPECT_TRUE(is_counterclockwise(r.outline));
  EXPECT_EQ(r.components, 1);
  EXPECT_LT(polygon_props(r.outline).centroid.norm(), 1e-9);
  // Both outlines are centred on their centroids: compared in place. The
  // edge is found to ~0.1 px; Douglas-Peucker (0.25 px) adds the rest.
  const EdgeError e = edge_error(r.outline, drawn, px_per_mm);
  EXPECT_LT(e.rms, 0.25) << "rms distance to the drawn edge [px]";
  EXPECT_LT(e.max, 1.0) << "largest distance to the drawn edge [px]";
  const ShapeDescriptors want = describe(drawn), got = describe(r.outline);
  std::printf("[import] %g px/mm, %s: edge rms %.3f px, max %.3f px; area %+.3f%%, sphericity %+.3f%%, "
              "aspect ratio %+.3f%%, roundness %+.2f%%; %zu vertices\n",
              px_per_mm, d == Drawing::kAntiAliased ? "anti-aliased" : "hard-edged", e.rms, e.max,
              100 * (got.area / want.area - 1), 100 * (got.sphericity / want.sphericity - 1),
              100 * (got.aspect_ratio / want.aspect_ratio - 1), 100 * (got.roundness / want.roundness - 1),
              r.outline.size());
  expect_within(got.area, want.area, 0.01, "area");
  expect_within(got.sphericity, want.sphericity, 0.01, "sphericity");
  expect_within(got.aspect_ratio, want.aspect_ratio, 0.01, "aspect ratio");
  return got;
}

// 50 px/mm: d_eq 40 mm is 2000 px across. Every descriptor, roundness
// included, within 1% for both drawings. Roundness is the one that needs
// the resolution: the corner-circle radii follow the outline's curvature,
// and the import is 0.1-0.25 px off the drawn edge. Measured with
// describe()'s 16-phase roundness (anti-aliased / hard-edged, worst of the
// four shapes): 15 px/mm 2.5% / 7.2%, 20 px/mm 2.2% / 1.5%, 25 px/mm 0.97%
// / 0.16%, 30 px/mm 1.2% / 3.2%, 40 px/mm 0.68% / 1.1%, 50 px/mm 0.57% /
// 0.36% (docs/shapes.md). angular_3 sets the worst case: one of its rounded
// corners is barely a corner.
TEST(ShapeImport, DrawnOutlineRoundTripsInAreaAndDescriptors) {
  for (int k = 1; k <= 4; ++k) {
    SCOPED_TRACE("angular_" + std::to_string(k));
    const ShapeFile f = read_shape_file(SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_" + std::to_string(k) + ".toml");
    const double want = describe(f.outline).roundness;
    for (Drawing d : {Drawing::kAntiAliased, Drawing::kBinary}) {
      SCOPED_TRACE(d == Drawing::kAntiAliased ? "anti-aliased" : "hard-edged");
      expect_within(round_trip(f.outline, 50, d).roundness, want, 0.01, "roundness");
    }
  }
}

// At 25 px/mm (1000 px across) area, sphericity and aspect ratio within 1%
// (round_trip); roundness is not asserted here (see above).
TEST(ShapeImport, DrawnOutlineAtTwentyFivePixelsPerMillimetre) {
  for (int k = 1; k <= 4; ++k) {
    SCOPED_TRACE("angular_" + std::to_string(k));
    const ShapeFile f = read_shape_file(SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_" + std::to_string(k) + ".toml");
    round_trip(f.outline, 25, Drawing::kAntiAliased);
    round_trip(f.outline, 25, Drawing::kBinary);
  }
}

// At 10 px/mm (400 px across) the outline is still within a quarter pixel
// of the edge, and area, sphericity and aspect ratio within 1%.
TEST(ShapeImport, DrawnOutlineAtTenPixelsPerMillimetre) {
  for (int k = 1; k <= 4; ++k) {
    SCOPED_TRACE("angular_" + std::to_string(k));
    const ShapeFile f = read_shape_file(SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_" + std::to_string(k) + ".toml");
    round_trip(f.outline, 10, Drawing::kAntiAliased);
    round_trip(f.outline, 10, Drawing::kBinary);
  }
}

TEST(ShapeImport, InvertedAndThresholdedImagesGiveTheSameGrain) {
  const ShapeFile f = read_shape_file(SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_2.toml");
  const cv::Mat1b img = photograph(f.outline, 8, Drawing::kBinary);
  const double a = describe(import_outline(img, {8}, "a").outline).area;
  ImportOptions o{8};
  o.threshold = 128;
  EXPECT_NEAR(describe(import_outline(img, o, "b").outline).area, a, 1e-12);
  o.invert = true;
  o.threshold = -1;
  EXPECT_NEAR(describe(import_outline(255 - img, o, "c").outline).area, a, 1e-12);
}

// A one-pixel spur makes the traced contour run out and back along itself
// (not simple); the import must still hand back a simple polygon.
TEST(ShapeImport, OnePixelSpurIsRepaired) {
  cv::Mat1b img(300, 400, uchar(230));
  cv::circle(img, {150, 150}, 100, cv::Scalar(30), cv::FILLED, cv::LINE_8);
  cv::line(img, {250, 150}, {330, 120}, cv::Scalar(30), 1, cv::LINE_8);
  const ImportResult r = import_outline(img, {10}, "spur.png");
  EXPECT_TRUE(is_simple(r.outline));
  const double disc = M_PI * 100.0 * 100.0 * 1e-8;  // [m^2] at 10 px/mm
  EXPECT_NEAR(describe(r.outline).area, disc, 0.01 * disc);
  // Unsmoothed and unsimplified, the raw trace retraces the spur: repaired.
  ImportOptions raw{10};
  raw.smooth = 0, raw.simplify = 0;
  const ImportResult q = import_outline(img, raw, "spur.png");
  EXPECT_GT(q.repairs, 0);
  EXPECT_TRUE(is_simple(q.outline));
  EXPECT_NEAR(describe(q.outline).area, disc, 0.01 * disc);
}

TEST(ShapeImport, BadImagesAreInputErrors) {
  EXPECT_THROW(import_outline(cv::Mat1b(), {10}, "empty.png"), InputError);
  EXPECT_THROW(import_outline(cv::Mat1b(50, 50, uchar(200)), {10}, "blank.png"), InputError);
  cv::Mat1b cut(100, 100, uchar(230));
  cv::rectangle(cut, cv::Rect(0, 20, 40, 40), cv::Scalar(20), cv::FILLED);  // touches the left border
  EXPECT_THROW(import_outline(cut, {10}, "cut.png"), InputError);
  EXPECT_THROW(import_outline(cut, {0}, "cut.png"), InputError);
}

}  // namespace
}  // namespace sg::geom
