// Soft (EFG) grains in the World: setup, the ring that contact sees, contact
// forces carried to the nodal parameters, internal forces, integration.
//
// A soft body's nodes are integrated like point masses (leapfrog, lumped
// mass); the boundary points that contact sees are x_b = sum_I phi_I(X_b) p_I,
// and a contact force F_b at a ring point goes to the nodes as
// f_I = phi_I(X_b) F_b, the transpose of that map, so contact does the same
// work on both sides and the penalty forces stay conservative.
//
// Where another body's node presses into a soft outline, the reaction acts
// on the nearest edge of the ring, split (1 - t, t) between its end points
// (the derivative of the node's distance to that edge with respect to the
// edge's end points).
//
// Contact damping of a pair with a soft side uses the effective mass of the
// soft ring points in contact (SoftModel::ring_mass) in place of the grain's
// mass: a dashpot tuned to the whole grain would act on boundary points that
// weigh a few grams per metre, overdamp them and go unstable at the stable
// step. The damping ratio then means the ratio of the local contact mode.
#include "core/team.hpp"
#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sg {

int World::add_soft_shape(const std::string& name, const geom::Contour& outline, const mf::SoftMaterial& mat,
                          const mf::SoftSettings& s) {
  SoftShape sh;
  sh.name = name;
  sh.model = std::make_shared<const mf::SoftModel>(outline, mat, s);
  const geom::Contour& ring = sh.model->ring_reference();
  const double inner = 2 * sh.model->area() / geom::perimeter(ring);
  sh.reach = std::max(settings_.reach_fraction * inner, 2 * s.spacing);
  soft_shapes_.push_back(std::move(sh));
  return static_cast<int>(soft_shapes_.size() - 1);
}

int World::add_soft_body(int shape, int material, Vec2 x, double theta) {
  const mf::SoftModel& m = *soft_shapes_.at(shape).model;
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw std::invalid_argument("soft body: unknown material index");
  const double c = std::cos(theta), sn = std::sin(theta);
  const int k = static_cast<int>(soft_.size());
  soft_.body.push_back(static_cast<int>(bodies_.size()));
  soft_.shape.push_back(shape);
  double inertia = 0;
  for (int i = 0; i < m.nodes(); ++i) {
    const Vec2 X = m.reference()[i];
    soft_.p.emplace_back(c * X.x() - sn * X.y() + x.x(), sn * X.x() + c * X.y() + x.y());
    soft_.v.emplace_back(0, 0);
    soft_.f.emplace_back(0, 0);
    soft_.m.push_back(m.mass()[i]);
    soft_.ms.push_back(m.mass()[i] * settings_.mass_scaling);
    inertia += m.mass()[i] * X.squaredNorm();
  }
  soft_.node_start.push_back(static_cast<int>(soft_.p.size()));
  soft_.fb.resize(soft_.p.size(), Vec2(0, 0));
  if (m.material().maxwell.on())  // fresh points: relaxed at the first step (maxwell.hpp)
    soft_.maxwell.resize(soft_.maxwell.size() + mf::maxwell_state_size * static_cast<std::size_t>(m.quadrature_points()), 0.0);
  soft_.maxwell_start.push_back(soft_.maxwell.size());
  bodies_.kind.push_back(BodyKind::soft);
  bodies_.shape.push_back(shape);
  bodies_.material.push_back(material);
  bodies_.x.push_back(x);
  bodies_.v.emplace_back(0, 0);
  bodies_.f.emplace_back(0, 0);
  bodies_.theta.push_back(0);  // the nodes carry the orientation
  bodies_.omega.push_back(0);
  bodies_.torque.push_back(0);
  bodies_.mass.push_back(m.total_mass());
  bodies_.inertia.push_back(inertia);
  node_start_.push_back(node_start_.back() + m.boundary_count());
  soft_of_.push_back(k);
  return static_cast<int>(bodies_.size() - 1);
}

