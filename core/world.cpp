#include "core/world.hpp"

#include "core/servo.hpp"
#include "core/team.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sg {

World::World(WorldSettings s) : settings_(s) {}

int World::add_material(const Material& m) {
  if (!(m.density > 0)) throw std::invalid_argument("material " + m.name + ": density must be > 0");
  materials_.push_back(m);
  const std::size_t n = materials_.size();
  std::vector<ContactParams> t(n * n);
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (std::size_t j = 0; j + 1 < n; ++j) t[i * n + j] = table_[i * (n - 1) + j];
  table_ = std::move(t);
  return static_cast<int>(n - 1);
}

void World::set_contact(int a, int b, const ContactParams& p) {
  const std::size_t n = materials_.size();
  table_[a * n + b] = p;
  table_[b * n + a] = p;
}

void World::add_load(int body, Vec2 force, double torque) {
  if (body < 0 || body >= static_cast<int>(bodies_.size()) || soft_of_[body] >= 0)
    throw std::invalid_argument("add_load: body " + std::to_string(body) + " is not a rigid body");
  loads_.push_back({body, force, torque, {0, 0}, 0});
}

const ContactParams& World::contact(int a, int b) const { return table_[a * materials_.size() + b]; }

int World::add_polygon_shape(const std::string& name, const geom::Contour& outline_in) {
  if (!geom::is_simple(outline_in)) throw std::invalid_argument("shape " + name + ": outline is not simple");
  RigidShape s;
  s.name = name;
  const geom::Contour ccw = geom::counterclockwise(outline_in);
  const geom::PolygonProps props = geom::polygon_props(ccw);
  for (const Vec2& v : ccw) s.outline.push_back(v - props.centroid);
  s.area = props.area;
  s.polar = props.polar();
  s.perimeter = geom::perimeter(s.outline);
  for (const Vec2& v : s.outline) s.bound_radius = std::max(s.bound_radius, v.norm());
  s.contour = geom::discretise(s.outline, settings_.node_spacing);
  // 2A/P is the inradius of any tangential polygon and a fair size scale for
  // the others: it bounds how deep a penetration can still be resolved.
  const double inner = 2 * s.area / s.perimeter;
  // The reach must also cover the outside neighbours of penetrating nodes
  // (one node spacing away), or their energy share would switch off.
  const double reach = std::max(settings_.reach_fraction * inner, 2 * settings_.node_spacing);
  s.query = ShapeQuery(s.outline, reach,
                       settings_.smooth_fraction * settings_.node_spacing);
  shapes_.push_back(std::move(s));
  return static_cast<int>(shapes_.size() - 1);
}

int World::add_disk_shape(double radius) {
  if (!(radius > 0)) throw std::invalid_argument("disk radius must be > 0");
  RigidShape s;
  s.name = "disk";
  s.disk_radius = radius;
  const int n = std::max(12, static_cast<int>(std::ceil(2 * std::numbers::pi * radius / settings_.node_spacing)));
  s.outline = geom::circle_polygon(radius, n);
  s.contour = geom::discretise(s.outline, settings_.node_spacing);
  s.area = std::numbers::pi * radius * radius;
  s.polar = 0.5 * s.area * radius * radius;
  s.perimeter = 2 * std::numbers::pi * radius;
  s.bound_radius = radius;
  shapes_.push_back(std::move(s));
  return static_cast<int>(shapes_.size() - 1);
}

int World::add_body(int shape, int material, Vec2 x, double theta) {
  const RigidShape& s = shapes_.at(shape);
  const double rho = materials_.at(material).density;
  bodies_.kind.push_back(s.disk_radius > 0 ? BodyKind::disk : BodyKind::polygon);
  bodies_.shape.push_back(shape);
  bodies_.material.push_back(material);
  bodies_.x.push_back(x);
  bodies_.v.emplace_back(0, 0);
  bodies_.f.emplace_back(0, 0);
  bodies_.theta.push_back(theta);
  bodies_.omega.push_back(0);
  bodies_.torque.push_back(0);
  bodies_.mass.push_back(rho * s.area);
  bodies_.inertia.push_back(rho * s.polar);
  node_start_.push_back(node_start_.back() + static_cast<int>(s.contour.nodes.size()));
  soft_of_.push_back(-1);
  return static_cast<int>(bodies_.size() - 1);
}

