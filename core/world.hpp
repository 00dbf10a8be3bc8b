#pragma once
// The World owns every body, wall and contact as flat arrays; everything else
// refers to bodies by index. One call of step() runs the stages of DESIGN.md
// section 3 in order, each timed into `profile`:
//   update_contours -> broad_phase -> narrow_phase -> contact_forces ->
//   internal_forces -> integrate -> control   (record is the protocol's)
// Integration is leapfrog (semi-implicit Euler, symplectic): forces at x_n
// with velocities v_{n-1/2}, then v_{n+1/2} = v_{n-1/2} + dt a_n and
// x_{n+1} = x_n + dt v_{n+1/2}. Kinetic energy at step n is the leapfrog
// estimate 1/2 m v_{n-1/2} . v_{n+1/2}, which keeps the energy balance free of
// the O(dt) offset that either half-step velocity alone would show.
#include "contact/broad_phase.hpp"
#include "contact/contact_law.hpp"
#include "contact/contact_params.hpp"
#include "contact/narrow_phase.hpp"
#include "contact/shape_query.hpp"
#include "core/profile.hpp"
#include "geometry/contour.hpp"
#include "meshfree/soft_body.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sg {

using geom::Vec2;

enum class BodyKind : std::uint8_t { polygon = 0, disk = 1, soft = 2 };

struct Material {
  std::string name;
  double density = 2650;  // [kg/m^3]; 2D: mass per metre = density * area
};

// A rigid outline shared by all bodies that use it (body frame, centroid at 0).
struct RigidShape {
  std::string name;
  geom::Contour outline;          // [m] CCW vertices
  geom::ContourNodes contour;     // [m] contact nodes and tributary lengths
  ShapeQuery query;
  double area = 0;                // [m^2]
  double polar = 0;               // [m^4] polar second moment about the centroid
  double bound_radius = 0;        // [m] farthest vertex from the centroid
  double perimeter = 0;           // [m]
  double disk_radius = 0;         // [m] > 0 for disks (outline is the node ring)
};

// A soft (EFG) grain shape shared by all soft bodies made from it.
struct SoftShape {
  std::string name;
  std::shared_ptr<const mf::SoftModel> model;
  double reach = 0;               // [m] deepest penetration resolved in its outline
};

// State of all soft bodies, flat over their nodes (world_soft.cpp).
struct SoftBodies {
  std::vector<int> body, shape;        // per soft body: body index, soft shape index
  std::vector<int> node_start{0};      // nodes of soft body s: [node_start[s], node_start[s + 1])
  std::vector<Vec2> p, v, f;           // [m], [m/s], [N/m] nodal parameter positions,
                                       // velocities, net force (contact - internal)
  std::vector<double> m, ms;           // [kg/m] lumped mass, and with mass scaling
  std::vector<ShapeQuery> query;       // current outline of each soft body
  // Maxwell branch (meshfree/maxwell.hpp): state of soft body s's quadrature
  // points in [maxwell_start[s], maxwell_start[s + 1]) (empty without it),
  // and the branch's share of the nodal forces, this step.
  std::vector<double> maxwell;
  std::vector<std::size_t> maxwell_start{0};
  std::vector<Vec2> fb;                // [N/m] per node
  std::size_t size() const { return body.size(); }
};

// Stress control of a wall (core/servo.hpp): while active, the control stage
// sets the wall's velocity along its normal from the stress error each step.
struct WallServo {
  bool active = false;
  double stress = 0;              // [Pa] target normal stress of the grains on the wall
  double length = 1;              // [m] length the normal force is spread over (the sample's
                                  //     extent along the wall; the protocol keeps it current)
  double relaxation = 0.5;        // [-] alpha of the gain law, (0, 2)
  double max_speed = 0.01;        // [m/s] speed cap
  double integral_ratio = 10;     // [-] integral time / proportional time constant; 0: P only
  double v_integral = 0;          // [m/s] integral part of the speed (state)
  bool capped = false;            // [-] the cap bound at the last update
};