// Bodies are independent (each writes its own ring, box and query).
void World::update_soft_contours() {
  const std::ptrdiff_t ns = static_cast<std::ptrdiff_t>(soft_.size());
  auto contour = [this](std::ptrdiff_t k) {
    const int i = soft_.body[k];
    const SoftShape& sh = soft_shapes_[soft_.shape[k]];
    const int n0 = soft_.node_start[k];
    Vec2* ring = &node_world_[node_start_[i]];
    sh.model->interpolate_ring(&soft_.p[n0], ring);
    Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (int b = 0; b < node_count(i); ++b) {
      lo = lo.cwiseMin(ring[b]);
      hi = hi.cwiseMax(ring[b]);
    }
    boxes_[i] = {lo, hi};
    if (soft_query_needed_[k]) build_soft_query(static_cast<int>(k));
    else soft_query_stale_[k] = 1;
  };
  if (team_worthwhile(ns > 8)) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t k = 0; k < ns; ++k) contour(k);
  } else {
    for (std::ptrdiff_t k = 0; k < ns; ++k) contour(k);
  }
}

void World::build_soft_query(int k) {
  const int i = soft_.body[k];
  const SoftShape& sh = soft_shapes_[soft_.shape[k]];
  soft_.query[k].assign(&node_world_[node_start_[i]], node_count(i), sh.reach,
                        settings_.smooth_fraction * sh.model->spacing(), false);
  soft_query_stale_[k] = 0;
}

Vec2 World::ring_point_velocity(int i, const ContactPoint& c, bool from) const {
  const Vec2* v = &node_v_[node_start_[i]];
  if (from) return v[c.node];
  const int n = node_count(i);
  return (1 - c.t) * v[c.edge] + c.t * v[(c.edge + 1) % n];
}

void World::ring_apply_force(int i, const ContactPoint& c, bool from, const Vec2& F) {
  Vec2* f = &node_f_[node_start_[i]];
  if (from) {
    f[c.node] += F;
    return;
  }
  const int n = node_count(i);
  f[c.edge] += (1 - c.t) * F;
  f[(c.edge + 1) % n] += c.t * F;
}

// Mass of the ring points of soft body i that the pair's points touch (each
// ring point once, with the weight of its share: 1 for its own node, 1 - t
// and t for the ends of an edge pressed by the other body), times the mass
// scaling (a rigid body's is its mass: World::contact_mass).
double World::ring_contact_mass(int i, const std::vector<ContactPoint>& pts, int own_pass) const {
  const mf::SoftModel& m = soft_model(i);
  const int n = node_count(i);
  thread_local std::vector<double> share;
  share.assign(n, 0.0);
  for (const ContactPoint& c : pts) {
    if (c.length <= 0) continue;
    if (c.pass == own_pass) {
      share[c.node] = 1;
    } else if (c.edge >= 0) {
      share[c.edge] = std::max(share[c.edge], 1 - c.t);
      share[(c.edge + 1) % n] = std::max(share[(c.edge + 1) % n], c.t);
    }
  }
  double mass = 0;
  for (int b = 0; b < n; ++b) mass += share[b] * m.ring_mass()[b];
  if (mass <= 0) mass = *std::min_element(m.ring_mass().begin(), m.ring_mass().end());
  return mass * settings_.mass_scaling;
}

void World::update_ring_velocities() {
  for (std::size_t k = 0; k < soft_.size(); ++k) {
    const int i = soft_.body[k];
    soft_shapes_[soft_.shape[k]].model->interpolate_ring(&soft_.v[soft_.node_start[k]], &node_v_[node_start_[i]]);
  }
}

// Work of the dashpot and sliding forces of every point over the step, with
// the relative velocity averaged over v_{n-1/2} and v_{n+1/2}
// (contact_law.hpp). Runs after the integration.
void World::account_contact_work() {
  update_ring_velocities();  // v_{n+1/2} at the ring points
  double damping = 0, friction = 0;
  for (const PairState& p : pairs_) {
    const bool wall = p.id.b < 0;
    const int a = p.id.a, b = wall ? -(p.id.b + 1) : p.id.b;
    for (const ContactPoint& c : p.points) {
      if (c.length <= 0) continue;
      Vec2 v = point_velocity(a, c, c.pass == 0, true);
      v -= wall ? walls_[b].velocity : point_velocity(b, c, c.pass == 1, true);
      const Vec2 mean = 0.5 * (c.vrel + v);
      damping -= c.fd.dot(mean) * dt_;
      friction -= c.fs.dot(mean) * dt_;
    }
  }
  rolling_and_load_work(damping, friction);
  energy_.damping += damping;
  energy_.friction += friction;
}