int World::add_wall(const Wall& w) {
  walls_.push_back(w);
  walls_.back().normal = w.normal.normalized();
  return static_cast<int>(walls_.size() - 1);
}

geom::Contour World::outline_world(int i) const {
  if (soft_of_[i] >= 0) return geom::Contour(nodes(i), nodes(i) + node_count(i));
  return geom::transformed(shapes_[bodies_.shape[i]].outline, bodies_.theta[i], bodies_.x[i]);
}

double World::area(int i) const {
  if (soft_of_[i] >= 0) return soft_model(i).area();
  return shapes_[bodies_.shape[i]].area;
}

double World::current_area(int i) const {
  if (soft_of_[i] >= 0) return geom::polygon_props(outline_world(i)).area;
  return area(i);
}

void World::initialise() {
  const std::size_t n = bodies_.size();
  node_world_.resize(node_start_.back());
  node_v_.assign(node_start_.back(), Vec2(0, 0));
  node_f_.assign(node_start_.back(), Vec2(0, 0));
  soft_.query.resize(soft_.size());
  update_ring_velocities();
  boxes_.resize(n);
  cos_.resize(n);
  sin_.resize(n);
  nodes_stale_.assign(n, 0);
  node_x_.assign(n, Vec2(0, 0));
  node_theta_.assign(n, 0.0);
  disk_nodes_needed_.assign(n, 1);  // until the first candidate list says otherwise
  soft_query_needed_.assign(soft_.size(), 1);
  soft_query_stale_.assign(soft_.size(), 0);
  double rmin = INFINITY;
  // A wall catches nodes up to one grain size behind it.
  wall_reach_ = 0;
  for (const RigidShape& s : shapes_) {
    rmin = std::min(rmin, s.bound_radius);
    wall_reach_ = std::max(wall_reach_, s.bound_radius);
  }
  for (const SoftShape& s : soft_shapes_) {
    double r = 0;
    for (const Vec2& X : s.model->ring_reference()) r = std::max(r, X.norm());
    rmin = std::min(rmin, r);
    wall_reach_ = std::max(wall_reach_, r);
  }
  margin_ = settings_.verlet_margin > 0 ? settings_.verlet_margin : 0.15 * (std::isfinite(rmin) ? rmin : 0.01);
  if (settings_.disk_contact_length <= 0) settings_.disk_contact_length = settings_.node_spacing;
  if (settings_.hertz_depth > 0 && !(settings_.hertz_bound_depth > 0))
    throw std::invalid_argument("Hertz contact law: the deepest allowed penetration (hertz_bound_depth) must be > 0");
  dt_bound_ = compute_stable_dt(dt_limit_);
  if (settings_.dt > 0) {
    if (settings_.dt > dt_bound_)
      throw std::invalid_argument("time.dt = " + std::to_string(settings_.dt) +
                                  " s exceeds the stable bound " + std::to_string(dt_bound_) + " s");
    dt_ = settings_.dt;
  } else {
    dt_ = settings_.dt_safety * dt_bound_;
  }
  pairs_.clear();
  ref_x_.clear();  // forces a broad-phase build on the first step
  initialised_ = true;
}

