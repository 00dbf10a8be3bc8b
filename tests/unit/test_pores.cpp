// Pore pixelization against analytic lattices (issue 5 acceptance): the
// largest inscribed radius of every interior pore of a square lattice of
// equal touching discs, (sqrt(2) - 1) R, within 2% at 100 px per diameter;
// of a hexagonal lattice, (2 / sqrt(3) - 1) R, within 2% at the recommended
// resolution; the mask porosity within 0.5% of the exact value. The lattices
// sit at non-integer pixel pitches and several sub-pixel offsets, so pore
// centres fall everywhere between pixel centres.
#include "geometry/chambers.hpp"
#include "geometry/pore_report.hpp"
#include "geometry/pore_roi.hpp"
#include "geometry/pores.hpp"
#include "geometry/psd.hpp"
#include "geometry/raster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace sg::geom {
namespace {

// Exact area of a disc inside the rectangle [x0, x1] x [y0, y1]: the overlap
// length in y is piecewise 0, const, cy +- h(x) - const or 2 h(x) between the
// x where h(x) = sqrt(R^2 - (x - cx)^2) meets the rectangle's edges, and
// int h dx has a closed form.
double disc_in_rect(const Disk& d, double x0, double y0, double x1, double y1) {
  const double R = d.radius, cx = d.centre.x(), cy = d.centre.y();
  auto h = [&](double x) { return std::sqrt(std::max(0.0, R * R - (x - cx) * (x - cx))); };
  auto H = [&](double x) {  // int h dx
    const double u = std::clamp(x - cx, -R, R);
    return 0.5 * (u * std::sqrt(std::max(0.0, R * R - u * u)) + R * R * std::asin(u / R));
  };
  const double a = std::max(x0, cx - R), b = std::min(x1, cx + R);
  if (b <= a) return 0;
  std::vector<double> xs{a, b};
  for (double y : {y0, y1})
    if (std::abs(y - cy) < R)
      for (double s : {-1.0, 1.0}) {
        const double x = cx + s * std::sqrt(R * R - (y - cy) * (y - cy));
        if (x > a && x < b) xs.push_back(x);
      }
  std::sort(xs.begin(), xs.end());
  double area = 0;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double p = xs[k], q = xs[k + 1], m = 0.5 * (p + q), hm = h(m);
    if (cy - hm >= y1 || cy + hm <= y0) continue;  // the disc's chord misses the rectangle here
    const bool top_cut = cy + hm > y1, bottom_cut = cy - hm < y0;
    const double w = q - p, Hpq = H(q) - H(p);
    if (top_cut && bottom_cut) area += (y1 - y0) * w;
    else if (top_cut) area += (y1 - cy) * w + Hpq;     // from cy - h to y1
    else if (bottom_cut) area += (cy - y0) * w + Hpq;  // from y0 to cy + h
    else area += 2 * Hpq;
  }
  return std::max(0.0, area);
}

struct Lattice {
  Solids solids;
  std::vector<Vec2> pore_centres;  // analytic centres of the pores
};

// Square lattice of pitch 2R (touching discs) covering [0, W] x [0, H] with
// one disc beyond every edge, shifted by `shift`.
Lattice square_lattice(double R, double W, double H, Vec2 shift) {
  Lattice L;
  const double a = 2 * R;
  for (int i = -1; i * a <= W + a; ++i)
    for (int j = -1; j * a <= H + a; ++j) {
      L.solids.disks.push_back({Vec2(i * a, j * a) + shift, R});
      L.pore_centres.push_back(Vec2((i + 0.5) * a, (j + 0.5) * a) + shift);
    }
  return L;
}