// Bodies are independent: threads take whole batches of bodies (groups of
// mf::kernel_lanes bodies of one shape, whose forces the kernel computes in
// one sweep over the shared tables; the rest of each shape one padded batch,
// or one body alone, soft_batches). A
// body's forces and energy are the same bits in a batch or alone
// (meshfree/soft_kernel.hpp), so every result is the same for any thread
// count. An inverted body is reported after the loop, the one with the
// lowest index first (exceptions must not leave an OpenMP region).
void World::soft_internal_forces() {
  const int ns = static_cast<int>(soft_.size());
  soft_energy_.assign(ns, 0.0);
  branch_energy_.assign(ns, 0.0);
  std::vector<std::string> errors(ns);
  // The grouping depends only on which soft bodies there are: built once.
  if (soft_batch_bodies_ != soft_.size()) {
    soft_batches_ = soft_batches();
    soft_batch_bodies_ = soft_.size();
  }
  const std::vector<SoftBatch>& batches = soft_batches_;
  const int nb = static_cast<int>(batches.size());
  auto batch = [&](int t) {
    const SoftBatch& b = batches[t];
    try {
      soft_batch_forces(b);
    } catch (const mf::InvertedPoint& e) {
      const int k = b.k[e.lane < b.lanes ? e.lane : 0];  // a padding lane copies lane 0
      errors[k] = "soft body " + std::to_string(soft_.body[k]) + ", step " + std::to_string(step_) + ": " + e.what();
      return;
    }
    for (int l = 0; l < b.lanes; ++l) {
      const int k = b.k[l], i = soft_.body[k], n0 = soft_.node_start[k];
      Vec2* f = &soft_.f[n0];
      for (int j = 0; j < soft_.node_start[k + 1] - n0; ++j) f[j] = -f[j];
      soft_model(i).spread_ring_forces(&node_f_[node_start_[i]], f);
    }
  };
  if (team_worthwhile(nb > 1)) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int t = 0; t < nb; ++t) batch(t);
  } else {
    for (int t = 0; t < nb; ++t) batch(t);
  }
  double elastic = 0, branch = 0;
  for (int k = 0; k < ns; ++k) {
    if (!errors[k].empty()) throw std::domain_error(errors[k]);
    elastic += soft_energy_[k];
    branch += branch_energy_[k];
  }
  energy_.elastic = elastic + branch;  // the Maxwell springs store energy too
}

// Soft bodies in groups of mf::kernel_lanes of one shape, in index order;
// what is left of each shape is one partial group (padded in
// soft_batch_forces), or a single body.
std::vector<World::SoftBatch> World::soft_batches() const {
  std::vector<std::vector<int>> by_shape(soft_shapes_.size());
  for (int k = 0; k < static_cast<int>(soft_.size()); ++k) by_shape[soft_.shape[k]].push_back(k);
  std::vector<SoftBatch> out;
  for (const std::vector<int>& ks : by_shape) {
    std::size_t j = 0;
    for (; j + mf::kernel_lanes <= ks.size(); j += mf::kernel_lanes) {
      SoftBatch b;
      b.lanes = mf::kernel_lanes;
      for (int l = 0; l < b.lanes; ++l) b.k[l] = ks[j + l];
      out.push_back(b);
    }
    if (j < ks.size()) {
      SoftBatch b;
      b.lanes = static_cast<int>(ks.size() - j);
      for (int l = 0; l < b.lanes; ++l) b.k[l] = ks[j + l];
      out.push_back(b);
    }
  }
  return out;
}