// The highest frequency a body can reach is bounded by its total contact
// stiffness acting at its largest lever arm: omega^2 <= 2 K (1/m + r_b^2/I),
// with K = k_max * (contour length that can touch: twice the perimeter for a
// polygon, whose contacts are seen by both passes; six neighbours for a
// disk) and the factor 2 for the relative motion
// of two equal bodies. Dashpots lower the critical step of the explicit
// scheme to 2/omega (sqrt(1 + zeta^2) - zeta). The bound is rigorous for the
// linear penalty model, so the safety factor only covers nonlinearity.
double World::compute_stable_dt(DtLimit& lim) const {
  double best = INFINITY;
  lim = DtLimit{};
  const std::size_t nm = materials_.size();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (soft_of_[i] >= 0) continue;  // soft_stable_dt
    const RigidShape& s = shapes_[bodies_.shape[i]];
    // Hertz disk contacts: the tangent stiffness at the deepest penetration
    // the run allows (beyond it the blow-up check stops the run), never
    // below the linear k_n the disk's node contacts with polygons keep.
    const double hertz = s.disk_radius > 0 && settings_.hertz_depth > 0
                             ? std::max(1.0, 1.5 * std::sqrt(settings_.hertz_bound_depth / settings_.hertz_depth))
                             : 1.0;
    double k = 0, zeta = 0, kt_roll = 0;
    bool rolling = false;
    for (std::size_t m = 0; m < nm; ++m) {
      const ContactParams& p = contact(bodies_.material[i], static_cast<int>(m));
      k = std::max({k, p.kn * hertz, p.kt});
      zeta = std::max(zeta, p.damping_ratio);
      if (p.rolling_mu > 0) {
        rolling = true;
        kt_roll = std::max(kt_roll, p.kt);
        zeta = std::max(zeta, p.rolling_damping);
      }
    }
    // Polygons: both passes press on the same stretch of contour (own nodes
    // in the neighbour, the neighbour's nodes in this body): 2 x perimeter.
    const double len = s.disk_radius > 0 ? 6 * settings_.disk_contact_length : 2 * s.perimeter;
    const double r = s.bound_radius;
    double w2 = 2 * k * len * (1 / bodies_.mass[i] + r * r / bodies_.inertia[i]);
    if (rolling) w2 += disk_rolling_w2(static_cast<int>(i), kt_roll * len);
    if (w2 <= 0) continue;
    const double dt = 2 / std::sqrt(w2) * (std::sqrt(1 + zeta * zeta) - zeta);
    if (dt < best) lim = {static_cast<int>(i), k, bodies_.mass[i], std::sqrt(w2)};
    best = std::min(best, dt);
  }
  DtLimit soft_lim;
  const double soft_dt = soft_stable_dt(soft_lim);
  if (soft_dt < best) best = soft_dt, lim = soft_lim;
  if (!std::isfinite(best)) best = 1e-4;  // no contacts possible: free flight
  return best;
}

void World::step() {
  if (!initialised_) initialise();
  update_contours();
  broad_phase();
  narrow_phase(true);
  contact_forces();
  internal_forces();
  integrate();
  control();
  time_ += dt_;
  ++step_;
}

WorldHistory World::history() const {
  return {step_, time_, energy_, pairs_, ref_x_, ref_theta_, ref_box_, ref_wall_};
}

void World::restore(WorldHistory h) {
  if (!initialised_) initialise();
  step_ = h.step;
  time_ = h.time;
  energy_ = h.energy;
  pairs_ = std::move(h.pairs);
  for (PairState& p : pairs_) p.points.clear();
  mark_lazy_geometry();
  ref_x_ = std::move(h.ref_x);
  ref_theta_ = std::move(h.ref_theta);
  ref_box_ = std::move(h.ref_box);
  ref_wall_ = std::move(h.ref_wall);
  update_ring_velocities();  // soft ring velocities v_{n-1/2} from the restored nodes
  branch_prev_ = branch_energy_of_state();
}

void World::detect_contacts() {
  if (!initialised_) initialise();
  update_contours();
  broad_phase();
  narrow_phase(false);
}

// --- 1. update_contours: rigid contours from the poses ----------------------
void World::update_contours() {
  StageTimer t(profile_, Stage::update_contours);
  update_soft_contours();
  // Bodies are independent: each writes its own nodes, box and flags.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(bodies_.size());
  auto contour = [this](std::ptrdiff_t i) {
    if (soft_of_[i] >= 0) return;
    const RigidShape& s = shapes_[bodies_.shape[i]];
    node_x_[i] = bodies_.x[i];  // the pose the nodes are placed at, now or on demand
    node_theta_[i] = bodies_.theta[i];
    if (s.disk_radius > 0) {
      boxes_[i] = {bodies_.x[i].array() - s.disk_radius, bodies_.x[i].array() + s.disk_radius};
      if (disk_nodes_needed_[i]) place_nodes(static_cast<int>(i));
      else nodes_stale_[i] = 1;
      return;
    }
    boxes_[i] = place_nodes(static_cast<int>(i));
  };
  if (team_worthwhile(n > 64)) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) contour(i);
  } else {
    for (std::ptrdiff_t i = 0; i < n; ++i) contour(i);
  }
}

