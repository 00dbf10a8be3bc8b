// Generator of angular grain outlines with target roundness and sphericity.
//
// One candidate (unit scale, then scaled to the target d_eq):
//  1. n in [5, 9] main corners at jittered, strictly increasing polar angles
//     on an ellipse of semi-axes 1 and 1/lambda; each radius jittered by
//     +-15%. The result is star-shaped about the origin, hence simple.
//     lambda sets the elongation and so the sphericity (R_ins/R_cir ~
//     1/lambda for an ellipse); without allow_concave the convex hull of
//     the corners is used.
//  2. allow_concave: 1-2 notches, each a vertex pushed inwards from the
//     middle part of an edge by 12-30% of the edge length: a sharp
//     re-entrant vertex.
//  3. Every convex vertex is rounded by a circular fillet of radius
//     rho = k_f * R_target * R0 * (1 +- 30%), R0 the inscribed radius of the
//     sharp polygon (Wadell roundness is mean corner radius / R_ins); the
//     tangent length is capped at 45% of each adjacent edge. Fillets are
//     polylines with vertices on the arc, at most 22.5 deg of turn and
//     0.1 R0 of length per segment, short enough that describe() reads
//     them as one arc (its curvature span is ~0.16 R_ins).
//  4. Scale to the target d_eq, recentre on the centroid, check simplicity
//     and measure with describe().
// The search keeps two deterministic feedback gains, lambda_c and k_f,
// nudged after every candidate towards the targets (a stochastic
// approximation in log space), and returns the first candidate whose
// MEASURED roundness and sphericity are both within tolerance.
//
// Random numbers: std::mt19937_64 is fully specified by the standard; the
// conversion of its 64-bit output to doubles is done here (53 high bits),
// because std::uniform_real_distribution is implementation-defined.
#include "geometry/shape_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace sg::geom {
namespace {

constexpr double kPi = std::numbers::pi;

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // [0, 1) with 53 random bits: exact, hence identical on every platform.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double symmetric(double half_width) { return uniform(-half_width, half_width); }
  int integer(int lo, int hi) {  // inclusive
    return std::min(hi, lo + static_cast<int>(uniform() * (hi - lo + 1)));
  }

 private:
  std::mt19937_64 engine_;
};

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Step 1: corners on a jittered ellipse, counter-clockwise.
Contour base_corners(Rng& rng, double lambda, int n) {
  const double phase = rng.uniform(0, 2 * kPi);
  Contour c;
  for (int k = 0; k < n; ++k) {
    // Jitter < half the spacing keeps the angles strictly increasing.
    const double theta = phase + 2 * kPi * (k + rng.symmetric(0.35)) / n;
    const double ct = std::cos(theta), st = std::sin(theta);
    const double r = (1 + rng.symmetric(0.15)) / std::sqrt(ct * ct + lambda * lambda * st * st);
    c.emplace_back(r * ct, r * st);
  }
  return c;
}