// Internal forces of one batch into soft_.f, energies into soft_energy_ and
// branch_energy_. A partial batch of two or more bodies is filled up with
// copies of its first body (positions shared, forces and Maxwell state into
// scratch): one batched sweep costs about two single-body calls, and a lane's
// bits do not depend on its neighbours (meshfree/soft_kernel.hpp).
void World::soft_batch_forces(const SoftBatch& b) {
  constexpr int L = mf::kernel_lanes;
  const mf::SoftModel& m = *soft_shapes_[soft_.shape[b.k[0]]].model;
  const bool maxwell = soft_.maxwell_start[b.k[0] + 1] > soft_.maxwell_start[b.k[0]];
  const Vec2* p[L];
  Vec2* f[L];
  mf::MaxwellStep mx[L];
  mf::MaxwellStep* mxp[L] = {};
  double e[L] = {};
  for (int l = 0; l < b.lanes; ++l) {
    const int k = b.k[l], n0 = soft_.node_start[k];
    p[l] = &soft_.p[n0];
    f[l] = &soft_.f[n0];
    if (maxwell) {
      mx[l] = mf::MaxwellStep{&soft_.maxwell[soft_.maxwell_start[k]], dt_, &soft_.fb[n0], 0};
      mxp[l] = &mx[l];
    }
  }
  if (b.lanes == 1) {
    e[0] = m.internal_forces(p[0], f[0], mxp[0]);
  } else {
    thread_local std::vector<Vec2> pad_f, pad_fb;
    thread_local std::vector<double> pad_state;
    const int k0 = b.k[0], nodes = soft_.node_start[k0 + 1] - soft_.node_start[k0];
    const std::size_t states = soft_.maxwell_start[k0 + 1] - soft_.maxwell_start[k0];
    pad_f.resize(static_cast<std::size_t>(nodes) * L);
    pad_fb.resize(maxwell ? static_cast<std::size_t>(nodes) * L : 0);
    pad_state.resize(states * L);
    for (int l = b.lanes; l < L; ++l) {
      p[l] = p[0];
      f[l] = &pad_f[static_cast<std::size_t>(nodes) * l];
      if (maxwell) {
        double* st = &pad_state[states * l];
        std::copy_n(&soft_.maxwell[soft_.maxwell_start[k0]], states, st);
        mx[l] = mf::MaxwellStep{st, dt_, &pad_fb[static_cast<std::size_t>(nodes) * l], 0};
        mxp[l] = &mx[l];
      }
    }
    m.internal_forces_batch(p, f, e, mxp);
  }
  for (int l = 0; l < b.lanes; ++l) {
    soft_energy_[b.k[l]] = e[l];
    if (maxwell) branch_energy_[b.k[l]] = mx[l].energy;
  }
}