Aabb World::place_nodes(int i) const {
  const RigidShape& s = shapes_[bodies_.shape[i]];
  const double c = std::cos(node_theta_[i]), sn = std::sin(node_theta_[i]);
  cos_[i] = c;
  sin_[i] = sn;
  const Vec2 x = node_x_[i];
  Vec2* out = &node_world_[node_start_[i]];
  Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const Vec2& p : s.contour.nodes) {
    *out = Vec2(c * p.x() - sn * p.y() + x.x(), sn * p.x() + c * p.y() + x.y());
    lo = lo.cwiseMin(*out);
    hi = hi.cwiseMax(*out);
    ++out;
  }
  nodes_stale_[i] = 0;
  return {lo, hi};
}

// --- 2. broad_phase: candidate pairs, rebuilt when something moved far ------
bool World::needs_rebuild() const {
  if (ref_x_.size() != bodies_.size() || ref_wall_.size() != walls_.size()) return true;
  const double half = 0.5 * margin_;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (soft_of_[i] >= 0) {  // a deforming outline: its box is what the candidates rest on
      if ((boxes_[i].lo - ref_box_[i].lo).cwiseAbs().maxCoeff() > half ||
          (boxes_[i].hi - ref_box_[i].hi).cwiseAbs().maxCoeff() > half)
        return true;
      continue;
    }
    const double r = shapes_[bodies_.shape[i]].bound_radius;
    if ((bodies_.x[i] - ref_x_[i]).norm() + std::abs(bodies_.theta[i] - ref_theta_[i]) * r > half)
      return true;
  }
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if ((walls_[w].a - ref_wall_[w]).norm() > half) return true;
  return false;
}

void World::rebuild_candidates() {
  std::vector<Aabb> wall_boxes;
  for (const Wall& w : walls_) wall_boxes.push_back({w.a.cwiseMin(w.b), w.a.cwiseMax(w.b)});
  const std::vector<CandidatePair> cand = find_candidates(boxes_, wall_boxes, margin_);
  // Carry the tangential history of pairs that stay candidates (both sorted).
  std::vector<PairState> next(cand.size());
  for (std::size_t k = 0; k < cand.size(); ++k) next[k].id = cand[k];
  // Small maps: match by binary search over the old list sorted by id.
  std::vector<std::size_t> order(pairs_.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return pairs_[x].id < pairs_[y].id; });
  for (PairState& p : next) {
    auto it = std::lower_bound(order.begin(), order.end(), p.id,
                               [&](std::size_t k, const CandidatePair& id) { return pairs_[k].id < id; });
    if (it != order.end() && pairs_[*it].id == p.id) {
      p.springs = std::move(pairs_[*it].springs);
      p.lists = std::move(pairs_[*it].lists);
    }
  }
  pairs_ = std::move(next);
  mark_lazy_geometry();
  // Rings were interpolated in this step's update_contours: a query needed
  // from now on is built from them, as update_contours would have.
  for (std::size_t k = 0; k < soft_.size(); ++k)
    if (soft_query_needed_[k] && soft_query_stale_[k]) build_soft_query(static_cast<int>(k));
  ref_x_ = bodies_.x;
  ref_theta_ = bodies_.theta;
  ref_box_ = boxes_;
  ref_wall_.clear();
  for (const Wall& w : walls_) ref_wall_.push_back(w.a);
}