// Hexagonal lattice of touching discs: rows of pitch 2R, every other row
// shifted by R, rows sqrt(3) R apart. Pores: centroids of the triangles.
Lattice hex_lattice(double R, double W, double H, Vec2 shift) {
  Lattice L;
  const double a = 2 * R, dy = std::sqrt(3.0) * R;
  for (int j = -1; j * dy <= H + a; ++j)
    for (int i = -1; i * a <= W + a; ++i) {
      const Vec2 c = Vec2(i * a + (j % 2 ? R : 0), j * dy) + shift;
      L.solids.disks.push_back({c, R});
      L.pore_centres.push_back(c + Vec2(R, dy / 3));       // triangle above (c, c + a, apex)
      L.pore_centres.push_back(c + Vec2(R, 2 * dy / 3 - dy));  // the one below
    }
  return L;
}

struct Check {
  int interior = 0;       // counted pores (resolved, not touching the region's edge)
  int expected = 0;       // analytic pores whose whole cell lies inside the region
  int found = 0;          // of those, matched by a counted pore within a pixel
  double worst = 0;       // largest |r - r_exact| / r_exact over counted pores
  double worst_edt = 0;   // the same with the EDT maximum at pixel centres
  double mean = 0;        // mean signed relative error
  double centre = 0;      // [px] largest distance of a centre from the analytic one
  double porosity = 0, exact_porosity = 0;
};

// extent [m]: every pore lies within this distance of its analytic centre.
Check check(const Lattice& L, double W, double H, double pixel, double r_exact, double extent) {
  PixelGrid g;
  g.pixel = pixel;
  g.cols = static_cast<int>(std::lround(W / pixel));
  g.rows = static_cast<int>(std::lround(H / pixel));
  const cv::Mat1b mask = rasterise(L.solids, g);
  const PoreReport rep = pore_report(mask, g, cv::Rect(0, 0, g.cols, g.rows), {});
  Check c;
  for (const PoreRecord& p : rep.pores) {
    if (!p.counted) continue;
    ++c.interior;
    const double e = (p.radius - r_exact) / r_exact;
    c.worst = std::max(c.worst, std::abs(e));
    c.worst_edt = std::max(c.worst_edt, std::abs(p.r_edt - r_exact) / r_exact);
    c.mean += e;
    double near = INFINITY;
    for (const Vec2& q : L.pore_centres) near = std::min(near, (q - p.centre).norm());
    c.centre = std::max(c.centre, near / pixel);
  }
  if (c.interior) c.mean /= c.interior;
  const double w = g.cols * pixel, h = g.rows * pixel;
  for (const Vec2& q : L.pore_centres) {
    if (q.x() - extent < pixel || q.x() + extent > w - pixel || q.y() - extent < pixel || q.y() + extent > h - pixel)
      continue;
    ++c.expected;
    for (const PoreRecord& p : rep.pores)
      if (p.counted && (p.centre - q).norm() < pixel) {
        ++c.found;
        break;
      }
  }
  double solid = 0;
  for (const Disk& d : L.solids.disks) solid += disc_in_rect(d, 0, 0, w, h);
  c.exact_porosity = 1 - solid / (w * h);
  c.porosity = rep.porosity;
  return c;
}

TEST(PoresLattice, SquareLatticeInscribedRadiusAt100PxPerDiameter) {
  const double R = 0.02, a = 2 * R;
  const double W = 7 * a, H = 7 * a;
  const double pixel = W / 703;  // 100.43 px per diameter: every pore sits differently on the grid
  const double r_exact = (std::sqrt(2.0) - 1) * R;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, worst_edt = 0;
  for (int k = 0; k < 4; ++k) {
    const Vec2 shift(u(rng) * pixel, u(rng) * pixel);
    const Lattice L = square_lattice(R, W, H, shift);
    const Check c = check(L, W, H, pixel, r_exact, R);
    EXPECT_EQ(c.expected, 5 * 5);  // the cells of the outer ring reach within a pixel of the edge
    EXPECT_EQ(c.found, c.expected) << "every interior pore is its own component";
    EXPECT_LT(c.worst, 0.02);
    EXPECT_LT(c.centre, 1.0);  // the centre lands within a pixel of the analytic one
    EXPECT_NEAR(c.porosity, c.exact_porosity, 0.005 * c.exact_porosity);
    worst = std::max(worst, c.worst), worst_edt = std::max(worst_edt, c.worst_edt);
    std::printf("square 100.4 px/d, shift %d: %d pores (%d of %d interior found), radius error mean %+.3f%% worst %.3f%% (EDT max %.3f%%), "
                "centre <= %.2f px, porosity %.5f vs %.5f\n",
                k, c.interior, c.found, c.expected, 100 * c.mean, 100 * c.worst, 100 * c.worst_edt, c.centre,
                c.porosity, c.exact_porosity);
  }
  // The region is whole cells: the exact porosity is the lattice's.
  EXPECT_NEAR(check(square_lattice(R, W, H, {0, 0}), W, H, pixel, r_exact, R).exact_porosity, 1 - std::numbers::pi / 4,
              1e-9);
  RecordProperty("worst_radius_error_percent", std::to_string(100 * worst));
  RecordProperty("worst_edt_error_percent", std::to_string(100 * worst_edt));
}

