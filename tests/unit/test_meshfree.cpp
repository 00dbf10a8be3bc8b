// meshfree/ groundwork (issue 3): node clouds, integration cells, MLS shape
// functions and their consistency conditions.
#include "geometry/contour.hpp"
#include "geometry/polygon.hpp"
#include "meshfree/integration_cells.hpp"
#include "meshfree/mls.hpp"
#include "meshfree/node_cloud.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <stdexcept>

namespace sg::mf {
namespace {

constexpr double kR = 0.02;   // [m] disc radius
constexpr double kH = 0.002;  // [m] nodal spacing

// L-shape 0.03 x 0.03 with a 0.015 x 0.015 notch (non-convex), clockwise on
// purpose: the cloud must come back counter-clockwise.
geom::Contour l_shape() {
  return {{0, 0}, {0, 0.03}, {0.015, 0.03}, {0.015, 0.015}, {0.03, 0.015}, {0.03, 0}};
}

geom::Contour ring_of(const NodeCloud& c) { return {c.x.begin(), c.x.begin() + c.boundary_count}; }

double min_pair_distance(const NodeCloud& c) {
  return *std::min_element(c.spacing.begin(), c.spacing.end());
}

double max_ring_gap(const NodeCloud& c) {
  double gap = 0;
  for (int i = 0; i < c.boundary_count; ++i)
    gap = std::max(gap, (c.x[(i + 1) % c.boundary_count] - c.x[i]).norm());
  return gap;
}

double expected_count(double area, const NodeCloud& c, double h) {
  return area / (h * h * std::sqrt(3.0) / 2) + c.boundary_count;
}

TEST(NodeCloud, DiscInsideWithRingSpacingAndDensity) {
  const NodeCloud c = make_disc_cloud(kR, kH);
  ASSERT_EQ(c.spacing.size(), c.x.size());
  for (const geom::Vec2& p : c.x) EXPECT_LE(p.norm(), kR * (1 + 1e-12));
  for (int i = 0; i < c.boundary_count; ++i) EXPECT_NEAR(c.x[i].norm(), kR, 1e-12 * kR);
  EXPECT_LE(max_ring_gap(c), kH);
  EXPECT_GE(min_pair_distance(c), 0.4 * kH);
  EXPECT_TRUE(geom::is_counterclockwise(ring_of(c)));
  const double want = expected_count(std::numbers::pi * kR * kR, c, kH);
  EXPECT_NEAR(static_cast<double>(c.x.size()), want, 0.15 * want);
}

TEST(NodeCloud, NonConvexLShape) {
  const geom::Contour L = l_shape();
  const NodeCloud c = make_node_cloud(L, kH);
  const geom::Contour ring = ring_of(c);
  EXPECT_TRUE(geom::is_counterclockwise(ring));
  EXPECT_LE(max_ring_gap(c), kH * (1 + 1e-12));
  EXPECT_GE(min_pair_distance(c), 0.4 * kH);
  for (std::size_t i = c.boundary_count; i < c.x.size(); ++i) {
    EXPECT_TRUE(geom::contains(L, c.x[i]));
    EXPECT_GE(geom::boundary_distance(L, c.x[i]), 0.5 * kH * (1 - 1e-12));
  }
  for (int i = 0; i < c.boundary_count; ++i) EXPECT_LT(geom::boundary_distance(L, c.x[i]), 1e-15);
  // The interior lattice fills the contour less a band 0.5 h wide; with it
  // the estimate is close (the plain area/cell + ring estimate is -15% here,
  // since the L's perimeter is large for its area).
  const double band = 0.5 * kH * geom::perimeter(L);  // [m^2]
  const double want = expected_count(geom::polygon_props(L).area - band, c, kH);
  EXPECT_NEAR(static_cast<double>(c.x.size()), want, 0.05 * want);
}

TEST(NodeCloud, NearestDistancesMatchBruteForce) {
  const NodeCloud c = make_node_cloud(l_shape(), kH);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < c.x.size(); ++j)
      if (j != i) best = std::min(best, (c.x[j] - c.x[i]).norm());
    EXPECT_EQ(c.spacing[i], best) << "node " << i;
  }
}

TEST(NodeCloud, RejectsBadInput) {
  EXPECT_THROW(make_node_cloud(l_shape(), 0.0), std::invalid_argument);
  EXPECT_THROW(make_node_cloud(l_shape(), -kH), std::invalid_argument);
  EXPECT_THROW(make_node_cloud(l_shape(), std::nan("")), std::invalid_argument);
  EXPECT_THROW(make_node_cloud({{0, 0}, {1, 0}}, kH), std::invalid_argument);
  const geom::Contour bowtie{{0, 0}, {0.01, 0.01}, {0.01, 0}, {0, 0.01}};
  EXPECT_THROW(make_node_cloud(bowtie, kH), std::invalid_argument);
  EXPECT_THROW(make_node_cloud(l_shape(), 1e-9), std::invalid_argument);  // ~1e9 nodes
  EXPECT_THROW(make_disc_cloud(-kR, kH), std::invalid_argument);
}

