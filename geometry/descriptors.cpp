// Shape descriptors of grain outlines.
//
// Roundness: Wadell (1932) roundness, mean corner radius / inscribed radius,
// automated by the corner-circle method in the spirit of Zheng & Hryciw
// (2015, Geotechnique 65(6) 494-506), simplified as follows:
//  1. R_ins = radius of the maximum inscribed circle.
//  2. The outline is resampled uniformly by arc length with N samples,
//     N = max(200, ceil(P / (R_ins / 25))) (capped at 20000): the spacing is
//     tied to R_ins so the result does not depend on the vertex density.
//     Sampling starts at the vertex farthest from the centroid, so the
//     result does not depend on which vertex is listed first either.
//  3. Local radius at sample i: circle through samples i-s, i, i+s with
//     s = 2 (a chord span of 4 spacings, ~0.16 R_ins). Only convex turns
//     count; straight and concave stretches have an infinite local radius.
//     Outline segments shorter than the span (fillets discretised into a
//     few segments) therefore read as one continuous arc, while a sharp
//     vertex reads as a corner of radius ~ the span: roundness 0.03-0.05
//     for sharp vertices of 60-120 degree interior angle (resolution floor).
//  4. Corner samples: convex samples with local radius < 1.05 R_ins. The 5%
//     margin absorbs the noise of the three-point estimate on a polygonal
//     circle (the sagitta of the span is only ~3e-3 R) so that a circle is
//     one corner all round.
//  5. Contiguous corner samples (cyclically) form one corner candidate. A
//     candidate of >= 3 samples gets the radius of its least-squares (Kasa)
//     circle and is kept if that radius is < 1.05 R_ins; shorter ones
//     (shallow kinks barely crossing the threshold) are not corners: they
//     come and go with the sampling phase. A sharp vertex of appreciable
//     turn spans 3-4 samples (every sample whose local circle straddles it).
//  6. roundness = min(1, mean corner radius / R_ins). An outline with no
//     corner at all gets 1: a smooth convex curve whose curvature radius is
//     nowhere below R_ins is a circle (Blaschke's rolling theorem).
//  7. Steps 2-6 are repeated for 16 sampling phases (the samples shifted
//     along the outline by j/16 of their spacing) and the values averaged:
//     one sampling's roundness moves with its phase by 1-6% on the measured
//     grain outlines, which would make it a property of the sampling.
//
// Sphericity: the 2D "circle ratio" R_ins / R_cir (Santamarina & Cho 2004;
// Zheng & Hryciw 2015), R_cir = radius of the minimum enclosing circle.
//
// Aspect ratio: the minimum-area bounding rectangle has a side collinear
// with an edge of the convex hull (Freeman & Shapira 1975), so each hull
// edge direction is a caliper direction; the extents along and across it
// are evaluated directly (O(h^2), hulls here have at most a few thousand
// vertices).
#include "geometry/descriptors.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Min_circle_2.h>
#include <CGAL/Min_circle_2_traits_2.h>
#include <CGAL/convex_hull_2.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sg::geom {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Maximum inscribed circle

// Closest point of segment [a, b] to p.
Vec2 closest_on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// Unit gradients of the distances to the edges whose distance is within eps
// of the minimum f: the eps-active set of the max-min problem.
std::vector<Vec2> near_active_gradients(const Contour& c, const Vec2& p, double f, double eps) {
  std::vector<Vec2> g;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec2 d = p - closest_on_segment(c[i], c[(i + 1) % c.size()], p);
    const double len = d.norm();
    if (len <= f + eps && len > 0) g.push_back(d / len);
  }
  return g;
}

// Is the origin in the convex hull of unit vectors g? It is unless all of
// them fit in an open half plane, i.e. unless some angular gap exceeds pi.
bool origin_in_hull(const std::vector<Vec2>& g) {
  std::vector<double> ang;
  for (const Vec2& v : g) ang.push_back(std::atan2(v.y(), v.x()));
  std::sort(ang.begin(), ang.end());
  double gap = ang.front() + 2 * std::numbers::pi - ang.back();
  for (std::size_t i = 1; i < ang.size(); ++i) gap = std::max(gap, ang[i] - ang[i - 1]);
  return gap <= std::numbers::pi;
}