TEST(PoresLattice, HexagonalLatticeInscribedRadiusAtTheRecommendedResolution) {
  const double R = 0.02;
  const double pixel = 2 * R / recommended_px_per_d50 * (1 + 1.0 / 2900);  // not commensurate with the lattice
  const double W = 8 * 2 * R + 0.3 * R, H = 7 * std::sqrt(3.0) * R + 0.2 * R;
  const double r_exact = (2 / std::sqrt(3.0) - 1) * R;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 4; ++k) {
    const Vec2 shift(u(rng) * 2 * R, u(rng) * R);
    const Lattice L = hex_lattice(R, W, H, shift);
    const Check c = check(L, W, H, pixel, r_exact, 2 * R / std::sqrt(3.0));
    EXPECT_GT(c.expected, 60);
    EXPECT_EQ(c.found, c.expected);
    EXPECT_LT(c.worst, 0.02);
    EXPECT_NEAR(c.porosity, c.exact_porosity, 0.005 * c.exact_porosity);
    std::printf("hex %.0f px/d, shift %d: %d pores (%d of %d interior found), radius error mean %+.3f%% worst %.3f%% (EDT max %.3f%%), "
                "centre <= %.2f px, porosity %.5f vs %.5f (lattice %.5f)\n",
                2 * R / pixel, k, c.interior, c.found, c.expected, 100 * c.mean, 100 * c.worst, 100 * c.worst_edt, c.centre, c.porosity,
                c.exact_porosity, 1 - std::numbers::pi / (2 * std::sqrt(3.0)));
  }
}

}  // namespace
}  // namespace sg::geom

