#include "contact/contact_law.hpp"

#include <cmath>

namespace sg {
using geom::Vec2;
namespace {
// |f| > limit (limit >= 0), decided as the rounded sqrt would decide it; the
// square root only when |f|^2 is within 1e-12 of limit^2 (sticking contacts
// need no square root at all).
bool exceeds(const Vec2& f, double limit) {
  const double f2 = f.squaredNorm(), l2 = limit * limit;
  if (f2 > l2 * (1 + 1e-12)) return true;
  if (f2 < l2 * (1 - 1e-12)) return false;
  return std::sqrt(f2) > limit;
}
}  // namespace

void pair_forces(const ContactParams& p, double m_eff, double dt, std::vector<ContactPoint>& points, std::vector<TangentSpring>& springs,
                 std::vector<TangentSpring>& scratch, ContactEnergy& energy) {
  scratch.clear();
  if (points.empty()) {
    for (const TangentSpring& t : springs) energy.friction += t.et;  // released
    springs.clear();
    return;
  }
  double total_len = 0;
  for (const ContactPoint& c : points) total_len += c.length * c.stiff;  // stiff = 1: linear
  if (total_len <= 0) total_len = 1;  // only zero-depth neighbour points: no dashpot
  const double cn_pair = 2 * p.damping_ratio * std::sqrt(m_eff * p.kn * total_len);
  const double ct_pair = 2 * p.damping_ratio * std::sqrt(m_eff * p.kt * total_len);
  std::size_t h = 0;  // cursor into the previous springs, both sorted by (pass, node)
  for (ContactPoint& c : points) {
    const double share = c.length * c.stiff / total_len;
    const double cn = cn_pair * share, ct = ct_pair * share;
    const double kt = p.kt * c.length;  // [N/m per m]
    c.fn = p.kn * c.area;
    energy.normal += p.kn * c.energy;
    if (c.length <= 0) {  // outside neighbour of a penetrating node: elastic push only
      c.ft = Vec2(0, 0);
      continue;
    }
    const Vec2 vrel = c.vrel;
    const double vn = vrel.dot(c.normal);
    const Vec2 vt = vrel - vn * c.normal;
    // History: previous elastic displacement, turned into the current tangent
    // line at constant length (rigid rotation of the contact frame).
    while (h < springs.size() && (springs[h].pass < c.pass ||
                                  (springs[h].pass == c.pass && springs[h].node < c.node))) {
      energy.friction += springs[h].et;  // a released spring's energy is lost
      ++h;
    }
    Vec2 xi(0, 0);
    double e_old = 0;
    if (h < springs.size() && springs[h].pass == c.pass && springs[h].node == c.node) {
      const Vec2 old = springs[h].xi;
      xi = old - old.dot(c.normal) * c.normal;
      const double l = xi.norm();
      if (l > 0) xi *= old.norm() / l;
      e_old = springs[h].et;
      ++h;
    }
    xi += vt * dt;
    c.fn -= cn * vn;
    Vec2 fd = -cn * vn * c.normal - ct * vt;
    Vec2 ft = -kt * xi - ct * vt;
    const double limit = p.mu * std::max(c.fn, 0.0);
    bool sliding = false;
    if (p.mu == 0) {
      ft = Vec2(0, 0);  // frictionless: no tangential spring at all
      xi = Vec2(0, 0);
    } else if (exceeds(ft, limit)) {
      // Sliding: the spring holds the Coulomb force.
      const double ftn = ft.norm();
      ft = ftn > 0 ? Vec2(ft * (limit / ftn)) : Vec2(0, 0);
      xi = kt > 0 ? Vec2(-ft / kt) : Vec2(0, 0);
      sliding = true;
    }
    if (p.mu == 0 || sliding) fd = -cn * vn * c.normal;  // no tangential dashpot then
    const Vec2 fs = ft - (fd - fd.dot(c.normal) * c.normal);  // spring or sliding part
    const double e_new = 0.5 * kt * xi.squaredNorm();
    energy.friction -= e_new - e_old;
    c.ft = ft;
    c.fd = fd;
    c.fs = fs;
    energy.tangential += e_new;
    scratch.push_back({c.node, c.pass, xi, e_new});
  }
  for (; h < springs.size(); ++h) energy.friction += springs[h].et;
  // Copied, not swapped: a swap would hand this pair's buffer to the next
  // pair, so over the steps every pair's springs would wander through the
  // heap (the per-pair loop then misses the cache more, depending on layout).
  springs.assign(scratch.begin(), scratch.end());
}

}  // namespace sg