struct Wall {
  std::string name;
  Vec2 a{0, 0}, b{0, 0};          // [m] end points
  Vec2 normal{0, 1};              // unit, towards the grains
  Vec2 velocity{0, 0};            // [m/s] prescribed (set by the servo while it is active)
  int material = 0;
  Vec2 force{0, 0};               // [N/m] force of the grains on the wall, last step
  WallServo servo{};              // off: the wall keeps its prescribed velocity
};

// Bodies as structure of arrays (hot state read by every stage).
struct Bodies {
  std::vector<BodyKind> kind;
  std::vector<std::int32_t> shape, material;
  std::vector<Vec2> x, v, f;        // [m], [m/s], [N/m]
  std::vector<double> theta, omega, torque;  // [rad], [rad/s], [N m/m]
  std::vector<double> mass, inertia;         // [kg/m], [kg m^2/m]
  std::size_t size() const { return kind.size(); }
};

struct PairState {
  CandidatePair id;
  std::vector<ContactPoint> points;   // this step
  PairNodeLists lists;                // node lists of its two passes (rigid pairs; a cache)
  std::vector<TangentSpring> springs; // tangential history by (pass, node); a rolling spring,
                                      // if any, last with pass 2, node -1, xi.x = theta_r [rad]
  // Rolling moments on a this step (rolling_resistance.hpp), for the work
  // measured after the integration; recomputed every step.
  bool rolling = false;
  double roll_spring = 0, roll_dashpot = 0;  // [N m/m]
  double roll_omega = 0;                     // [rad/s] omega_a - omega_b at v_{n-1/2}
  ContactEnergy energy;                      // this step's terms (World::pair_contact_forces)
};

// An external force and torque on a rigid body, applied every step (tests
// and protocols); its work counts in EnergyBalance::wall_work.
struct BodyLoad {
  int body = -1;
  Vec2 force{0, 0};     // [N/m]
  double torque = 0;    // [N m/m]
  Vec2 v_old{0, 0};     // [m/s] v_{n-1/2} of the body, for the work
  double w_old = 0;     // [rad/s]
};

struct EnergyBalance {
  double kinetic = 0;      // [J/m] at the current step
  double gravity = 0;      // [J/m] potential, zero at y = 0
  double stored = 0;       // [J/m] contact springs, normal + tangential
  double elastic = 0;      // [J/m] strain energy of the soft grains
  double damping = 0;      // [J/m] dissipated by dashpots, cumulative
  double friction = 0;     // [J/m] dissipated by sliding, cumulative
  double wall_work = 0;    // [J/m] work done by moving walls (and BodyLoads) on the grains, cumulative
  double initial = 0;      // [J/m] total at step 0
  double total() const { return kinetic + gravity + stored + elastic + damping + friction - wall_work; }
  double residual() const { return total() - initial; }
};

struct StepStats {
  double max_depth = 0;          // [m] deepest penetration this step
  int contact_points = 0;
  int body_contacts = 0;         // body-body pairs with at least one point
  double unbalanced_ratio = 0;   // mean |F_net| / mean |m g| (or 0 without gravity)
  double max_speed = 0;          // [m/s]
};

// The body whose contact stiffness and mass set the stable step (what a
// blow-up diagnosis names: raise its mass, lower the stiffness or the safety).
struct DtLimit {
  int body = -1;          // -1: no contacts possible (free flight)
  double k = 0;           // [Pa/m] largest penalty stiffness acting on it
  double mass = 0;        // [kg/m] its mass (soft grains: the whole grain)
  double omega = 0;       // [rad/s] the highest frequency bound of that body
};