// What the narrow phase will read of the geometry kept lazily: the nodes of
// disks with a polygon or soft candidate partner (placed now if this step's
// update skipped them), and the outline queries of soft bodies with a body
// candidate partner. Called whenever the candidate list changes (a rebuild,
// a restore).
void World::mark_lazy_geometry() {
  std::fill(disk_nodes_needed_.begin(), disk_nodes_needed_.end(), 0);
  std::fill(soft_query_needed_.begin(), soft_query_needed_.end(), 0);
  for (const PairState& p : pairs_) {
    if (p.id.b < 0) continue;
    if (soft_of_[p.id.a] >= 0) soft_query_needed_[soft_of_[p.id.a]] = 1;
    if (soft_of_[p.id.b] >= 0) soft_query_needed_[soft_of_[p.id.b]] = 1;
    if (is_disk(p.id.a) && !is_disk(p.id.b)) disk_nodes_needed_[p.id.a] = 1;
    if (is_disk(p.id.b) && !is_disk(p.id.a)) disk_nodes_needed_[p.id.b] = 1;
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (disk_nodes_needed_[i] && nodes_stale_[i]) place_nodes(static_cast<int>(i));
}

void World::broad_phase() {
  StageTimer t(profile_, Stage::broad_phase);
  if (needs_rebuild()) rebuild_candidates();
}

// --- 3. narrow_phase: node-to-segment points, disk and wall fast paths -------
// What disk_disk reads of a rigid disk (geom_of fills every field).
BodyGeom World::disk_geom(int i) const {
  BodyGeom g;
  g.disk = true;
  g.x = bodies_.x[i];
  g.radius = shapes_[bodies_.shape[i]].disk_radius;
  g.box = boxes_[i];
  return g;
}

BodyGeom World::geom_of(int i) const {
  BodyGeom g;
  if (soft_of_[i] >= 0) {  // outline in world axes: identity body frame
    const int k = soft_of_[i];
    g.query = &soft_.query[k];
    g.nodes = &node_world_[node_start_[i]];
    g.tributary = soft_shapes_[soft_.shape[k]].model->ring_tributary().data();
    g.n_nodes = node_count(i);
    g.box = boxes_[i];
    return g;
  }
  const RigidShape& s = shapes_[bodies_.shape[i]];
  g.disk = s.disk_radius > 0;
  g.x = bodies_.x[i];
  g.cos_t = cos_[i];
  g.sin_t = sin_[i];
  g.radius = s.disk_radius;
  g.query = &s.query;
  g.nodes = &node_world_[node_start_[i]];
  g.node_radius = s.bound_radius;
  g.tributary = s.contour.tributary.data();
  g.n_nodes = node_count(i);
  g.box = boxes_[i];
  return g;
}

void World::narrow_phase(bool with_forces) {
  StageTimer t(profile_, Stage::narrow_phase);
  NarrowPhaseSettings ns{settings_.disk_contact_length, settings_.hertz_depth};
  double max_depth = 0;
  int points = 0, contacts = 0;
  // Pairs are independent (each writes its own points; the scratch hit lists
  // are thread_local), so any thread count gives the same state, bit for bit.
  // with_forces: the pair's contact law runs right after its points are
  // found, by the same thread while they are in its cache (contact_forces,
  // first sweep); read by another core they cost more than the law itself.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(pairs_.size());
  // The accumulators are arguments: in a team they are each thread's copies.
  auto pair = [&](std::ptrdiff_t k, double& deepest, int& pts, int& touching) {
    PairState& p = pairs_[k];
    if (collide_pair(p, ns)) ++touching;
    pts += static_cast<int>(p.points.size());
    for (const ContactPoint& c : p.points) deepest = std::max(deepest, c.depth);
    if (with_forces) pair_contact_forces(p);
  };
  if (team_worthwhile(true)) {
#pragma omp parallel for schedule(dynamic, 32) reduction(max : max_depth) reduction(+ : points, contacts)
    for (std::ptrdiff_t k = 0; k < n; ++k) pair(k, max_depth, points, contacts);
  } else {
    for (std::ptrdiff_t k = 0; k < n; ++k) pair(k, max_depth, points, contacts);
  }
  stats_.max_depth = max_depth;
  // The Hertz tangent grows with depth: the stable step holds only down to
  // the depth it was computed for (WorldSettings::hertz_bound_depth).
  if (settings_.hertz_depth > 0 && max_depth > settings_.hertz_bound_depth)
    throw std::domain_error("penetration " + std::to_string(max_depth) + " m exceeds " +
                            std::to_string(settings_.hertz_bound_depth) +
                            " m, the depth the stable step of the Hertz law was computed for (step " +
                            std::to_string(step_) + "); raise contact.kn or safety.max_depth_fraction");
  stats_.contact_points = points;
  stats_.body_contacts = contacts;
}

// The pair's contact points of this step; true for two bodies in contact.
bool World::collide_pair(PairState& p, const NarrowPhaseSettings& ns) {
  p.points.clear();
  if (p.id.b < 0) {
    const Wall& w = walls_[-(p.id.b + 1)];
    collide_wall(geom_of(p.id.a), WallGeom{w.a, w.b, w.normal, wall_reach_}, ns, p.points);
    return false;
  }
  // Most candidates are apart: test the boxes before assembling geometry;
  // two disks need only centres and radii (analytic contact).
  if (!boxes_[p.id.a].overlaps(boxes_[p.id.b])) return false;
  const bool disks = is_disk(p.id.a) && is_disk(p.id.b);
  collide_bodies(disks ? disk_geom(p.id.a) : geom_of(p.id.a), disks ? disk_geom(p.id.b) : geom_of(p.id.b), ns, p.points,
                 &p.lists);
  return !p.points.empty();
}

// --- 4. contact_forces: penalty, friction, damping; energy terms ------------
// Two sweeps. The first computes every pair's point forces, springs and
// energy terms (pair_contact_forces); pairs are independent (each writes
// only its own state), so it runs in parallel, inside the narrow phase's
// loop. The second, here, adds the forces to bodies and walls in pair order,
// and the energy terms pair by pair: the sums then have the same order, and
// the same bits, for any thread count.
void World::contact_forces() {
  StageTimer t(profile_, Stage::contact_forces);
  clear_loads();
  ContactEnergy e;
  for (const PairState& p : pairs_) {
    if (p.points.empty() && !p.rolling) {
      e.friction += p.energy.friction;  // a released spring's energy
      continue;
    }
    apply_pair_forces(p);
    e.normal += p.energy.normal;
    e.tangential += p.energy.tangential;
    e.rolling += p.energy.rolling;
    e.friction += p.energy.friction;
  }
  energy_.stored = e.normal + e.tangential + e.rolling;
  energy_.friction += e.friction;  // dissipated work: account_contact_work
}

// Zero forces on bodies, soft rings and walls; add the body loads.
void World::clear_loads() {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    bodies_.f[i] = Vec2(0, 0);
    bodies_.torque[i] = 0;
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i)  // only soft rings carry node forces
    if (soft_of_[i] >= 0) std::fill(node_f_.begin() + node_start_[i], node_f_.begin() + node_start_[i + 1], Vec2(0, 0));
  for (Wall& w : walls_) w.force = Vec2(0, 0);
  for (BodyLoad& l : loads_) {
    bodies_.f[l.body] += l.force;
    bodies_.torque[l.body] += l.torque;
    l.v_old = bodies_.v[l.body];
    l.w_old = bodies_.omega[l.body];
  }
}