double relative_area_error(const NodeCloud& c, const Cells& cells) {
  double sum = 0;
  for (const QuadraturePoint& q : cells.qp) sum += q.w;
  const double area = geom::polygon_props(ring_of(c)).area;
  return std::abs(sum - area) / area;
}

void expect_positive_triangles(const NodeCloud& c, const Cells& cells) {
  for (const auto& t : cells.tri) {
    const geom::Vec2 u = c.x[t[1]] - c.x[t[0]], v = c.x[t[2]] - c.x[t[0]];
    EXPECT_GT(u.x() * v.y() - u.y() * v.x(), 0);
  }
}

TEST(Cells, WeightsSumToDiscAndLShapeArea) {
  for (const NodeCloud& c : {make_disc_cloud(kR, kH), make_node_cloud(l_shape(), kH)}) {
    for (int order : {1, 2}) {
      const Cells cells = make_cells(c, order);
      ASSERT_FALSE(cells.tri.empty());
      EXPECT_EQ(cells.qp.size(), cells.tri.size() * (order == 1 ? 1 : 3));
      EXPECT_LT(relative_area_error(c, cells), 1e-12) << "order " << order;
      expect_positive_triangles(c, cells);
    }
  }
}

TEST(Cells, EveryNodeIsACellVertex) {
  const NodeCloud c = make_node_cloud(l_shape(), kH);
  std::vector<bool> used(c.x.size(), false);
  for (const auto& t : make_cells(c, 1).tri)
    for (int i : t) used[i] = true;
  EXPECT_EQ(std::count(used.begin(), used.end(), true), static_cast<long>(c.x.size()));
}

TEST(Cells, OrderTwoIntegratesQuadraticsExactly) {
  NodeCloud tri;
  tri.x = {{0.013, -0.002}, {0.031, 0.007}, {0.004, 0.025}};
  tri.boundary_count = 3;
  tri.spacing = nearest_distances(tri.x);
  const Cells cells = make_cells(tri, 2);
  ASSERT_EQ(cells.tri.size(), 1u);
  const auto& x = tri.x;
  const double area = geom::polygon_props(x).area;
  // int x^2 dA over a triangle = A/6 (x1^2 + x2^2 + x3^2 + x1 x2 + x2 x3 + x3 x1)
  double exact = 0;
  for (int i = 0; i < 3; ++i) exact += x[i].x() * x[i].x() + x[i].x() * x[(i + 1) % 3].x();
  exact *= area / 6;
  double got = 0;
  for (const QuadraturePoint& q : cells.qp) got += q.w * q.x.x() * q.x.x();
  EXPECT_NEAR(got, exact, 1e-13 * exact);
}

TEST(Cells, RejectsBadInput) {
  const NodeCloud c = make_disc_cloud(kR, kH);
  EXPECT_THROW(make_cells(c, 3), std::invalid_argument);
  NodeCloud dup = c;
  dup.x.push_back(dup.x.back());
  dup.spacing.push_back(0);
  EXPECT_THROW(make_cells(dup, 1), std::invalid_argument);
}

// Largest consistency residuals over the sampled points.
struct Residuals {
  double unity = 0, linear = 0, grad_sum = 0, grad_identity = 0, fd = 0;
};

geom::Vec2 random_point_in_disc(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double rho = r * std::sqrt(u(rng)), t = 2 * std::numbers::pi * u(rng);
  return {rho * std::cos(t), rho * std::sin(t)};
}

double phi_of(const ShapeValues& sv, int node) {
  const auto it = std::find(sv.nodes.begin(), sv.nodes.end(), node);
  return it == sv.nodes.end() ? 0.0 : sv.phi[it - sv.nodes.begin()];
}

// Largest |dphi - central difference| over nodes, relative to the largest |dphi|.
double fd_error(const Mls& mls, const geom::Vec2& x, const ShapeValues& sv) {
  const double d = 1e-6 * kH;  // [m] step: truncation ~ d^2 phi''', round-off ~ eps / d
  double err = 0, scale = 0;
  for (int k = 0; k < 2; ++k) {
    const geom::Vec2 e = d * geom::Vec2::Unit(k);
    const ShapeValues plus = mls.evaluate(x + e), minus = mls.evaluate(x - e);
    for (std::size_t a = 0; a < sv.nodes.size(); ++a) {
      const double fd = (phi_of(plus, sv.nodes[a]) - phi_of(minus, sv.nodes[a])) / (2 * d);
      err = std::max(err, std::abs(fd - sv.dphi[a](k)));
      scale = std::max(scale, std::abs(sv.dphi[a](k)));
    }
  }
  return err / scale;
}