namespace sg::geom {
namespace {

TEST(PoresRaster, NonConvexOutlineIsSampledAtPixelCentres) {
  // An L of 30 x 30 px minus its upper-right 20 x 20 px quarter, corners on
  // pixel edges: exactly 30 * 30 - 20 * 20 solid pixels, in either orientation.
  PixelGrid g;
  g.pixel = 1e-3;
  g.cols = g.rows = 40;
  const double p = g.pixel;
  Contour L = {{5 * p, 5 * p}, {35 * p, 5 * p}, {35 * p, 15 * p}, {15 * p, 15 * p}, {15 * p, 35 * p}, {5 * p, 35 * p}};
  for (int k = 0; k < 2; ++k) {
    Solids s;
    s.polygons.push_back(L);
    const cv::Mat1b m = rasterise(s, g);
    EXPECT_EQ(g.cols * g.rows - cv::countNonZero(m), 30 * 30 - 20 * 20);
    EXPECT_EQ(m(g.rows - 1 - 25, 25), 1) << "the notch is void";
    std::reverse(L.begin(), L.end());
  }
}

TEST(PoresRaster, ContainerWallsAreSolidBeyondThem) {
  PixelGrid g;
  g.pixel = 1e-3;
  g.cols = 10, g.rows = 8;
  g.lo = Vec2(-1e-3, -1e-3);  // one pixel beyond the walls at x = 0 and y = 0
  Solids s;
  s.container_lo = Vec2(0, 0);
  s.container_hi = Vec2(8e-3, INFINITY);
  const cv::Mat1b m = rasterise(s, g);
  EXPECT_EQ(m(g.rows - 1, 5), 0);  // below the base
  EXPECT_EQ(m(3, 0), 0);           // left of the left wall
  EXPECT_EQ(m(3, 9), 0);           // right of the right wall
  EXPECT_EQ(m(3, 5), 1);
  EXPECT_EQ(cv::countNonZero(m), 8 * 7);
}

// Two overlapping circular voids in a solid block: one component whose
// inscribed circle is the larger; with chambers, two pores with both radii.
TEST(PoresChambers, DumbbellSplitsIntoTwoChambers) {
  const int N = 160;
  cv::Mat1b m(N, N, static_cast<unsigned char>(0));
  const cv::Point2d a(55.3, 80.4), b(101.1, 79.6);
  const double ra = 30, rb = 20;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c)
      m(r, c) = std::hypot(c - a.x, r - a.y) < ra || std::hypot(c - b.x, r - b.y) < rb;
  PoreOptions o;
  const PoreMap one = analyse_pores(m, o);
  ASSERT_EQ(one.pores.size(), 1u);
  EXPECT_NEAR(one.pores[0].radius_px, ra, 0.02 * ra);
  o.chambers = true;
  const PoreMap two = analyse_pores(m, o);
  ASSERT_EQ(two.pores.size(), 2u);
  std::vector<double> r = {two.pores[0].radius_px, two.pores[1].radius_px};
  std::sort(r.begin(), r.end());
  EXPECT_NEAR(r[0], rb, 0.02 * rb);
  EXPECT_NEAR(r[1], ra, 0.02 * ra);
  EXPECT_EQ(two.pores[0].area_px + two.pores[1].area_px, one.pores[0].area_px);
  EXPECT_EQ(two.components, 1);
}

TEST(PoresRoi, DepositionBoxSurfaceAndPiston) {
  // Walls of core/deposition.cpp's box, nodes of a packing 0.3 m high.
  const std::vector<Vec2> a = {{1, 0}, {0, 0}, {1, 2}}, b = {{0, 0}, {0, 2}, {1, 0}};
  std::vector<Vec2> nodes;
  for (int i = 0; i <= 100; ++i) nodes.push_back({0.01 * i, 0.3}), nodes.push_back({0.01 * i, 0.05});
  const Container box = container_from_walls(a, b, nodes);
  EXPECT_EQ(box.left, 0);
  EXPECT_EQ(box.right, 1);
  EXPECT_EQ(box.base, 0);
  EXPECT_FALSE(std::isfinite(box.lid));
  const Roi r = default_roi(box, nodes, 0.04);
  EXPECT_NEAR(r.hi.y(), 0.3 - 0.04, 1e-12);
  EXPECT_TRUE(r.closed[roi_left] && r.closed[roi_right] && r.closed[roi_bottom]);
  EXPECT_FALSE(r.closed[roi_top]);
  // A piston pressing on the packing (the top nodes penetrate it) closes the
  // region at its height.
  std::vector<Vec2> a2 = a, b2 = b;
  a2.push_back({0, 0.2998}), b2.push_back({1, 0.2998});
  const Roi p = default_roi(container_from_walls(a2, b2, nodes), nodes, 0.04);
  EXPECT_DOUBLE_EQ(p.hi.y(), 0.2998);
  EXPECT_TRUE(p.closed[roi_top]);
  // For comparisons the top layer goes under a piston as under a surface.
  const Roi q = default_roi(container_from_walls(a2, b2, nodes), nodes, 0.04, true);
  EXPECT_DOUBLE_EQ(q.hi.y(), 0.2998 - 0.04);
  EXPECT_FALSE(q.closed[roi_top]);
  // A lid 2 mm above the packing (an oedometer's start) is not bearing on it.
  a2.back() = {0, 0.302}, b2.back() = {1, 0.302};
  EXPECT_NEAR(default_roi(container_from_walls(a2, b2, nodes), nodes, 0.04).hi.y(), 0.26, 1e-12);
  // A user's region reaching past a wall is clipped and closed there.
  const Roi u = user_roi({-1, 0.1}, {0.5, 0.2}, box);
  EXPECT_EQ(u.lo.x(), 0);
  EXPECT_TRUE(u.closed[roi_left]);
  EXPECT_FALSE(u.closed[roi_right] || u.closed[roi_bottom] || u.closed[roi_top]);
  // Raster: one solid pixel beyond each closed side.
  const RoiRaster rr = roi_raster(r, 0.01);
  EXPECT_EQ(rr.grid.cols, 100 + 2);
  EXPECT_EQ(rr.grid.rows, 26 + 1);
  EXPECT_EQ(rr.inner, cv::Rect(1, 0, 100, 26));
}

TEST(PoresPsd, HistogramsAndCumulativeCurves) {
  const std::vector<double> r = {0.5e-3, 1.5e-3, 1.7e-3, 3.2e-3}, a = {1, 2, 3, 4};
  const Psd h = pore_size_distribution(r, a, 1e-3);
  ASSERT_EQ(h.bins(), 4);
  EXPECT_EQ(h.count, (std::vector<int>{1, 2, 0, 1}));
  EXPECT_DOUBLE_EQ(h.number[1], 0.5);
  EXPECT_DOUBLE_EQ(h.area[1], 0.5);
  EXPECT_DOUBLE_EQ(h.number_cdf[2], 0.75);
  EXPECT_DOUBLE_EQ(h.area_cdf[3], 1.0);
  EXPECT_DOUBLE_EQ(nice_bin_width(17.8e-3), 1e-3);
  EXPECT_DOUBLE_EQ(nice_bin_width(5.0e-3), 0.2e-3);
  EXPECT_DOUBLE_EQ(median(r), 1.6e-3);
  EXPECT_DOUBLE_EQ(fraction_below(r, 2e-3), 0.75);
  EXPECT_DOUBLE_EQ(fraction_below(r, 2e-3, a), 0.6);
  EXPECT_DOUBLE_EQ(ks_distance(r, r), 0);
  EXPECT_DOUBLE_EQ(ks_distance({1, 2}, {3, 4}), 1);
}

}  // namespace
}  // namespace sg::geom

