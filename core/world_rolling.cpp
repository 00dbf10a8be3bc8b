// Rolling resistance of pairs with a rigid disk (contact/rolling_resistance.hpp)
// and the work of external body loads: the World's side (geometry, inertia,
// torques, energy terms).
//
// Which pairs: a rigid disk against a rigid disk, a polygon or a wall. The
// effective rolling radius is R_a R_b / (R_a + R_b) for two disks and the
// disk's radius against a polygon face or a wall (a flat partner). Soft (EFG)
// grains roll by deforming: no rolling spring with them.
#include "core/world.hpp"

#include "contact/rolling_resistance.hpp"

#include <algorithm>
#include <cmath>

namespace sg {

// Sets the pair's rolling moment (added to the bodies by apply_pair_forces)
// and its spring; writes only the pair.
void World::rolling_resistance(PairState& p, const ContactParams& cp, const TangentSpring* old, ContactEnergy& e) const {
  const int a = p.id.a;
  const bool wall = p.id.b < 0;
  // Disk radius, 0 for a polygon or a wall, -1 for a soft grain.
  auto radius = [&](int i) { return soft_of_[i] >= 0 ? -1.0 : shapes_[bodies_.shape[i]].disk_radius; };
  const double ra = radius(a), rb = wall ? 0.0 : radius(p.id.b);
  const bool applies = cp.rolling_mu > 0 && !p.points.empty() && ra >= 0 && rb >= 0 && (ra > 0 || rb > 0);
  if (!applies) {
    if (old) e.friction += old->et;  // released: its energy is lost
    return;
  }
  const double R = ra > 0 && rb > 0 ? ra * rb / (ra + rb) : std::max(ra, rb);
  double area = 0, len = 0;
  for (const ContactPoint& c : p.points) area += c.area, len += c.length;
  const double Ia = bodies_.inertia[a];
  const double I_eff = wall ? Ia : Ia * bodies_.inertia[p.id.b] / (Ia + bodies_.inertia[p.id.b]);
  RollingInput in;
  in.k_r = cp.kt * len * R * R;
  in.limit = cp.rolling_mu * R * std::max(cp.kn * area, 0.0);
  in.c_r = 2 * cp.rolling_damping * std::sqrt(I_eff * in.k_r);
  in.omega = bodies_.omega[a] - (wall ? 0.0 : bodies_.omega[p.id.b]);
  in.dt = dt_;
  double theta = old ? old->xi.x() : 0.0, energy = 0;
  const RollingResult r = rolling_moment(in, theta, energy);
  e.friction -= energy - (old ? old->et : 0.0);  // friction = -(work of M_s) - (change of spring energy)
  e.rolling += energy;
  p.rolling = true;
  p.roll_spring = r.spring;
  p.roll_dashpot = r.dashpot;
  p.roll_omega = in.omega;
  p.springs.push_back({-1, 2, Vec2(theta, 0), energy});
}

// Work over the step with the rotation rate averaged over v_{n-1/2} and
// v_{n+1/2}, as for the contact forces (contact_law.hpp). Runs after the
// integration.
void World::rolling_and_load_work(double& damping, double& friction) {
  for (const PairState& p : pairs_) {
    if (!p.rolling) continue;
    const double w_new = bodies_.omega[p.id.a] - (p.id.b < 0 ? 0.0 : bodies_.omega[p.id.b]);
    const double mean = 0.5 * (p.roll_omega + w_new);
    damping -= p.roll_dashpot * mean * dt_;
    friction -= p.roll_spring * mean * dt_;
  }
  for (const BodyLoad& l : loads_) {
    const int i = l.body;
    energy_.wall_work += (l.force.dot(0.5 * (l.v_old + bodies_.v[i])) + l.torque * 0.5 * (l.w_old + bodies_.omega[i])) * dt_;
  }
}

// Bound on the rotational stiffness the rolling springs add to body i,
// 2 x k_t L R^2 / I (the factor 2 for a partner turning against it), with L
// the contact length of the translational bound and R the disk's radius (a
// polygon: the largest disk radius of the world, its partners).
double World::disk_rolling_w2(int i, double kt_len) const {
  double R = shapes_[bodies_.shape[i]].disk_radius;
  if (!(R > 0))
    for (const RigidShape& s : shapes_) R = std::max(R, s.disk_radius);
  return 2 * kt_len * R * R / bodies_.inertia[i];
}

}  // namespace sg
