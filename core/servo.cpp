#include "core/servo.hpp"

#include <algorithm>
#include <cmath>

namespace sg {

double servo_speed(double sigma, double target, double length, const WallResponse& r, double dt,
                   const ServoGains& g, double& v_integral) {
  const double error = target - sigma;  // [Pa] > 0: push harder, move towards the grains
  if (!(r.k > 0)) return std::copysign(g.max_speed, error);  // no contact: close (or open) at the cap
  const double kdt = r.k * dt, den = kdt + r.c;                // [Pa s]
  const double v = r.hold + g.relaxation * length * error / den + kdt / den * v_integral;
  const double approach = v - r.u;  // [m/s] relative to the grains: what the cap bounds
  // Conditional integration: while the cap binds (the approach of a consolidation) the
  // integral would wind up and overshoot once the contacts take the load.
  if (g.integral_ratio > 0 && std::abs(approach) < g.max_speed) {
    const double v_p = g.relaxation * length * error / kdt;  // [m/s] the stiffness gain's speed
    v_integral = std::clamp(v_integral + g.relaxation / g.integral_ratio * v_p, -g.max_speed, g.max_speed);
  }
  return r.u + std::clamp(approach, -g.max_speed, g.max_speed);
}

double wall_normal_stress(const Wall& w) { return -w.force.dot(w.normal) / w.servo.length; }

namespace {
// Normal speed [m/s] along n of grain i at contact point c after this step's
// integration (v_{n+1/2}: the speed it moves with while the wall moves). A
// rigid body's is exact (its centre has moved by dt v: the lever arm is taken
// from the old one); a soft grain's ring velocities are private to the World:
// its speed at the point from this step's contact (v_{n-1/2}), one step old.
double grain_speed(const World& w, int i, const ContactPoint& c, const Wall& wall) {
  const Vec2 n = wall.normal;
  if (w.soft_index(i) >= 0) return (c.vrel + wall.velocity).dot(n);
  const Bodies& b = w.bodies();
  const Vec2 r = c.point - (b.x[i] - w.dt() * b.v[i]);
  return (b.v[i] + b.omega[i] * Vec2(-r.y(), r.x())).dot(n);
}

// [m/s] mass-weighted mean velocity of every grain: the sample's centre of mass.
Vec2 sample_velocity(const World& w) {
  const Bodies& b = w.bodies();
  Vec2 p(0, 0);
  double m = 0;
  for (std::size_t i = 0; i < b.size(); ++i) p += b.mass[i] * b.v[i], m += b.mass[i];
  return m > 0 ? Vec2(p / m) : Vec2(0, 0);
}

// Sums over a wall's grains; finished into a WallResponse by respond().
struct ResponseSums {
  double k = 0, c = 0;  // [Pa], [Pa s]
  double ku = 0;        // [Pa m/s] sum of k_g u_g
  double c_hold = 0;    // [Pa m/s] sum of c_g (u_g + w_g,prev)
};

// u_ref [m/s]: the speed along the wall's normal that is not followed (the
// sample's drift, or 0 where a prescribed wall holds the sample's place).
WallResponse respond(const ResponseSums& s, double dt, double u_ref) {
  if (!(s.k > 0)) return {};
  const double u = s.ku / s.k - u_ref;
  return {s.k, s.c, u, (s.k * dt * u + s.c_hold - s.c * u_ref) / (s.k * dt + s.c)};
}

// Whether a wall that is not in servo (fixed or prescribed) touches the grains
// with a normal within 60 degrees of n (|n_j . n| > 1/2): it then holds the
// sample's place along n, and the servo may follow the grains' full speed.
bool placed_along(const World& w, const std::vector<ResponseSums>& sums, const Vec2& n) {
  for (std::size_t j = 0; j < sums.size(); ++j)
    if (!w.walls()[j].servo.active && sums[j].k > 0 && std::abs(w.walls()[j].normal.dot(n)) > 0.5) return true;
  return false;
}
}  // namespace

std::vector<WallResponse> wall_response(const World& w) {
  std::vector<ResponseSums> sums(w.walls().size());
  for (const PairState& p : w.pairs()) {
    if (p.id.b >= 0 || p.points.empty()) continue;
    const int wall = -(p.id.b + 1);
    const Wall& wl = w.walls()[wall];
    const Vec2 n = wl.normal;
    const ContactParams& cp = w.contact(w.bodies().material[p.id.a], wl.material);
    double k = 0, ku = 0, kw = 0;
    for (const ContactPoint& c : p.points) {
      if (!(c.depth > 0)) continue;
      const double ki = cp.kn * c.length;
      k += ki;
      ku += ki * grain_speed(w, p.id.a, c, wl);  // away from the wall
      kw += ki * -c.vrel.dot(n);  // the wall's approach speed at the last step (vrel: grain minus wall)
    }
    if (!(k > 0)) continue;
    const double c = 2 * cp.damping_ratio * std::sqrt(w.bodies().mass[p.id.a] * k);
    ResponseSums& s = sums[wall];
    s.k += k, s.c += c, s.ku += ku;
    s.c_hold += c * (ku + kw) / k;
  }
  const Vec2 v_cm = sample_velocity(w);
  std::vector<WallResponse> r(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) {
    const Vec2 n = w.walls()[i].normal;
    r[i] = respond(sums[i], w.dt(), placed_along(w, sums, n) ? 0.0 : v_cm.dot(n));
  }
  return r;
}

void apply_servos(World& w) {
  bool any = false;
  for (const Wall& wl : w.walls()) any = any || wl.servo.active;
  if (!any) return;
  const std::vector<WallResponse> resp = wall_response(w);
  for (std::size_t i = 0; i < w.walls().size(); ++i) {
    Wall& wl = w.walls()[i];
    WallServo& s = wl.servo;
    if (!s.active) continue;
    const double v = servo_speed(wall_normal_stress(wl), s.stress, s.length, resp[i], w.dt(),
                                 {s.relaxation, s.max_speed, s.integral_ratio}, s.v_integral);
    s.capped = std::abs(v - resp[i].u) >= s.max_speed;
    wl.velocity = v * wl.normal;
  }
}

}  // namespace sg
