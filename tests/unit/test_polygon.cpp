// Polygon mass properties against closed forms (issue 2 acceptance: 1e-12).
#include "geometry/contour.hpp"
#include "geometry/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sg::geom {
namespace {

void expect_rel(double got, double want, double tol = 1e-12) {
  EXPECT_NEAR(got, want, tol * std::max(1.0, std::abs(want))) << "want " << want;
}

TEST(PolygonProps, SquareOffOrigin) {
  const double a = 0.04;
  const Vec2 o(3.0, -2.0);  // far from the origin: sums must stay well conditioned
  Contour sq{o + Vec2(0, 0), o + Vec2(a, 0), o + Vec2(a, a), o + Vec2(0, a)};
  const PolygonProps p = polygon_props(sq);
  EXPECT_NEAR(p.area, a * a, 1e-12 * a * a);
  EXPECT_NEAR(p.centroid.x(), o.x() + a / 2, 1e-12);
  EXPECT_NEAR(p.centroid.y(), o.y() + a / 2, 1e-12);
  const double I = a * a * a * a / 12;
  EXPECT_NEAR(p.Ixx, I, 1e-12 * I);
  EXPECT_NEAR(p.Iyy, I, 1e-12 * I);
  EXPECT_NEAR(p.Ixy, 0, 1e-12 * I);
  EXPECT_TRUE(is_simple(sq));
  EXPECT_TRUE(is_counterclockwise(sq));
}

TEST(PolygonProps, RegularHexagon) {
  const double s = 0.02;  // side = circumradius
  Contour h;
  for (int k = 0; k < 6; ++k) h.emplace_back(s * std::cos(k * std::numbers::pi / 3), s * std::sin(k * std::numbers::pi / 3));
  const PolygonProps p = polygon_props(h);
  const double area = 1.5 * std::sqrt(3.0) * s * s;
  const double J = 5 * std::sqrt(3.0) / 8 * s * s * s * s;  // polar moment about the centre
  EXPECT_NEAR(p.area, area, 1e-12 * area);
  EXPECT_NEAR(p.centroid.norm(), 0, 1e-12 * s);
  EXPECT_NEAR(p.polar(), J, 1e-12 * J);
  EXPECT_NEAR(p.Ixx, J / 2, 1e-12 * J);
  EXPECT_NEAR(p.Ixy, 0, 1e-12 * J);
}

TEST(PolygonProps, LShapeClockwiseGivesSameMagnitudes) {
  // L of two unit squares side by side plus one on top of the left one.
  Contour l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const PolygonProps p = polygon_props(l);
  expect_rel(p.area, 3.0);
  expect_rel(p.centroid.x(), 5.0 / 6);
  expect_rel(p.centroid.y(), 5.0 / 6);
  // About the origin: Ixx0 = int y^2 = (2*1/3) + (1*(8-1)/3) = 2/3 + 7/3 = 3.
  const double ixx = 3.0 - 3.0 * (5.0 / 6) * (5.0 / 6);
  // int xy dA about the origin: [0,2]x[0,1] -> 1, [0,1]x[1,2] -> 0.75.
  const double ixy = 1.75 - 3.0 * (5.0 / 6) * (5.0 / 6);
  expect_rel(p.Ixx, ixx);
  expect_rel(p.Iyy, ixx);
  expect_rel(p.Ixy, ixy);
  Contour cw(l.rbegin(), l.rend());
  const PolygonProps q = polygon_props(cw);
  expect_rel(q.area, p.area);
  expect_rel(q.Ixx, p.Ixx);
  expect_rel(q.Ixy, p.Ixy);
  EXPECT_FALSE(is_counterclockwise(cw));
  EXPECT_TRUE(contains(l, {0.5, 1.5}));
  EXPECT_FALSE(contains(l, {1.5, 1.5}));  // the notch
}

TEST(Polygon, SelfIntersectingIsNotSimple) {
  Contour bow{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_FALSE(is_simple(bow));
}

TEST(Polygon, ClippedAreaOfNonConvexShape) {
  Contour l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  expect_rel(clipped_area(l, {0, 0}, {2, 2}), 3.0);
  expect_rel(clipped_area(l, {0.5, 0.5}, {1.5, 1.5}), 0.75);
  expect_rel(clipped_area(l, {1.2, 1.2}, {3, 3}), 0.0);
}

TEST(Contour, NodesKeepVerticesAndTributaryLengthsSumToPerimeter) {
  Contour l{{0, 0}, {0.02, 0}, {0.02, 0.01}, {0.01, 0.01}, {0.01, 0.02}, {0, 0.02}};
  const ContourNodes n = discretise(l, 0.003);
  double sum = 0;
  for (double t : n.tributary) sum += t;
  EXPECT_NEAR(sum, perimeter(l), 1e-15);
  for (std::size_t i = 0; i < n.nodes.size(); ++i)
    EXPECT_LE((n.nodes[(i + 1) % n.nodes.size()] - n.nodes[i]).norm(), 0.003 + 1e-15);
  int vertices_found = 0;
  for (const Vec2& v : l)
    for (const Vec2& p : n.nodes) vertices_found += (p - v).norm() < 1e-15;
  EXPECT_EQ(vertices_found, 6);
}

}  // namespace
}  // namespace sg::geom
