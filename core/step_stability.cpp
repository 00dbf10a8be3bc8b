#include "core/step_stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sg {
namespace {

// One spring-dashpot along direction d at a contact point: the rate of the
// relative motion along d is u_a . y_a - u_b . y_b in mass-scaled
// velocities y = (sqrt(m) v, sqrt(I) omega); coef = dt/2 c + dt^2/4 k.
struct Link {
  int a = -1, b = -1;   // rigid grains (b = -1: a wall)
  double ua[3] = {}, ub[3] = {};
  double coef = 0;
};

void lever(const Vec2& d, const Vec2& r, double m, double I, double* u) {
  u[0] = d.x() / std::sqrt(m);
  u[1] = d.y() / std::sqrt(m);
  u[2] = (r.x() * d.y() - r.y() * d.x()) / std::sqrt(I);
}

// The links of one pair, with the contact law's own dashpot split
// (contact_law.cpp: c_pair = 2 zeta sqrt(m_eff k L_pair), shared by length).
void pair_links(const World& w, const PairState& p, std::vector<Link>& out) {
  const Bodies& B = w.bodies();
  const bool wall = p.id.b < 0;
  const int a = p.id.a, b = wall ? -1 : p.id.b;
  const double ma = B.mass[a], mb = wall ? 0.0 : B.mass[b];
  const double m_eff = wall ? ma : ma * mb / (ma + mb);
  const int mat_b = wall ? w.walls()[-(p.id.b + 1)].material : B.material[b];
  const ContactParams& cp = w.contact(B.material[a], mat_b);
  double total = 0;
  for (const ContactPoint& c : p.points) total += c.length * c.stiff;
  if (total <= 0) return;
  const double cn_pair = 2 * cp.damping_ratio * std::sqrt(m_eff * cp.kn * total);
  const double ct_pair = 2 * cp.damping_ratio * std::sqrt(m_eff * cp.kt * total);
  const double dt = w.dt();
  for (const ContactPoint& c : p.points) {
    if (c.length <= 0) continue;
    const double share = c.length * c.stiff / total;
    const Vec2 t(-c.normal.y(), c.normal.x());
    const bool sliding = cp.mu == 0 || c.ft.norm() >= (1 - 1e-9) * cp.mu * std::max(c.fn, 0.0);
    for (int dir = 0; dir < (sliding ? 1 : 2); ++dir) {
      const Vec2 d = dir == 0 ? c.normal : t;
      Link l;
      l.a = a, l.b = b;
      lever(d, c.point - B.x[a], ma, B.inertia[a], l.ua);
      if (!wall) lever(d, c.point - B.x[b], mb, B.inertia[b], l.ub);
      l.coef = dir == 0 ? dt / 2 * cn_pair * share + dt * dt / 4 * cp.kn * c.length * c.stiff
                        : dt / 2 * ct_pair * share + dt * dt / 4 * cp.kt * c.length;
      out.push_back(l);
    }
  }
}

// y = A x, A = sum over links of coef (u_a, -u_b)^T (u_a, -u_b).
void apply(const std::vector<Link>& links, const std::vector<double>& x, std::vector<double>& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (const Link& l : links) {
    const double* xa = &x[3 * l.a];
    double s = l.ua[0] * xa[0] + l.ua[1] * xa[1] + l.ua[2] * xa[2];
    if (l.b >= 0) {
      const double* xb = &x[3 * l.b];
      s -= l.ub[0] * xb[0] + l.ub[1] * xb[1] + l.ub[2] * xb[2];
    }
    s *= l.coef;
    for (int k = 0; k < 3; ++k) y[3 * l.a + k] += s * l.ua[k];
    if (l.b >= 0)
      for (int k = 0; k < 3; ++k) y[3 * l.b + k] -= s * l.ub[k];
  }
}

}  // namespace

StepStability step_stability(const World& w, int iterations) {
  const Bodies& B = w.bodies();
  const int n = static_cast<int>(B.x.size());
  std::vector<Link> links;
  for (const PairState& p : w.pairs()) {
    if (p.points.empty() || B.kind[p.id.a] == BodyKind::soft) continue;
    if (p.id.b >= 0 && B.kind[p.id.b] == BodyKind::soft) continue;
    pair_links(w, p, links);
  }
  StepStability s;
  if (links.empty()) return s;
  // A fixed, sign-mixed start (reproducible; not orthogonal to any mode in practice).
  std::vector<double> x(3 * n), y(3 * n);
  std::uint64_t h = 88172645463325252ull;
  for (double& v : x) {
    h ^= h << 13, h ^= h >> 7, h ^= h << 17;
    v = static_cast<double>(h >> 11) / 9007199254740992.0 - 0.5;
  }
  double lambda = 0;
  for (int it = 0; it < iterations; ++it) {
    apply(links, x, y);
    double xy = 0, yy = 0, xx = 0;
    for (int k = 0; k < 3 * n; ++k) xy += x[k] * y[k], yy += y[k] * y[k], xx += x[k] * x[k];
    if (yy <= 0) break;
    lambda = xy / xx;  // Rayleigh quotient of x
    const double scale = 1 / std::sqrt(yy);
    for (int k = 0; k < 3 * n; ++k) x[k] = y[k] * scale;
  }
  s.ratio = lambda;
  double best = -1;
  for (int i = 0; i < n; ++i) {
    const double e = x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1] + x[3 * i + 2] * x[3 * i + 2];
    if (e > best) best = e, s.body = i;
  }
  return s;
}

}  // namespace sg