void accumulate(const NodeCloud& c, const geom::Vec2& x, const ShapeValues& sv, Residuals& res) {
  double unity = 0;
  geom::Vec2 lin = geom::Vec2::Zero(), gsum = geom::Vec2::Zero();
  Eigen::Matrix2d gid = Eigen::Matrix2d::Zero();
  for (std::size_t a = 0; a < sv.nodes.size(); ++a) {
    const geom::Vec2& xi = c.x[sv.nodes[a]];
    unity += sv.phi[a];
    lin += sv.phi[a] * xi;
    gsum += sv.dphi[a];
    gid += sv.dphi[a] * xi.transpose();  // (d/dx_j) sum phi_I x_I,i -> transposed identity
  }
  res.unity = std::max(res.unity, std::abs(unity - 1));
  res.linear = std::max(res.linear, (lin - x).norm() / kR);
  res.grad_sum = std::max(res.grad_sum, gsum.norm() * kH);  // dphi ~ 1/h
  res.grad_identity = std::max(res.grad_identity, (gid - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff());
}

TEST(Mls, ConsistencyAtRandomPointsInDisc) {
  const NodeCloud c = make_disc_cloud(kR, kH);
  const Mls mls(c);
  std::mt19937_64 rng(20261212);
  Residuals res;
  for (int n = 0; n < 200; ++n) {
    const geom::Vec2 x = random_point_in_disc(rng, kR);
    const ShapeValues sv = mls.evaluate(x);
    ASSERT_GE(sv.nodes.size(), 4u);
    accumulate(c, x, sv, res);
    res.fd = std::max(res.fd, fd_error(mls, x, sv));
  }
  EXPECT_LT(res.unity, 1e-12);
  EXPECT_LT(res.linear, 1e-12);
  EXPECT_LT(res.grad_sum, 1e-10);
  EXPECT_LT(res.grad_identity, 1e-10);
  EXPECT_LT(res.fd, 1e-6);
  std::printf("[ measured ] unity %.2e linear %.2e grad_sum*h %.2e grad_identity %.2e fd %.2e\n", res.unity,
              res.linear, res.grad_sum, res.grad_identity, res.fd);
}

TEST(Mls, ConsistencyInLShapeAndAtNodes) {
  const NodeCloud c = make_node_cloud(l_shape(), kH);
  const Mls mls(c);
  Residuals res;
  for (const geom::Vec2& x : c.x) accumulate(c, x, mls.evaluate(x), res);
  EXPECT_LT(res.unity, 1e-12);
  EXPECT_LT(res.linear, 1e-12);
  EXPECT_LT(res.grad_sum, 1e-10);
  EXPECT_LT(res.grad_identity, 1e-10);
}

TEST(Mls, NotInterpolating) {
  const NodeCloud c = make_disc_cloud(kR, kH);
  const ShapeValues sv = Mls(c).evaluate(c.x[c.boundary_count]);  // an interior node
  EXPECT_LT(phi_of(sv, c.boundary_count), 1 - 1e-3);  // phi_I(x_I) != 1
}

TEST(Mls, SupportRadiusFromSpacing) {
  const NodeCloud c = make_disc_cloud(kR, kH);
  const Mls mls(c, {.support_factor = 3.0});
  for (int i : {0, c.boundary_count, static_cast<int>(c.x.size()) - 1})
    EXPECT_DOUBLE_EQ(mls.support_radius(i), 3.0 * c.spacing[i]);
}

void expect_support_error(const Mls& mls, const geom::Vec2& x, const char* fragment) {
  try {
    mls.evaluate(x);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("support"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    EXPECT_NE(msg.find("MLS at ("), std::string::npos) << msg;
  }
}

TEST(Mls, TooFewNodesInSupportThrows) {
  NodeCloud line;
  line.x = {{0, 0}, {kH, 0}, {2 * kH, 0}};
  line.spacing = nearest_distances(line.x);
  expect_support_error(Mls(line), {kH, 0}, "only 3 nodes in support, need >= 4");
  const NodeCloud disc = make_disc_cloud(kR, kH);
  expect_support_error(Mls(disc, {.support_factor = 0.3}), {0.5 * kH, 0.25 * kH}, "increase support_factor");
  expect_support_error(Mls(disc), {10 * kR, 0}, "only 0 nodes");  // far outside the body
}

TEST(Mls, CollinearNeighboursThrow) {
  NodeCloud line;
  line.x = {{0, 0}, {kH, 0}, {2 * kH, 0}, {3 * kH, 0}};
  line.spacing = nearest_distances(line.x);
  expect_support_error(Mls(line, {.min_neighbours = 3}), {1.5 * kH, 0}, "ill-conditioned");
}

TEST(Mls, RejectsBadSettings) {
  const NodeCloud c = make_disc_cloud(kR, kH);
  EXPECT_THROW(Mls(c, {.support_factor = 0}), std::invalid_argument);
  EXPECT_THROW(Mls(c, {.min_neighbours = 2}), std::invalid_argument);
  EXPECT_THROW(Mls(NodeCloud{}), std::invalid_argument);
}

}  // namespace
}  // namespace sg::mf