// Leapfrog for the nodes, with the mass-proportional damping of the
// deformation (velocity relative to the grain's rigid motion of the last
// step) and its dissipation measured as for the contact dashpots.
//
// Selective mass scaling (settings_.selective_mass_scaling, s =
// mass_scaling > 1): the scaled mass matrix is M_s = M (Pi + s (1 - Pi)),
// Pi the M-orthogonal projection on the grain's rigid modes (translation and
// the rotation about its centre of mass), so only the deformation modes are
// s times heavier (the idea of Olovsson, Simonsson & Unosson 2005, with the
// rigid modes as the kept subspace). Its inverse gives the node accelerations
//   a_j = a_r(x_j) + (f_j / m_j - a_r(x_j)) / s,
// a_r the rigid acceleration the forces give the grain with its true mass M
// and inertia I: gravity gives g exactly, the grain falls, turns and carries
// momentum as one of its true mass, and the highest (deformation)
// frequencies drop by sqrt(s). The kinetic energy is 1/2 v.M_s.v: the
// uniformly scaled sum less (s - 1) times the rigid part.
void World::integrate_soft(double& ke, double& pe, double& unbalanced, double& weight, double& vmax) {
  const Vec2 g = settings_.gravity;
  const double alpha = settings_.soft_damping, s = settings_.mass_scaling;
  const bool selective = settings_.selective_mass_scaling && s > 1;
  double dissipated = 0, branch_work = 0, branch = 0;
  for (std::size_t k = 0; k < soft_.size(); ++k) {
    const bool maxwell = soft_.maxwell_start[k + 1] > soft_.maxwell_start[k];
    if (maxwell) branch += branch_energy_[k];
    const int i = soft_.body[k];
    const Vec2 xc = bodies_.x[i], vc = bodies_.v[i];
    const double wc = bodies_.omega[i];
    const RigidPart rp = selective ? rigid_part(static_cast<int>(k)) : RigidPart{};
    Vec2 net(0, 0), p_old(0, 0), p_new(0, 0);
    double l_old = 0, l_new = 0;
    for (int j = soft_.node_start[k]; j < soft_.node_start[k + 1]; ++j) {
      const double m = soft_.m[j], ms = soft_.ms[j];
      Vec2 fd(0, 0);
      if (alpha > 0) {
        const Vec2 r = soft_.p[j] - xc;
        fd = -alpha * ms * (soft_.v[j] - vc - wc * Vec2(-r.y(), r.x()));
      }
      const Vec2 f = soft_.f[j] + m * g;
      const Vec2 r = soft_.p[j] - rp.xc;
      // Uniform: the expression of the builds before the selective kind, so
      // its results stay the same bit for bit.
      Vec2 v_new = soft_.v[j] + dt_ * (f + fd) / ms;
      if (selective) {  // g + (1 - 1/s) a_r + (f_j + fd_j) / (s m_j): fd has no rigid part
        const Vec2 ar = rp.a + rp.alpha * Vec2(-r.y(), r.x());
        v_new = soft_.v[j] + dt_ * (g + (1 - 1 / s) * ar + (soft_.f[j] + fd) / ms);
      }
      dissipated -= 0.5 * fd.dot(soft_.v[j] + v_new) * dt_;  // work over the step (contact_law.hpp)
      if (maxwell) branch_work += 0.5 * soft_.fb[j].dot(soft_.v[j] + v_new) * dt_;  // done on the branch
      ke += 0.5 * ms * soft_.v[j].dot(v_new);
      if (selective) {
        p_old += m * soft_.v[j], p_new += m * v_new;
        l_old += m * (r.x() * soft_.v[j].y() - r.y() * soft_.v[j].x());
        l_new += m * (r.x() * v_new.y() - r.y() * v_new.x());
      }
      pe -= m * g.dot(soft_.p[j]);
      net += f;
      soft_.v[j] = v_new;
      soft_.p[j] += dt_ * v_new;
      vmax = std::max(vmax, v_new.norm());
    }
    if (selective) ke -= 0.5 * (s - 1) * (p_old.dot(p_new) / rp.mass + l_old * l_new / rp.inertia);
    unbalanced += net.norm();
    weight += bodies_.mass[i] * g.norm();
    summarise_soft(static_cast<int>(k));
  }
  energy_.damping += dissipated;
  if (!soft_.maxwell.empty()) {  // Maxwell dashpots: work on the branches less what they store
    energy_.damping += branch_work - (branch - branch_prev_);
    branch_prev_ = branch;
  }
}

// The rigid acceleration that soft body k's contact and internal forces
// (without gravity, whose share is g exactly) give it with its true mass and
// inertia about its present centre of mass.
World::RigidPart World::rigid_part(int k) const {
  const int a = soft_.node_start[k], b = soft_.node_start[k + 1];
  RigidPart rp;
  Vec2 mx(0, 0), F(0, 0);
  for (int j = a; j < b; ++j) rp.mass += soft_.m[j], mx += soft_.m[j] * soft_.p[j], F += soft_.f[j];
  rp.xc = mx / rp.mass;
  double torque = 0;
  for (int j = a; j < b; ++j) {
    const Vec2 r = soft_.p[j] - rp.xc;
    torque += r.x() * soft_.f[j].y() - r.y() * soft_.f[j].x();
    rp.inertia += soft_.m[j] * r.squaredNorm();
  }
  rp.a = F / rp.mass;
  rp.alpha = torque / rp.inertia;
  return rp;
}

// Centre of mass, mean velocity and mean spin of soft body k (true masses).
void World::summarise_soft(int k) {
  const int i = soft_.body[k];
  const int a = soft_.node_start[k], b = soft_.node_start[k + 1];
  double M = 0;
  Vec2 x(0, 0), v(0, 0);
  for (int j = a; j < b; ++j) {
    M += soft_.m[j];
    x += soft_.m[j] * soft_.p[j];
    v += soft_.m[j] * soft_.v[j];
  }
  x /= M;
  v /= M;
  double L = 0, I = 0;
  for (int j = a; j < b; ++j) {
    const Vec2 r = soft_.p[j] - x, dv = soft_.v[j] - v;
    L += soft_.m[j] * (r.x() * dv.y() - r.y() * dv.x());
    I += soft_.m[j] * r.squaredNorm();
  }
  bodies_.x[i] = x;
  bodies_.v[i] = v;
  bodies_.omega[i] = I > 0 ? L / I : 0;
  bodies_.inertia[i] = I;
}

