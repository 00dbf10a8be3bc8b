// Shape descriptors against closed-form values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/descriptors.hpp"

namespace {
using sg::geom::Contour;
using sg::geom::Vec2;
constexpr double kPi = std::numbers::pi;

Contour square(double a) { return {{0, 0}, {a, 0}, {a, a}, {0, a}}; }

Contour ellipse(double a, double b, int n) {
  Contour c;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * (i + 0.5) / n;  // edges parallel to the axes at the poles
    c.emplace_back(a * std::cos(t), b * std::sin(t));
  }
  return c;
}

// Square of side a centred at the origin with corner fillets of radius rho,
// m straight segments per quarter arc (vertices on the arc).
Contour filleted_square(double a, double rho, int m) {
  const double h = a / 2 - rho;
  const Vec2 centres[4] = {{h, h}, {-h, h}, {-h, -h}, {h, -h}};
  Contour c;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j <= m; ++j) {
      const double t = kPi / 2 * (k + static_cast<double>(j) / m);
      c.push_back(centres[k] + rho * Vec2(std::cos(t), std::sin(t)));
    }
  return c;
}
}  // namespace

TEST(Descriptors, SquareHasCircleRatioOneOverRootTwoAndSharpCorners) {
  const double a = 0.02;  // [m]
  const auto d = sg::geom::describe(square(a));
  EXPECT_NEAR(d.inscribed_radius, a / 2, 1e-8 * a);
  EXPECT_NEAR(d.circumscribed_radius, a / std::sqrt(2.0), 1e-12 * a);
  EXPECT_NEAR(d.sphericity, 1 / std::sqrt(2.0), 1e-4);
  EXPECT_LT(d.roundness, 0.05);  // sharp corners: radius ~ resampling span
  EXPECT_EQ(d.corner_count, 4);
  EXPECT_NEAR(d.aspect_ratio, 1.0, 1e-12);
  EXPECT_NEAR(d.convexity, 1.0, 1e-12);
  EXPECT_NEAR(d.area, a * a, 1e-15);
  EXPECT_NEAR(d.perimeter, 4 * a, 1e-15);
  EXPECT_NEAR(d.equivalent_diameter, std::sqrt(4 * a * a / kPi), 1e-15);
}

TEST(Descriptors, CircleIsRoundAndSpherical) {
  const auto d = sg::geom::describe(ellipse(0.01, 0.01, 720));
  EXPECT_NEAR(d.roundness, 1.0, 0.03);
  EXPECT_NEAR(d.sphericity, 1.0, 1e-3);
  EXPECT_NEAR(d.aspect_ratio, 1.0, 1e-3);
  EXPECT_EQ(d.corner_count, 1);  // the whole outline is one corner
}

TEST(Descriptors, FilletedSquareRoundnessIsFilletOverInscribedRadius) {
  const double a = 0.02, rho = 0.2 * a;  // [m]
  const auto d = sg::geom::describe(filleted_square(a, rho, 90));
  EXPECT_NEAR(d.inscribed_radius, a / 2, 1e-8 * a);
  EXPECT_NEAR(d.roundness, rho / (a / 2), 0.05 * 0.4);  // 0.4 within 5%
  EXPECT_EQ(d.corner_count, 4);
  // Circumscribed circle through the far points of the four fillets.
  EXPECT_NEAR(d.circumscribed_radius, std::sqrt(2.0) * (a / 2 - rho) + rho, 1e-6 * a);
}

TEST(Descriptors, EllipseSphericityAndAspectRatioAreAxisRatio) {
  const auto d = sg::geom::describe(ellipse(2, 1, 2000));
  EXPECT_NEAR(d.inscribed_radius, 1.0, 1e-4);   // b (polygon chords cost ~1e-6)
  EXPECT_NEAR(d.circumscribed_radius, 2.0, 1e-4);
  EXPECT_NEAR(d.sphericity, 0.5, 1e-3);
  EXPECT_NEAR(d.aspect_ratio, 2.0, 1e-3);
  EXPECT_EQ(d.corner_count, 2);  // the two ends of the major axis
}

