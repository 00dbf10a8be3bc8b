// Contact geometry: signed depth against a non-convex outline, and the broad
// phase against brute force.
#include "contact/broad_phase.hpp"
#include "contact/shape_query.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sg {
namespace {
using geom::Vec2;

// L-shaped outline, counter-clockwise, with a re-entrant corner at (1, 1).
const geom::Contour L{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

TEST(ShapeQuery, SignedDepthOfNonConvexOutline) {
  const ShapeQuery q(L, 0.5, 0.0);
  ShapeHit h;
  ASSERT_TRUE(q.signed_depth({1.5, 0.9}, h));  // inside, 0.1 below the top face of the foot
  EXPECT_NEAR(h.depth, 0.1, 1e-14);
  EXPECT_NEAR(h.normal.y(), 1.0, 1e-14);
  ASSERT_TRUE(q.signed_depth({1.5, 1.2}, h));  // in the notch: outside by 0.2
  EXPECT_NEAR(h.depth, -0.2, 1e-14);
  ASSERT_TRUE(q.signed_depth({1.2, 1.2}, h));  // notch, nearest feature the concave vertex
  EXPECT_NEAR(h.depth, -0.2, 1e-14);
  ASSERT_TRUE(q.signed_depth({0.9, 0.95}, h));  // inside near the concave vertex
  EXPECT_NEAR(h.depth, std::hypot(0.1, 0.05), 1e-14);
  EXPECT_FALSE(q.signed_depth({3.0, 3.0}, h));  // beyond the reach
  EXPECT_FALSE(q.inside({1.5, 1.5}, h));
}

TEST(ShapeQuery, SmoothDepthIsContinuousAcrossMedialAxisAndOutline) {
  const double eps = 0.01;
  const ShapeQuery q(L, 0.5, eps);
  ShapeHit a, b;
  // Across the bisector of the convex corner (2, 0), perpendicular to it
  // (where the nearest face switches): no jump in depth or direction.
  ASSERT_TRUE(q.signed_depth({1.9 - 1e-7, 0.1 - 1e-7}, a));
  ASSERT_TRUE(q.signed_depth({1.9 + 1e-7, 0.1 + 1e-7}, b));
  EXPECT_NEAR(a.depth, b.depth, 1e-8);
  // The blended normal turns at a rate ~ 1/eps (here ~2e-5 over the 3e-7
  // step); the plain minimum would jump by |(1,0) - (0,1)| = 1.41.
  EXPECT_NEAR((a.normal - b.normal).norm(), 0, 1e-3);
  EXPECT_LT(a.depth, 0.1);  // smooth minimum is below the plain one there
  EXPECT_GT(a.depth, 0.1 - eps * std::log(2.0) - 1e-12);
  // Across the outline next to a corner: depth goes through zero continuously.
  ASSERT_TRUE(q.signed_depth({2.0 - 1e-9, 0.005}, a));
  ASSERT_TRUE(q.signed_depth({2.0 + 1e-9, 0.005}, b));
  EXPECT_NEAR(a.depth, 0, 1e-8);
  EXPECT_NEAR(b.depth, 0, 1e-8);
  EXPECT_GT(a.depth, 0);
  EXPECT_LT(b.depth, 0);
  // Far from corners the smooth depth is the plain distance, to within
  // eps exp(-(d_2 - d_1)/eps) = 0.01 exp(-20) here.
  ASSERT_TRUE(q.signed_depth({0.5, 0.3}, a));
  EXPECT_NEAR(a.depth, 0.3, 0.01 * std::exp(-20.0) * 1.01);
}

TEST(ShapeQuery, BlendNeverMovesAPointToTheOtherSide) {
  // A corner rounded by many short edges: near it several edges are within
  // eps, where the blended depth formula dips below zero.
  geom::Contour c{{0, 0}, {0.998, 0}};
  for (int k = 1; k < 8; ++k) {
    const double t = -3.14159265358979 / 2 + k * (3.14159265358979 / 2) / 8;
    c.emplace_back(0.998 + 0.002 * std::cos(t), 0.002 + 0.002 * std::sin(t));
  }
  c.emplace_back(1.0, 0.002);
  c.emplace_back(1.0, 1.0);
  c.emplace_back(0.0, 1.0);
  const ShapeQuery q(c, 0.1, 0.01);
  std::mt19937_64 rng(5);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec2 p(0.98 + 0.04 * u(), -0.02 + 0.04 * u());
    ShapeHit h;
    const bool in = geom::contains(c, p);
    if (q.signed_depth(p, h)) {
      if (in) EXPECT_GE(h.depth, 0) << p.transpose();
      else EXPECT_LE(h.depth, 0) << p.transpose();
      ++checked;
    }
    if (!in) EXPECT_FALSE(q.inside(p, h)) << p.transpose();
  }
  EXPECT_GT(checked, 10000);
}

TEST(ShapeQuery, DepthGradientMatchesFiniteDifferences) {
  const ShapeQuery q(L, 0.5, 0.02);
  std::mt19937_64 rng(3);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int k = 0; k < 200; ++k) {
    const Vec2 p(0.8 + 0.4 * u(), 0.8 + 0.4 * u());  // around the concave corner
    ShapeHit h, hx, hy;
    if (!q.signed_depth(p, h)) continue;
    const double e = 1e-7;
    ASSERT_TRUE(q.signed_depth(p + Vec2(e, 0), hx));
    ASSERT_TRUE(q.signed_depth(p + Vec2(0, e), hy));
    const Vec2 fd((hx.depth - h.depth) / e, (hy.depth - h.depth) / e);
    // -grad(depth) = grad * normal
    EXPECT_NEAR((fd + h.grad * h.normal).norm(), 0, 1e-5) << p.transpose();
  }
}

TEST(BroadPhase, FindsExactlyTheOverlappingPairs) {
  std::mt19937_64 rng(11);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Aabb> boxes;
  for (int i = 0; i < 500; ++i) {
    const Vec2 c(10 * u(), 10 * u());
    const Vec2 h(0.05 + 0.2 * u(), 0.05 + 0.2 * u());
    boxes.push_back({c - h, c + h});
  }
  const std::vector<Aabb> walls{{{0, -0.01}, {10, 0.01}}};
  const double margin = 0.05;
  const std::vector<CandidatePair> got = find_candidates(boxes, walls, margin);
  std::vector<CandidatePair> want;
  for (int i = 0; i < 500; ++i)
    for (int j = i + 1; j < 500; ++j)
      if (boxes[i].inflated(margin).overlaps(boxes[j].inflated(margin))) want.push_back({i, j});
  for (int i = 0; i < 500; ++i)
    if (boxes[i].inflated(margin).overlaps(walls[0].inflated(margin))) want.push_back({i, -1});
  std::vector<CandidatePair> g = got, w = want;
  std::sort(g.begin(), g.end());
  std::sort(w.begin(), w.end());
  EXPECT_EQ(g, w);
  EXPECT_GT(w.size(), 100u);
}

}  // namespace
}  // namespace sg