namespace sg::geom {
namespace {

// OpenCV 4.6's precise distance transform is wrong beyond 4096 columns
// (opencv#22732): the map must stay exact for wide rasters (transposed) and
// for rasters wide both ways (strips). Checked against brute force at
// sampled pixels of a random mask with distances below 40 px.
TEST(PoresDistance, ExactBeyond4096Columns) {
  for (const cv::Size size : {cv::Size(9000, 300), cv::Size(4300, 4200)}) {
    cv::Mat1b m(size, static_cast<unsigned char>(1));
    cv::RNG rng(3);
    for (int k = 0; k < m.rows * m.cols / 60; ++k) m(rng.uniform(0, m.rows), rng.uniform(0, m.cols)) = 0;
    const cv::Mat1f d = exact_distance_map(m);
    double worst = 0;
    for (int k = 0; k < 4000; ++k) {
      const int r = rng.uniform(0, m.rows), c = k < 2000 ? rng.uniform(m.cols - 200, m.cols) : rng.uniform(0, m.cols);
      double best = INFINITY;
      for (int y = std::max(0, r - 40); y < std::min(m.rows, r + 41); ++y)
        for (int x = std::max(0, c - 40); x < std::min(m.cols, c + 41); ++x)
          if (!m(y, x)) best = std::min(best, std::hypot(double(x - c), double(y - r)));
      ASSERT_LT(best, 40);
      worst = std::max(worst, std::abs(d(r, c) - best));
    }
    EXPECT_LT(worst, 1e-4) << size;
  }
}

}  // namespace
}  // namespace sg::geom