// Forces, springs, rolling moment and energy terms of one pair; writes only
// the pair (the scratch springs are per thread).
void World::pair_contact_forces(PairState& p) const {
  p.energy = ContactEnergy{};
  p.rolling = false;
  if (p.points.empty() && p.springs.empty()) return;
  const int a = p.id.a;
  const bool wall = p.id.b < 0;
  const int b = wall ? -(p.id.b + 1) : p.id.b;
  // Pass 0 points are a's nodes in b, pass 1 points b's nodes in a.
  for (ContactPoint& c : p.points) {
    c.vrel = point_velocity(a, c, c.pass == 0);
    if (wall)
      c.vrel -= walls_[b].velocity;
    else
      c.vrel -= point_velocity(b, c, c.pass == 1);
  }
  const double ma = contact_mass(a, p.points, 0);
  const double mb = wall ? 0.0 : contact_mass(b, p.points, 1);
  const double m_eff = wall ? ma : ma * mb / (ma + mb);
  const int mat_b = wall ? walls_[b].material : bodies_.material[b];
  const ContactParams& cp = contact(bodies_.material[a], mat_b);
  // The rolling spring (if any) rides last in the history (pass 2); the
  // tangential law sees only its own springs.
  const bool had_roll = !p.springs.empty() && p.springs.back().pass == 2;
  TangentSpring roll{-1, 2, Vec2(0, 0), 0};
  if (had_roll) roll = p.springs.back(), p.springs.pop_back();
  thread_local std::vector<TangentSpring> scratch;
  pair_forces(cp, m_eff, dt_, p.points, p.springs, scratch, p.energy);
  if (cp.rolling_mu > 0 || had_roll) rolling_resistance(p, cp, had_roll ? &roll : nullptr, p.energy);
}