// Everything step() reads that the setup does not rebuild: a checkpoint
// (core/checkpoint.hpp) saves it with the bodies, soft nodes and walls, and
// World::restore() puts it back so that a resumed run continues bit for bit.
// The broad-phase reference poses are part of it: when the candidate list
// is rebuilt decides which tangential springs survive.
struct WorldHistory {
  std::int64_t step = 0;
  double time = 0;                  // [s]
  EnergyBalance energy;             // cumulative terms and the step-0 total
  std::vector<PairState> pairs;     // candidate pairs with their springs (points are recomputed)
  std::vector<Vec2> ref_x;          // [m] broad-phase reference positions
  std::vector<double> ref_theta;    // [rad]
  std::vector<Aabb> ref_box;        // [m]
  std::vector<Vec2> ref_wall;       // [m]
};

struct WorldSettings {
  Vec2 gravity{0, -9.81};          // [m/s^2]
  double dt_safety = 0.8;          // [-] fraction of the stable-step bound used
  double dt = 0;                   // [s] explicit step; 0: from the bound (default)
  double verlet_margin = 0;        // [m] broad-phase margin; 0: 0.15 of the smallest bound radius
  double disk_contact_length = 0;  // [m] stiffness length of analytic disk contacts; 0: node spacing
  double node_spacing = 0.0025;    // [m] contact node spacing on outlines
  double reach_fraction = 0.25;    // [-] deepest resolved penetration / (2 area / perimeter)
  double smooth_fraction = 0.05;   // [-] smooth-minimum width / node spacing (shape_query.hpp)
  double mass_scaling = 1;         // [-] >= 1: inertia of soft-grain nodes multiplied (quasi-static
                                   //     runs; gravity still acts on the true mass)
  bool selective_mass_scaling = false;  // mass_scaling on each soft grain's deformation only: its
                                   //     translation and rotation keep the true inertia (world_soft.cpp)
  double soft_damping = 0;         // [1/s] mass-proportional damping of the soft grains'
                                   //     deformation (velocity relative to the grain's rigid motion)
  double hertz_depth = 0;          // [m] d_ref of the Hertz law of analytic disk contacts
                                   //     (narrow_phase.hpp); 0: linear
  double hertz_bound_depth = 0;    // [m] deepest penetration the run allows (its blow-up
                                   //     check): the stable step uses the Hertz tangent there
};

class World {
 public:
  explicit World(WorldSettings s = {});

  // Setup. Materials, shapes and walls first; bodies refer to them by index.
  int add_material(const Material& m);
  int add_polygon_shape(const std::string& name, const geom::Contour& outline);
  int add_disk_shape(double radius);
  int add_body(int shape, int material, Vec2 x, double theta);
  // Soft grains: the shape holds the EFG model (its density sets the mass);
  // the material indexes the contact table only.
  int add_soft_shape(const std::string& name, const geom::Contour& outline, const mf::SoftMaterial& mat,
                     const mf::SoftSettings& s);
  int add_soft_body(int soft_shape, int material, Vec2 x, double theta);
  int add_wall(const Wall& w);
  void set_contact(int mat_a, int mat_b, const ContactParams& p);
  // A constant external force and torque on rigid body `body` (BodyLoad).
  void add_load(int body, Vec2 force, double torque);
  // Computes dt and the initial energy; call after setup, before step().
  void initialise();

  void step();
  // Contours, candidates and contact points of the current state, no forces
  // (used to check an initial configuration before it runs).
  void detect_contacts();