// Minimum-norm point of conv(g): the steepest-ascent direction of
// min_i d_i(p) (its norm is the guaranteed rate of increase). In 2D the
// closest hull point to the origin lies on a segment between two of the g.
Vec2 min_norm_in_hull(const std::vector<Vec2>& g) {
  if (g.empty() || origin_in_hull(g)) return Vec2::Zero();
  Vec2 best = g.front();
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i; j < g.size(); ++j) {
      const Vec2 q = closest_on_segment(g[i], g[j], Vec2::Zero());
      if (q.squaredNorm() < best.squaredNorm()) best = q;
    }
  return best;
}

// f(q) for q inside the polygon, -inf outside.
double inside_distance(const Contour& c, const Vec2& q) {
  return contains(c, q) ? boundary_distance(c, q) : -kInf;
}

// Local ascent of f(p) = boundary_distance from a grid point. A compass
// search stalls on the ridges of this non-smooth function (the optimum
// usually sits where three distances are equal), so the search follows
// the steepest-ascent direction d of the eps-active set (edges within eps
// of the minimum). Every edge distance is convex in p, so a step t <= eps
// along d raises the eps-active distances by at least t |d| while the
// others cannot fall below f: the step is a guaranteed ascent. A doubling
// line search then travels along long ridges. When no ascent
// direction exists at this eps the point is eps-stationary and eps halves.
Circle refine_inscribed(const Contour& c, Vec2 p, double eps, double tol) {
  double f = boundary_distance(c, p);
  for (int it = 0; it < 2000 && eps > tol; ++it) {
    const Vec2 d = min_norm_in_hull(near_active_gradients(c, p, f, eps));
    if (d.norm() < 1e-12) {
      eps *= 0.5;
      continue;
    }
    const Vec2 u = d.normalized();
    Vec2 best = p;
    double fbest = f;
    for (double t = eps; t < 1e3 * eps; t *= 2) {
      const Vec2 q = p + t * u;
      const double fq = inside_distance(c, q);
      if (!(fq > fbest)) break;
      best = q, fbest = fq;
    }
    if (fbest > f) {
      p = best, f = fbest;
    } else {
      eps *= 0.5;  // only round-off can make the guaranteed step fail
    }
  }
  return {p, f};
}

struct GridPoint {
  double f;
  Vec2 p;
};

// Interior grid points with their boundary distance, best first.
std::vector<GridPoint> grid_search(const Contour& c, const Vec2& lo, double h, int nx, int ny) {
  std::vector<GridPoint> pts;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const Vec2 p = lo + Vec2((i + 0.5) * h, (j + 0.5) * h);
      if (contains(c, p)) pts.push_back({boundary_distance(c, p), p});
    }
  std::sort(pts.begin(), pts.end(), [](const GridPoint& a, const GridPoint& b) {
    return a.f > b.f || (a.f == b.f && (a.p.x() < b.p.x() || (a.p.x() == b.p.x() && a.p.y() < b.p.y())));
  });
  return pts;
}

// The best few grid points that are at least `sep` apart (distinct basins).
std::vector<Vec2> distinct_starts(const std::vector<GridPoint>& pts, double sep, std::size_t k) {
  std::vector<Vec2> starts;
  for (const GridPoint& g : pts) {
    if (starts.size() == k) break;
    bool far = true;
    for (const Vec2& s : starts) far = far && (s - g.p).norm() >= sep;
    if (far) starts.push_back(g.p);
  }
  return starts;
}

// ---------------------------------------------------------------------------
// Hull, enclosing circle, bounding rectangle

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

Contour convex_hull(const Contour& c) {
  std::vector<Epick::Point_2> in, out;
  for (const Vec2& v : c) in.emplace_back(v.x(), v.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  Contour h;
  for (const auto& q : out) h.emplace_back(q.x(), q.y());
  return h;
}

Circle min_enclosing_of(const Contour& pts) {
  // Exact constructions: the circles through 2-3 support points are
  // constructed, and the containment tests on them must be consistent.
  std::vector<Epeck::Point_2> q;
  for (const Vec2& v : pts) q.emplace_back(v.x(), v.y());
  CGAL::Min_circle_2<CGAL::Min_circle_2_traits_2<Epeck>> mc(q.begin(), q.end(), false);
  const auto& circ = mc.circle();
  Circle r;
  r.centre = Vec2(CGAL::to_double(circ.center().x()), CGAL::to_double(circ.center().y()));
  r.radius = std::sqrt(CGAL::to_double(circ.squared_radius()));
  return r;
}

// Length/width of the minimum-area rectangle around a convex hull.
double min_area_rectangle_aspect(const Contour& hull) {
  double best_area = kInf, aspect = 1;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() == 0) continue;
    const Vec2 u = e.normalized(), n(-u.y(), u.x());
    double ulo = kInf, uhi = -kInf, nlo = kInf, nhi = -kInf;
    for (const Vec2& v : hull) {
      ulo = std::min(ulo, u.dot(v)), uhi = std::max(uhi, u.dot(v));
      nlo = std::min(nlo, n.dot(v)), nhi = std::max(nhi, n.dot(v));
    }
    const double l = uhi - ulo, w = nhi - nlo;
    if (l * w < best_area) {
      best_area = l * w;
      aspect = std::max(l, w) / std::min(l, w);
    }
  }
  return aspect;
}