// Adds one pair's rolling moment and point forces to its bodies (and wall),
// in the order the serial sweep always used: moment first, then the points.
void World::apply_pair_forces(const PairState& p) {
  const int a = p.id.a;
  const bool wall = p.id.b < 0;
  const int b = wall ? -(p.id.b + 1) : p.id.b;
  if (p.rolling) {
    const double M = p.roll_spring + p.roll_dashpot;
    bodies_.torque[a] += M;
    if (!wall) bodies_.torque[b] -= M;
  }
  for (const ContactPoint& c : p.points) {
    const Vec2 F = c.fn * c.normal + c.ft;
    apply_point_force(a, c, c.pass == 0, F);
    if (wall) {
      walls_[b].force -= F;
      energy_.wall_work += F.dot(walls_[b].velocity) * dt_;
    } else {
      apply_point_force(b, c, c.pass == 1, -F);
    }
  }
}

// --- 5. internal_forces: EFG soft bodies (world_soft.cpp) -----------------
void World::internal_forces() {
  StageTimer t(profile_, Stage::internal_forces);
  soft_internal_forces();
}

// --- 6. integrate: leapfrog -------------------------------------------------
void World::integrate() {
  StageTimer t(profile_, Stage::integrate);
  const Vec2 g = settings_.gravity;
  const double g_norm = g.norm(), dt = dt_;
  // Locals, not members: a store through a double* may alias a double
  // member (dt_) and the sums, which are passed on by reference below, so the
  // compiler would reload and re-store them for every body.
  const int* __restrict soft_of = soft_of_.data();
  const double* __restrict mass = bodies_.mass.data();
  const double* __restrict inertia = bodies_.inertia.data();
  const double* __restrict torque = bodies_.torque.data();
  const Vec2* __restrict force = bodies_.f.data();
  Vec2* __restrict x = bodies_.x.data();
  Vec2* __restrict v = bodies_.v.data();
  double* __restrict theta = bodies_.theta.data();
  double* __restrict omega = bodies_.omega.data();
  double ke = 0, pe = 0, unbalanced = 0, weight = 0, v2max = 0;
  const std::size_t n = bodies_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (soft_of[i] >= 0) continue;  // integrate_soft
    const double m = mass[i], I = inertia[i];
    const Vec2 f = force[i] + m * g;
    const Vec2 v_new = v[i] + dt * f / m;
    const double w_new = omega[i] + dt * torque[i] / I;
    ke += 0.5 * (m * v[i].dot(v_new) + I * omega[i] * w_new);
    pe -= m * g.dot(x[i]);
    unbalanced += f.norm();
    weight += m * g_norm;
    v[i] = v_new;
    omega[i] = w_new;
    x[i] += dt * v_new;
    theta[i] += dt * w_new;
    v2max = std::max(v2max, v_new.squaredNorm());  // one square root for all (sqrt is monotone)
  }
  double vmax = std::sqrt(v2max);
  integrate_soft(ke, pe, unbalanced, weight, vmax);
  energy_.kinetic = ke;
  energy_.gravity = pe;
  account_contact_work();
  stats_.unbalanced_ratio = weight > 0 ? unbalanced / weight : 0;
  stats_.max_speed = vmax;
  if (step_ == 0) energy_.initial = energy_.total();
}

// --- 7. control: servo walls, then prescribed wall motion --------------------
void World::control() {
  StageTimer t(profile_, Stage::control);
  apply_servos(*this);  // core/servo.cpp: velocities of stress-controlled walls from this step's forces
  for (Wall& w : walls_) {
    w.a += dt_ * w.velocity;
    w.b += dt_ * w.velocity;
  }
}

}  // namespace sg