  // Read access.
  const WorldSettings& settings() const { return settings_; }
  const Bodies& bodies() const { return bodies_; }
  Bodies& bodies() { return bodies_; }
  const std::vector<RigidShape>& shapes() const { return shapes_; }
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<PairState>& pairs() const { return pairs_; }
  const ContactParams& contact(int mat_a, int mat_b) const;
  const EnergyBalance& energy() const { return energy_; }
  const StepStats& stats() const { return stats_; }
  const Profile& profile() const { return profile_; }
  Profile& profile() { return profile_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  double stable_dt_bound() const { return dt_bound_; }
  const DtLimit& dt_limit() const { return dt_limit_; }
  // Checkpoints: the history to save, and putting it back after bodies(),
  // soft() and walls() hold the saved state (refreshes derived velocities).
  WorldHistory history() const;
  void restore(WorldHistory h);
  // World positions of body i's contour nodes (valid after a step; a disk's
  // are placed here when the step did not need them, so call it from serial
  // code only: outputs and measurements do).
  const Vec2* nodes(int i) const {
    if (nodes_stale_[i]) place_nodes(i);
    return &node_world_[node_start_[i]];
  }
  int node_count(int i) const { return node_start_[i + 1] - node_start_[i]; }
  Aabb box(int i) const { return boxes_[i]; }
  // Outline of body i in world coordinates (vertices only).
  geom::Contour outline_world(int i) const;
  // Reference area [m^2] (soft grains: of the undeformed ring polygon).
  double area(int i) const;
  // Soft grains: index into soft() of body i (-1 for rigid bodies), shapes,
  // and the current area of the deformed outline [m^2].
  int soft_index(int i) const { return soft_of_[i]; }
  const SoftBodies& soft() const { return soft_; }
  SoftBodies& soft() { return soft_; }
  const std::vector<SoftShape>& soft_shapes() const { return soft_shapes_; }
  const mf::SoftModel& soft_model(int i) const { return *soft_shapes_[soft_.shape[soft_of_[i]]].model; }
  double current_area(int i) const;

 private:
  void update_contours();
  // Rigid body i's contour nodes (and cos/sin) from the pose of the last
  // update_contours; returns their box.
  Aabb place_nodes(int i) const;
  void mark_lazy_geometry();
  bool is_disk(int i) const { return soft_of_[i] < 0 && shapes_[bodies_.shape[i]].disk_radius > 0; }
  void broad_phase();
  void narrow_phase(bool with_forces);
  bool collide_pair(PairState& p, const NarrowPhaseSettings& ns);
  void contact_forces();
  void clear_loads();
  void pair_contact_forces(PairState& p) const;
  void apply_pair_forces(const PairState& p);
  void internal_forces();
  void integrate();
  void control();
  void rebuild_candidates();
  bool needs_rebuild() const;
  BodyGeom geom_of(int i) const;
  BodyGeom disk_geom(int i) const;
  double compute_stable_dt(DtLimit& lim) const;
  double soft_stable_dt(DtLimit& lim) const;
  // world_soft.cpp
  void update_soft_contours();
  void build_soft_query(int k);
  void soft_internal_forces();
  struct SoftBatch {  // soft body indices k[0..lanes) of one shape
    int k[mf::kernel_lanes] = {};
    int lanes = 0;
  };
  std::vector<SoftBatch> soft_batches() const;
  void soft_batch_forces(const SoftBatch& b);
  std::vector<SoftBatch> soft_batches_;  // soft_batches() for soft_batch_bodies_ soft bodies
  std::size_t soft_batch_bodies_ = static_cast<std::size_t>(-1);
  void integrate_soft(double& ke, double& pe, double& unbalanced, double& weight, double& vmax);
  struct RigidPart {        // rigid acceleration of a soft body's forces (selective scaling)
    Vec2 xc{0, 0}, a{0, 0};  // [m] centre of mass, [m/s^2] its acceleration
    double alpha = 0;        // [1/s^2] angular acceleration
    double mass = 0, inertia = 0;  // [kg/m], [kg m] true
  };
  RigidPart rigid_part(int k) const;
  static double rigid_compliance(const mf::SoftModel& m);
  void summarise_soft(int s);
  double branch_energy_of_state() const;
  // Contact-point kinematics and loads. The rigid branch is inline (it runs
  // for every contact point twice a step); soft rings go to world_soft.cpp.
  Vec2 point_velocity(int body, const ContactPoint& c, bool from, bool moved = false) const {
    if (soft_of_[body] >= 0) return ring_point_velocity(body, c, from);
    // moved: the body has been integrated; the point is where it was at the
    // start of the step, so the lever arm is taken from the old centre.
    const Vec2 centre = moved ? Vec2(bodies_.x[body] - dt_ * bodies_.v[body]) : bodies_.x[body];
    const Vec2 r = c.point - centre;
    return bodies_.v[body] + bodies_.omega[body] * Vec2(-r.y(), r.x());
  }
  Vec2 ring_point_velocity(int body, const ContactPoint& c, bool from) const;
  void update_ring_velocities();
  void account_contact_work();
  void apply_point_force(int body, const ContactPoint& c, bool from, const Vec2& F) {
    if (soft_of_[body] >= 0) return ring_apply_force(body, c, from, F);
    const Vec2 r = c.point - bodies_.x[body];
    bodies_.f[body] += F;
    bodies_.torque[body] += r.x() * F.y() - r.y() * F.x();
  }
  void ring_apply_force(int body, const ContactPoint& c, bool from, const Vec2& F);
  void rolling_resistance(PairState& p, const ContactParams& cp, const TangentSpring* old, ContactEnergy& e) const;
  void rolling_and_load_work(double& damping, double& friction);
  double disk_rolling_w2(int body, double kt_len) const;
  double contact_mass(int body, const std::vector<ContactPoint>& pts, int own_pass) const {
    return soft_of_[body] < 0 ? bodies_.mass[body] : ring_contact_mass(body, pts, own_pass);
  }
  double ring_contact_mass(int body, const std::vector<ContactPoint>& pts, int own_pass) const;

  WorldSettings settings_;
  std::vector<Material> materials_;
  std::vector<RigidShape> shapes_;
  std::vector<ContactParams> table_;  // materials^2, symmetric
  Bodies bodies_;
  std::vector<Wall> walls_;
  std::vector<PairState> pairs_;
  std::vector<BodyLoad> loads_;
  // Contours and boxes, refreshed by update_contours.
  std::vector<int> node_start_{0};
  // A disk's nodes are placed only while a candidate partner is a polygon or
  // a soft grain (disk-disk and disk-wall contacts are analytic); otherwise
  // they are marked stale and placed when nodes() is asked (outputs), at the
  // pose of the step's update_contours (node_x_, node_theta_), as a placed
  // body's nodes are.
  mutable std::vector<Vec2> node_world_;
  mutable std::vector<std::uint8_t> nodes_stale_;
  std::vector<Vec2> node_x_;
  std::vector<double> node_theta_;
  std::vector<std::uint8_t> disk_nodes_needed_;
  // Soft body k's outline query is built only while it has a body (not only
  // wall) candidate partner, whose nodes the narrow phase tests against it.
  std::vector<std::uint8_t> soft_query_needed_, soft_query_stale_;
  std::vector<Vec2> node_v_, node_f_;  // soft rings: point velocities and contact forces
  std::vector<int> soft_of_;           // body -> soft index or -1
  std::vector<SoftShape> soft_shapes_;
  SoftBodies soft_;
  std::vector<Aabb> ref_box_;          // broad-phase reference boxes (soft bodies)
  std::vector<double> soft_energy_;    // [J/m] strain energy per soft body, this step
  std::vector<double> branch_energy_;  // [J/m] stored in its Maxwell branch, this step
  double branch_prev_ = 0;             // [J/m] all branches, last step (their dissipation)
  std::vector<Aabb> boxes_;
  mutable std::vector<double> cos_, sin_;
  // Broad-phase reference poses.
  std::vector<Vec2> ref_x_;
  std::vector<double> ref_theta_;
  std::vector<Vec2> ref_wall_;
  double margin_ = 0;
  double wall_reach_ = 0;  // [m] deepest wall penetration detected
  double dt_ = 0, dt_bound_ = 0, time_ = 0;
  DtLimit dt_limit_;
  std::int64_t step_ = 0;
  bool initialised_ = false;
  EnergyBalance energy_;
  StepStats stats_;
  Profile profile_;
};

}  // namespace sg