// 1/M + R^2/I [m/kg] of a soft shape in its reference state (R: its farthest
// node from the centre of mass): the rigid modes' share of a unit penalty.
double World::rigid_compliance(const mf::SoftModel& m) {
  double M = 0, I = 0, r2 = 0;
  Vec2 mx(0, 0);
  for (int j = 0; j < m.nodes(); ++j) M += m.mass()[j], mx += m.mass()[j] * m.reference()[j];
  const Vec2 xc = mx / M;
  for (int j = 0; j < m.nodes(); ++j) {
    const double d2 = (m.reference()[j] - xc).squaredNorm();
    I += m.mass()[j] * d2;
    r2 = std::max(r2, d2);
  }
  return 1 / M + r2 / I;
}

// Stable step of the soft bodies: highest eigenvalue of M^-1 (K + K_c) <=
// w_int^2 + lambda_max(M^-1 K_c) (Weyl), K_c the penalty of every ring point
// counted four times (both passes, and a partner moving against it), over
// the mass scaling; damping by the local contact ratio (see the top) plus
// the internal damping alpha / (2 w).
double World::soft_stable_dt(DtLimit& lim) const {
  double best = INFINITY;
  const std::size_t nm = materials_.size();
  for (std::size_t k = 0; k < soft_.size(); ++k) {
    const int i = soft_.body[k];
    const mf::SoftModel& m = *soft_shapes_[soft_.shape[k]].model;
    double kmax = 0, zeta = 0;
    for (std::size_t j = 0; j < nm; ++j) {
      const ContactParams& p = contact(bodies_.material[i], static_cast<int>(j));
      kmax = std::max({kmax, p.kn, p.kt});
      zeta = std::max(zeta, p.damping_ratio);
    }
    const double w_int = m.max_frequency(), s = settings_.mass_scaling;
    double w2 = (w_int * w_int + 4 * m.contact_eigen_bound(kmax)) / s;
    if (settings_.selective_mass_scaling && s > 1) {  // plus the rigid modes' share:
      // M_s^-1 = M^-1/2 Q^2 M^-1/2, Q = Pi + (1 - Pi) / sqrt(s) (see
      // integrate_soft). The internal stiffness has the rigid modes in its
      // null space: w_int^2 / s. For the penalty, x = Q u splits into a
      // rigid part a = Pi u and a scaled rest b = (1 - Pi) u / sqrt(s), and
      // x' K x <= (|a|_K + |b|_K)^2 <= lambda_rigid + lambda_c / s over unit u
      // (Cauchy-Schwarz twice). lambda_rigid <= the trace over the three rigid
      // modes, K_ring (1/M + R^2/I) with K_ring the penalty of the whole ring
      // counted four times as above: the bound compute_stable_dt gives a
      // rigid body of the rubber's mass, so the grain's step tends to that
      // of a rigid rubber disc as s grows.
      const double ring = kmax * std::accumulate(m.ring_tributary().begin(), m.ring_tributary().end(), 0.0);
      w2 += 4 * ring * rigid_compliance(m);
    }
    const double w = std::sqrt(w2);
    const double z = std::sqrt(2.0) * zeta + settings_.soft_damping / (2 * w);
    const double dt = 2 / w * (std::sqrt(1 + z * z) - z);
    if (dt < best) lim = {i, kmax, bodies_.mass[i], w};
    best = std::min(best, dt);
  }
  return best;
}

// Energy stored in every Maxwell branch [J/m], from the saved state alone
// (a restored run needs it as the last step's value for the dissipation).
double World::branch_energy_of_state() const {
  double e = 0;
  for (std::size_t k = 0; k < soft_.size(); ++k) {
    if (soft_.maxwell_start[k + 1] == soft_.maxwell_start[k]) continue;
    const mf::SoftModel& m = *soft_shapes_[soft_.shape[k]].model;
    const double* st = &soft_.maxwell[soft_.maxwell_start[k]];
    for (int q = 0; q < m.quadrature_points(); ++q)
      e += m.tables().w[q] * mf::maxwell_energy(m.material().maxwell, m.law().mu, st + mf::maxwell_state_size * q);
  }
  return e;
}

}  // namespace sg
