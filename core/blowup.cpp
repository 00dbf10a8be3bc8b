#include "core/blowup.hpp"

#include <sstream>

namespace sg {

const char* blow_up_name(BlowUp k) {
  switch (k) {
    case BlowUp::none: return "none";
    case BlowUp::non_finite: return "non-finite state";
    case BlowUp::penetration: return "penetration";
    case BlowUp::energy: return "energy growth";
    case BlowUp::outside: return "grain outside the box";
    case BlowUp::inverted: return "inverted soft grain";
  }
  return "?";
}

namespace {
bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// The step, dt and the body whose stiffness and mass bound it.
std::string when(const World& w) {
  std::ostringstream o;
  o.precision(4);
  const DtLimit& l = w.dt_limit();
  o << " at step " << w.step_count() << " (t = " << w.time() << " s, dt = " << w.dt() << " s = "
    << w.settings().dt_safety << " x the stable bound " << w.stable_dt_bound() << " s";
  if (l.body >= 0)
    o << ", set by body " << l.body << ": k = " << l.k << " Pa/m on m = " << l.mass << " kg/m, omega = "
      << l.omega << " rad/s";
  o << ")";
  return o.str();
}

Diagnosis make(BlowUp k, const World& w, const std::string& what, const std::string& change) {
  return {k, std::string(blow_up_name(k)) + ": " + what + when(w) + "; " + change};
}

int non_finite_body(const World& w) {
  const Bodies& b = w.bodies();
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!finite(b.x[i]) || !finite(b.v[i]) || !std::isfinite(b.theta[i]) || !std::isfinite(b.omega[i]))
      return static_cast<int>(i);
  const SoftBodies& s = w.soft();
  for (std::size_t k = 0; k < s.size(); ++k)
    for (int j = s.node_start[k]; j < s.node_start[k + 1]; ++j)
      if (!finite(s.p[j]) || !finite(s.v[j])) return s.body[k];
  return -1;
}

std::string pair_name(const World& w, const CandidatePair& id) {
  if (id.b >= 0) return "bodies " + std::to_string(id.a) + " and " + std::to_string(id.b);
  return "body " + std::to_string(id.a) + " and wall " + w.walls()[-(id.b + 1)].name;
}

Diagnosis deepest_contact(const World& w, double max_depth) {
  const PairState* worst = nullptr;
  const ContactPoint* point = nullptr;
  for (const PairState& p : w.pairs())
    for (const ContactPoint& c : p.points)
      if (!point || c.depth > point->depth) worst = &p, point = &c;
  if (!point || !(point->depth > max_depth)) return {};
  std::ostringstream o;
  o.precision(4);
  o << pair_name(w, worst->id) << " overlap by " << point->depth << " m at (" << point->point.x() << ", "
    << point->point.y() << ") m, beyond the bound " << max_depth << " m";
  return make(BlowUp::penetration, w, o.str(),
              "raise contact.kn for these loads, lower time.safety, or raise safety.max_depth_fraction "
              "if such a depth is acceptable");
}

int fastest_body(const World& w) {
  const Bodies& b = w.bodies();
  int k = -1;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (k < 0 || b.v[i].squaredNorm() > b.v[k].squaredNorm()) k = static_cast<int>(i);
  return k;
}
}  // namespace

Diagnosis diagnose(const World& w, const BlowUpLimits& lim) {
  const std::string unstable = "the step is unstable: lower time.safety (or time.dt), or lower contact.kn / kt";
  if (const int i = non_finite_body(w); i >= 0)
    return make(BlowUp::non_finite, w, "body " + std::to_string(i) + " has a NaN or infinite position or velocity", unstable);
  const Bodies& b = w.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Vec2 x = b.x[i];
    if (x.x() < lim.lo.x() || x.y() < lim.lo.y() || x.x() > lim.hi.x() || x.y() > lim.hi.y()) {
      std::ostringstream o;
      o.precision(4);
      o << "body " << i << " left the box: centre at (" << x.x() << ", " << x.y() << ") m, speed " << b.v[i].norm() << " m/s";
      return make(BlowUp::outside, w, o.str(), "it went through a wall or a grain: " + unstable);
    }
  }
  if (Diagnosis d = deepest_contact(w, lim.max_depth)) return d;
  if (std::isfinite(lim.pe_ref)) {
    const EnergyBalance& e = w.energy();
    const double input = std::max(0.0, lim.pe_ref - e.gravity) + std::max(0.0, e.wall_work);
    if (e.residual() > lim.energy_gain * input + lim.energy_floor) {
      std::ostringstream o;
      o.precision(4);
      const int k = fastest_body(w);
      o << e.residual() << " J/m of energy created against " << input << " J/m put in (kinetic " << e.kinetic
        << " J/m; fastest body " << k << " at " << (k >= 0 ? b.v[k].norm() : 0.0) << " m/s)";
      return make(BlowUp::energy, w, o.str(), unstable);
    }
  }
  return {};
}

Diagnosis diagnose_inverted(const World& w, const std::string& what) {
  return make(BlowUp::inverted, w, what,
              "refine grains.soft.node_spacing, add grains.soft.damping, or lower time.safety");
}

}  // namespace sg