TEST(Descriptors, RectangleAspectRatioAndLShapeConvexity) {
  EXPECT_NEAR(sg::geom::describe({{0, 0}, {3, 0}, {3, 1}, {0, 1}}).aspect_ratio, 3.0, 1e-12);
  // L-shape: area 3, hull area 4 - 1/2 (one corner triangle cut off).
  const Contour l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_NEAR(sg::geom::describe(l).convexity, 3.0 / 3.5, 1e-12);
}

TEST(Descriptors, MinEnclosingCircleOfTriangles) {
  // Obtuse: the longest side is a diameter.
  const auto obtuse = sg::geom::min_enclosing_circle({{0, 0}, {4, 0}, {1, 1}});
  EXPECT_NEAR(obtuse.radius, 2.0, 1e-12);
  EXPECT_NEAR((obtuse.centre - Vec2(2, 0)).norm(), 0.0, 1e-12);
  // Equilateral, side 1: the circumcircle, radius 1/sqrt(3), at the centroid.
  const auto eq = sg::geom::min_enclosing_circle({{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}});
  EXPECT_NEAR(eq.radius, 1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR((eq.centre - Vec2(0.5, std::sqrt(3.0) / 6)).norm(), 0.0, 1e-12);
}

TEST(Descriptors, InscribedCircleOfLShape) {
  // L = [0,2]x[0,1] U [0,1]x[0,2]. The largest circle touches x = 0, y = 0
  // and the re-entrant vertex (1,1): centre (r, r) with sqrt(2)(1 - r) = r,
  // so r = sqrt(2)/(1 + sqrt(2)) = 2 - sqrt(2) (> 1/2, the bar half-width).
  const Contour l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const double r = 2 - std::sqrt(2.0);
  const auto c = sg::geom::max_inscribed_circle(l);
  EXPECT_NEAR(c.radius, r, 1e-5 * r);
  EXPECT_NEAR(c.centre.x(), r, 1e-5 * r);
  EXPECT_NEAR(c.centre.y(), r, 1e-5 * r);
}

TEST(Descriptors, InscribedCircleOfTriangleIsIncircle) {
  // 3-4-5 right triangle: inradius (3 + 4 - 5) / 2 = 1 at (1, 1).
  const auto c = sg::geom::max_inscribed_circle({{0, 0}, {4, 0}, {0, 3}});
  EXPECT_NEAR(c.radius, 1.0, 1e-6);
  EXPECT_NEAR((c.centre - Vec2(1, 1)).norm(), 0.0, 1e-5);
}

TEST(Descriptors, InvariantUnderRigidMotionScaleOrientationAndStartVertex) {
  const Contour irregular = {{0, 0}, {0.03, -0.004}, {0.041, 0.012}, {0.022, 0.018}, {0.016, 0.009}, {0.002, 0.015}};
  for (const Contour& base : {filleted_square(0.02, 0.004, 12), irregular}) {
    const auto d0 = sg::geom::describe(base);
    Contour moved = sg::geom::transformed(base, 0.7, Vec2(1.5, -2.0));
    for (Vec2& v : moved) v *= 3.0;
    std::rotate(moved.begin(), moved.begin() + 2, moved.end());  // another first vertex
    const Contour reversed(moved.rbegin(), moved.rend());        // clockwise
    for (const Contour& c : {moved, reversed}) {
      const auto d = sg::geom::describe(c);
      EXPECT_NEAR(d.roundness, d0.roundness, 1e-6);  // sampling starts at a geometric point
      EXPECT_EQ(d.corner_count, d0.corner_count);
      EXPECT_NEAR(d.sphericity, d0.sphericity, 1e-6);
      EXPECT_NEAR(d.aspect_ratio, d0.aspect_ratio, 1e-9);
      EXPECT_NEAR(d.convexity, d0.convexity, 1e-9);
      EXPECT_NEAR(d.area, 9 * d0.area, 1e-12 * d.area);
      EXPECT_NEAR(d.inscribed_radius, 3 * d0.inscribed_radius, 1e-6 * d.inscribed_radius);
    }
  }
}
