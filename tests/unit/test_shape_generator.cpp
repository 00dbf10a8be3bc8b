// Grain outline generator: reproducibility, validity, measured targets, and
// the shipped data/shapes files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "geometry/shape_generator.hpp"
#include "geometry/shape_io.hpp"

#ifndef SOFTGRAIN_SOURCE_DIR
#define SOFTGRAIN_SOURCE_DIR "/work/main"
#endif

namespace {
using sg::geom::GeneratedShape;
using sg::geom::ShapeTarget;

ShapeTarget target(std::uint64_t seed) {
  ShapeTarget t;
  t.seed = seed;
  return t;
}

void expect_valid_outline(const GeneratedShape& g, const ShapeTarget& t) {
  const auto& c = g.outline;
  EXPECT_TRUE(sg::geom::is_simple(c));
  EXPECT_TRUE(sg::geom::is_counterclockwise(c));
  EXPECT_GE(c.size(), 20u);
  EXPECT_LE(c.size(), 80u);  // contact nodes go on edges: keep it modest
  const auto p = sg::geom::polygon_props(c);
  EXPECT_LT(p.centroid.norm(), 1e-12);  // [m]
  const double d_eq = std::sqrt(4 * p.area / std::numbers::pi);
  EXPECT_NEAR(d_eq, t.equivalent_diameter, 1e-12 * t.equivalent_diameter);
}
}  // namespace

TEST(ShapeGenerator, SameSeedGivesIdenticalVerticesBitForBit) {
  const auto a = sg::geom::generate_shape(target(7));
  const auto b = sg::geom::generate_shape(target(7));
  ASSERT_EQ(a.outline.size(), b.outline.size());
  for (std::size_t i = 0; i < a.outline.size(); ++i) {
    EXPECT_EQ(a.outline[i].x(), b.outline[i].x());
    EXPECT_EQ(a.outline[i].y(), b.outline[i].y());
  }
  EXPECT_EQ(a.candidates_tried, b.candidates_tried);
  EXPECT_EQ(a.seed, 7u);
}

TEST(ShapeGenerator, DifferentSeedsGiveDifferentOutlines) {
  const auto a = sg::geom::generate_shape(target(1));
  const auto b = sg::geom::generate_shape(target(2));
  const bool same = a.outline.size() == b.outline.size() &&
                    std::equal(a.outline.begin(), a.outline.end(), b.outline.begin());
  EXPECT_FALSE(same);
}

TEST(ShapeGenerator, MeasuredDescriptorsMeetTargetAndOutlineIsValid) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ShapeTarget t = target(seed);
    const auto g = sg::geom::generate_shape(t);
    expect_valid_outline(g, t);
    // The reported descriptors are the measured ones, not the generator's
    // parameters: re-measuring gives the same numbers.
    const auto d = sg::geom::describe(g.outline);
    EXPECT_DOUBLE_EQ(d.roundness, g.measured.roundness);
    EXPECT_DOUBLE_EQ(d.sphericity, g.measured.sphericity);
    EXPECT_LT(std::abs(d.roundness - t.roundness), t.tolerance);
    EXPECT_LT(std::abs(d.sphericity - t.sphericity), t.tolerance);
    EXPECT_GE(g.candidates_tried, 1);
  }
}

TEST(ShapeGenerator, OtherTargetsAndConvexOption) {
  ShapeTarget t = target(3);
  t.roundness = 0.5;
  t.sphericity = 0.7;
  t.equivalent_diameter = 0.01;  // [m]
  const auto g = sg::geom::generate_shape(t);
  expect_valid_outline(g, t);
  EXPECT_LT(std::abs(g.measured.roundness - 0.5), t.tolerance);
  EXPECT_LT(std::abs(g.measured.sphericity - 0.7), t.tolerance);

  ShapeTarget convex = target(4);
  convex.allow_concave = false;
  const auto h = sg::geom::generate_shape(convex);
  expect_valid_outline(h, convex);
  EXPECT_NEAR(h.measured.convexity, 1.0, 1e-9);
}

TEST(ShapeGenerator, ImpossibleTargetThrowsAndBadTargetIsRejected) {
  ShapeTarget t = target(1);
  t.roundness = 0.95;   // near-circular corners ...
  t.sphericity = 0.25;  // ... on a needle
  t.tolerance = 0.005;
  t.max_candidates = 30;
  EXPECT_THROW(sg::geom::generate_shape(t), std::runtime_error);
  ShapeTarget bad = target(1);
  bad.equivalent_diameter = -1;
  EXPECT_THROW(sg::geom::generate_shape(bad), std::invalid_argument);
}

TEST(ShapeGenerator, ShippedAngularShapesHaveTargetMorphology) {
  int non_convex = 0;
  for (int i = 1; i <= 4; ++i) {
    const std::string path = std::string(SOFTGRAIN_SOURCE_DIR) + "/data/shapes/angular_" + std::to_string(i) + ".toml";
    SCOPED_TRACE(path);
    const auto s = sg::geom::read_shape_file(path);  // recomputes the descriptors
    EXPECT_NEAR(s.descriptors.equivalent_diameter, 0.04, 1e-9);  // [m]
    EXPECT_NE(s.seed, 0u);
    if (s.descriptors.convexity < 0.97) ++non_convex;
    // The files were made by generate_shape for their recorded seed (target
    // 0.30/0.55, tolerance 0.01) when roundness was one sampling's value; it
    // is now the mean over 16 sampling phases (descriptors.cpp, step 7), and
    // the generator's feedback on the measured roundness takes another path
    // for the same seed. The vertices are kept as data (every packing stands
    // on them); they still meet the generator's tolerance of 0.01.
    EXPECT_NEAR(s.descriptors.roundness, 0.30, 0.01);
    EXPECT_NEAR(s.descriptors.sphericity, 0.55, 0.01);
  }
  EXPECT_GE(non_convex, 2);
}