// ---------------------------------------------------------------------------
// Roundness (corner-circle method; parameters explained at the top)

constexpr double kSamplesPerInscribedRadius = 25;
constexpr std::size_t kMinSamples = 200, kMaxSamples = 20000;
constexpr std::size_t kSpan = 2;             // s: local circle through i-s, i, i+s
constexpr double kCornerThreshold = 1.05;    // x R_ins
constexpr int kPhases = 16;                 // samplings averaged (step 7)

// N points uniformly spaced by arc length along the closed outline.
// n samples equally spaced by arc length from c[0], shifted along the outline
// by phase (in [0, 1)) of the spacing.
Contour resample(const Contour& c, std::size_t n, double phase = 0) {
  const double step = perimeter(c) / static_cast<double>(n);
  Contour out;
  out.reserve(n);
  std::size_t edge = 0;
  double edge_start = 0;  // arc length at c[edge]
  for (std::size_t k = 0; k < n; ++k) {
    const double s = step * (static_cast<double>(k) + phase);
    double len = (c[(edge + 1) % c.size()] - c[edge]).norm();
    while (edge + 1 < c.size() && s > edge_start + len) {
      edge_start += len;
      ++edge;
      len = (c[(edge + 1) % c.size()] - c[edge]).norm();
    }
    const double t = len > 0 ? std::clamp((s - edge_start) / len, 0.0, 1.0) : 0.0;
    out.push_back(c[edge] + t * (c[(edge + 1) % c.size()] - c[edge]));
  }
  return out;
}

// Radius of the circle through a, b, c when a->b->c turns left (convex for a
// counter-clockwise outline); infinite for straight or right turns.
double convex_turn_radius(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a, v = c - b;
  const double cross = u.x() * v.y() - u.y() * v.x();
  if (!(cross > 0)) return kInf;
  return u.norm() * v.norm() * (c - a).norm() / (2 * cross);
}

// Least-squares circle of Kasa (1976): x^2 + y^2 + D x + E y + F = 0 is
// linear in (D, E, F). Points are centred first for conditioning.
double kasa_radius(const Contour& pts) {
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 q = pts[i] - mean;
    A.row(static_cast<Eigen::Index>(i)) << q.x(), q.y(), 1.0;
    b(static_cast<Eigen::Index>(i)) = -q.squaredNorm();
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  const double r2 = 0.25 * (x(0) * x(0) + x(1) * x(1)) - x(2);
  return r2 > 0 && std::isfinite(r2) ? std::sqrt(r2) : kInf;
}

// Runs of consecutive corner samples, cyclically: each run is a list of
// sample indices.
std::vector<std::vector<std::size_t>> corner_runs(const std::vector<bool>& corner) {
  const std::size_t n = corner.size();
  std::vector<std::vector<std::size_t>> runs;
  const auto first_gap = std::find(corner.begin(), corner.end(), false);
  if (first_gap == corner.end()) {  // every sample is a corner: a circle
    runs.emplace_back(n);
    for (std::size_t i = 0; i < n; ++i) runs.back()[i] = i;
    return runs;
  }
  const std::size_t start = static_cast<std::size_t>(first_gap - corner.begin());
  std::vector<std::size_t> run;
  for (std::size_t k = 1; k <= n; ++k) {
    const std::size_t i = (start + k) % n;
    if (corner[i]) {
      run.push_back(i);
    } else if (!run.empty()) {
      runs.push_back(run);
      run.clear();
    }
  }
  return runs;
}

struct Roundness {
  double value = 1;
  int corners = 0;
};

