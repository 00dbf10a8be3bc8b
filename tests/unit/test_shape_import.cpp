// shapes import: a known outline drawn into an image comes back within 1% in
// area, sphericity and aspect ratio, 2% in roundness; bad images are input errors.
#include "geometry/shape_import.hpp"

#include "geometry/descriptors.hpp"
#include "geometry/input_error.hpp"
#include "geometry/shape_io.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace sg::geom {
namespace {

// The outline filled dark on a light background at px_per_mm, with a margin.
cv::Mat1b photograph(const Contour& c, double px_per_mm, int margin = 40) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Vec2& v : c) {
    x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
  }
  const double s = px_per_mm * 1e3;  // px per m
  cv::Mat1b img(static_cast<int>((y1 - y0) * s) + 2 * margin, static_cast<int>((x1 - x0) * s) + 2 * margin,
                uchar(230));
  std::vector<cv::Point> p;
  const int sh = 8;  // sub-pixel vertices: the drawing is the polygon, not a rounded copy
  for (const Vec2& v : c)
    p.emplace_back(cvRound(((v.x() - x0) * s + margin) * (1 << sh)), cvRound(((y1 - v.y()) * s + margin) * (1 << sh)));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{p}, cv::Scalar(40), cv::LINE_8, sh);
  return img;
}

void expect_within(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

TEST(ShapeImport, DrawnOutlineRoundTripsInAreaAndDescriptors) {
  for (int k = 1; k <= 4; ++k) {
    SCOPED_TRACE("angular_" + std::to_string(k));
    const ShapeFile f = read_shape_file(SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_" + std::to_string(k) + ".toml");
    const ShapeDescriptors want = describe(f.outline);
    const double px_per_mm = 25;  // d_eq 40 mm: 1000 px across
    const ImportResult r = import_outline(photograph(f.outline, px_per_mm), {px_per_mm}, "drawn.png");
    ASSERT_TRUE(is_simple(r.outline));
    EXPECT_TRUE(is_counterclockwise(r.outline));
    EXPECT_EQ(r.components, 1);
    const ShapeDescriptors got = describe(r.outline);
    expect_within(got.area, want.area, 0.01, "area");
    // Roundness within 2%, not 1%: the corner-circle method classifies
    // samples against 1.05 R_ins, and the smoothed pixel outline moves a few
    // samples across that line (measured: 1.6% worst of the four at 25 px/mm,
    // 0.7-17% at 10 px/mm without smoothing).
    expect_within(got.roundness, want.roundness, 0.02, "roundness");
    expect_within(got.sphericity, want.sphericity, 0.01, "sphericity");
    expect_within(got.aspect_ratio, want.aspect_ratio, 0.01, "aspect ratio");
    const PolygonProps p = polygon_props(r.outline);
    EXPECT_LT(p.centroid.norm(), 1e-9);
  }
}

TEST(ShapeImport, InvertedAndThresholdedImagesGiveTheSameGrain) {
  const ShapeFile f = read_shape_file(SOFTGRAIN_SOURCE_DIR "/data/shapes/angular_2.toml");
  const cv::Mat1b img = photograph(f.outline, 8);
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