// Convex hull of a star-shaped CCW polygon by repeatedly dropping reflex
// vertices (enough here: the vertices are in angular order about a point
// inside).
Contour drop_reflex(Contour c) {
  for (bool changed = true; changed && c.size() > 3;) {
    changed = false;
    for (std::size_t i = 0; i < c.size() && c.size() > 3; ++i) {
      const Vec2& a = c[(i + c.size() - 1) % c.size()];
      const Vec2& b = c[(i + 1) % c.size()];
      if (cross(c[i] - a, b - c[i]) <= 0) {
        c.erase(c.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
  return c;
}

// Step 2: 1-2 re-entrant notches on distinct edges.
Contour add_notches(Rng& rng, Contour c) {
  const int count = rng.integer(1, 2);
  std::vector<std::size_t> edges;
  while (static_cast<int>(edges.size()) < count) {
    const auto e = static_cast<std::size_t>(rng.integer(0, static_cast<int>(c.size()) - 1));
    if (std::find(edges.begin(), edges.end(), e) == edges.end()) edges.push_back(e);
  }
  std::sort(edges.rbegin(), edges.rend());  // insert from the back: indices stay valid
  for (std::size_t e : edges) {
    const Vec2 a = c[e], b = c[(e + 1) % c.size()];
    const Vec2 along = b - a;
    const Vec2 inward = Vec2(-along.y(), along.x()).normalized();  // left of a CCW edge
    const Vec2 v = a + rng.uniform(0.35, 0.65) * along + rng.uniform(0.12, 0.30) * along.norm() * inward;
    c.insert(c.begin() + static_cast<std::ptrdiff_t>(e + 1), v);
  }
  return c;
}

// Step 3: one fillet of radius rho at convex vertex v (a before, b after),
// as points on the arc from the tangent point on [a, v] to that on [v, b].
void append_fillet(const Vec2& a, const Vec2& v, const Vec2& b, double rho, double seg_max,
                   Contour& out) {
  const Vec2 e1 = (a - v).normalized(), e2 = (b - v).normalized();
  const double alpha = std::acos(std::clamp(e1.dot(e2), -1.0, 1.0));  // interior angle
  const double turn = kPi - alpha;
  const double t_max = 0.45 * std::min((a - v).norm(), (b - v).norm());
  const double tangent = std::min(rho / std::tan(alpha / 2), t_max);
  rho = tangent * std::tan(alpha / 2);
  if (turn < 1e-3 || rho <= 0) {
    out.push_back(v);
    return;
  }
  const Vec2 centre = v + rho / std::sin(alpha / 2) * (e1 + e2).normalized();
  const Vec2 t1 = v + tangent * e1, t2 = v + tangent * e2;
  const int m = std::max({2, static_cast<int>(std::ceil(turn / (kPi / 8))),
                          static_cast<int>(std::ceil(rho * turn / seg_max))});
  const double start = std::atan2(t1.y() - centre.y(), t1.x() - centre.x());
  out.push_back(t1);
  for (int j = 1; j < m; ++j) {
    const double phi = start + turn * j / m;  // CCW sweep for a convex turn
    out.push_back(centre + rho * Vec2(std::cos(phi), std::sin(phi)));
  }
  out.push_back(t2);
}

Contour fillet_convex_corners(Rng& rng, const Contour& c, double rho_mean, double seg_max) {
  Contour out;
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = c[(i + n - 1) % n];
    const Vec2& b = c[(i + 1) % n];
    const double rho = rho_mean * (1 + rng.symmetric(0.3));  // drawn for every vertex: fixed stream
    if (cross(c[i] - a, b - c[i]) > 0)
      append_fillet(a, c[i], b, rho, seg_max, out);
    else
      out.push_back(c[i]);  // re-entrant vertices stay sharp
  }
  return out;
}

// Step 4: scale so that sqrt(4 A / pi) = d_eq [m], centroid to the origin.
Contour scale_and_centre(const Contour& c, double d_eq) {
  const PolygonProps p = polygon_props(c);
  const double s = d_eq / std::sqrt(4 * p.area / kPi);
  Contour out;
  out.reserve(c.size());
  for (const Vec2& v : c) out.push_back(s * (v - p.centroid));
  // Scaling after centring leaves a round-off residue; one more pass
  // removes it to ~1e-19 m.
  const Vec2 g = polygon_props(out).centroid;
  for (Vec2& v : out) v -= g;
  return out;
}

struct Gains {
  double lambda;    // centre of the elongation draw
  double fillet;    // k_f, fillet radius / (R_target R0)
};

// The outline of one candidate; empty when it failed a validity check.
Contour make_candidate(Rng& rng, const ShapeTarget& t, const Gains& g) {
  const int n = rng.integer(5, 9);
  const double lambda = std::max(1.0, g.lambda * std::exp(rng.symmetric(0.15)));
  Contour sharp = base_corners(rng, lambda, n);
  sharp = t.allow_concave ? add_notches(rng, sharp) : drop_reflex(sharp);
  if (!is_simple(sharp) || !is_counterclockwise(sharp)) return {};
  const double r0 = max_inscribed_circle(sharp).radius;
  const double k_f = g.fillet * std::exp(rng.symmetric(0.1));
  Contour outline = fillet_convex_corners(rng, sharp, k_f * t.roundness * r0, 0.1 * r0);
  outline = scale_and_centre(outline, t.equivalent_diameter);
  if (!is_simple(outline) || !is_counterclockwise(outline)) return {};
  return outline;
}

void validate(const ShapeTarget& t) {
  const auto bad = [](const char* what) { throw std::invalid_argument(std::string("generate_shape: ") + what); };
  if (!(t.roundness > 0 && t.roundness < 1)) bad("roundness must be in (0, 1)");
  if (!(t.sphericity > 0 && t.sphericity < 1)) bad("sphericity must be in (0, 1)");
  if (!(t.equivalent_diameter > 0) || !std::isfinite(t.equivalent_diameter)) bad("equivalent_diameter must be > 0");
  if (!(t.tolerance > 0)) bad("tolerance must be > 0");
  if (t.max_candidates < 1) bad("max_candidates must be >= 1");
}

// Feedback in log space: a too spherical candidate raises the elongation,
// a too round one lowers the fillet gain.
void update_gains(Gains& g, const ShapeTarget& t, const ShapeDescriptors& d) {
  constexpr double kRate = 0.3;
  g.lambda = std::clamp(g.lambda * std::pow(d.sphericity / t.sphericity, kRate), 1.0, 5.0);
  if (d.roundness > 0)
    g.fillet = std::clamp(g.fillet * std::pow(t.roundness / d.roundness, kRate), 0.2, 4.0);
}

}  // namespace

GeneratedShape generate_shape(const ShapeTarget& t) {
  validate(t);
  Rng rng(t.seed);
  // Angular outlines have R_ins/R_cir a little below the 1/lambda of the
  // ellipse they sit on, hence the 0.9.
  Gains gains{std::max(1.0, 0.9 / t.sphericity), 1.0};
  double best_error = INFINITY;
  for (int k = 1; k <= t.max_candidates; ++k) {
    const Contour outline = make_candidate(rng, t, gains);
    if (outline.empty()) continue;
    const ShapeDescriptors d = describe(outline);
    const double error = std::max(std::abs(d.roundness - t.roundness), std::abs(d.sphericity - t.sphericity));
    if (error < t.tolerance) return {outline, d, t.seed, k};
    best_error = std::min(best_error, error);
    update_gains(gains, t, d);
  }
  std::ostringstream msg;
  msg << "generate_shape: no outline within tolerance " << t.tolerance << " of roundness "
      << t.roundness << ", sphericity " << t.sphericity << " in " << t.max_candidates
      << " candidates (best error " << best_error << ", seed " << t.seed << ")";
  throw std::runtime_error(msg.str());
}

}  // namespace sg::geom