// The resampling starts at the vertex farthest from the centroid, a point
// fixed by the geometry, so the roundness does not depend on which vertex
// the contour happens to list first (it would shift the sampling phase).
Contour canonical_start(Contour c) {
  const Vec2 g = polygon_props(c).centroid;
  std::size_t far = 0;
  for (std::size_t i = 1; i < c.size(); ++i)
    if ((c[i] - g).squaredNorm() > (c[far] - g).squaredNorm()) far = i;
  std::rotate(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(far), c.end());
  return c;
}

// The roundness of one sampling of the outline (steps 2-6 of the header).
Roundness sampled_roundness(const Contour& ccw, double r_ins, std::size_t n, double phase) {
  const Contour s = resample(ccw, n, phase);
  std::vector<bool> corner(n);
  for (std::size_t i = 0; i < n; ++i)
    corner[i] = convex_turn_radius(s[(i + n - kSpan) % n], s[i], s[(i + kSpan) % n]) < kCornerThreshold * r_ins;
  double sum = 0;
  int count = 0;
  for (const auto& run : corner_runs(corner)) {
    if (run.size() < 3) continue;
    Contour pts;
    for (std::size_t i : run) pts.push_back(s[i]);
    const double r = kasa_radius(pts);
    if (r < kCornerThreshold * r_ins) sum += r, ++count;
  }
  if (count == 0) return {};
  return {std::min(1.0, sum / count / r_ins), count};
}

// Step 7: the mean over kPhases samplings shifted by 1/kPhases of the spacing.
// One sampling's value moves with the phase by 1-6% on real grain outlines
// (a rounded corner's three-point radii and its first and last corner sample
// change with where the samples fall); the mean is a property of the outline.
Roundness corner_circle_roundness(const Contour& outline, double r_ins) {
  const Contour ccw = canonical_start(outline);
  const double per = perimeter(ccw);
  const double wanted = std::ceil(per * kSamplesPerInscribedRadius / r_ins);
  const auto n = std::clamp(static_cast<std::size_t>(std::min(wanted, 1e9)), kMinSamples, kMaxSamples);
  double value = 0, corners = 0;
  for (int j = 0; j < kPhases; ++j) {
    const Roundness r = sampled_roundness(ccw, r_ins, n, static_cast<double>(j) / kPhases);
    value += r.value, corners += r.corners;
  }
  return {value / kPhases, static_cast<int>(std::lround(corners / kPhases))};
}

}  // namespace

// ---------------------------------------------------------------------------

Circle max_inscribed_circle(const Contour& c) {
  if (c.size() < 3) throw std::invalid_argument("max_inscribed_circle: fewer than 3 vertices");
  Vec2 lo = c.front(), hi = c.front();
  for (const Vec2& v : c) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double span = (hi - lo).maxCoeff();
  // 40 cells across the longer side; thin slivers with no interior cell
  // centre get a finer grid.
  for (int cells = 40; cells <= 5120; cells *= 2) {
    const double h = span / cells;
    const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / h));
    const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / h));
    const auto pts = grid_search(c, lo, h, std::max(nx, 1), std::max(ny, 1));
    if (pts.empty()) continue;
    Circle best{pts.front().p, pts.front().f};
    for (const Vec2& p0 : distinct_starts(pts, 2 * h, 4)) {
      const Circle r = refine_inscribed(c, p0, h, 1e-9 * pts.front().f);
      if (r.radius > best.radius) best = r;
    }
    return best;
  }
  throw std::invalid_argument("max_inscribed_circle: polygon has no interior");
}

Circle min_enclosing_circle(const Contour& c) {
  if (c.empty()) throw std::invalid_argument("min_enclosing_circle: no points");
  return min_enclosing_of(c.size() > 3 ? convex_hull(c) : c);
}

ShapeDescriptors describe(const Contour& c) {
  const Contour ccw = counterclockwise(c);
  const Contour hull = convex_hull(ccw);
  ShapeDescriptors d;
  d.area = polygon_props(ccw).area;
  d.perimeter = perimeter(ccw);
  d.equivalent_diameter = std::sqrt(4 * d.area / std::numbers::pi);
  d.inscribed_radius = max_inscribed_circle(ccw).radius;
  d.circumscribed_radius = min_enclosing_of(hull).radius;
  d.sphericity = d.inscribed_radius / d.circumscribed_radius;
  d.aspect_ratio = min_area_rectangle_aspect(hull);
  d.convexity = d.area / polygon_props(hull).area;
  const Roundness r = corner_circle_roundness(ccw, d.inscribed_radius);
  d.roundness = r.value;
  d.corner_count = r.corners;
  return d;
}

}  // namespace sg::geom
