#pragma once
// One EFG soft grain shape in its reference configuration: node cloud, cells,
// MLS tables, lumped mass, the rows that interpolate the boundary, and the
// total-Lagrangian internal forces with the volumetric locking remedy. All
// bodies made from one shape share one SoftModel; their state (nodal
// parameter positions p_I and velocities) lives in the World.
//
// State. The field is x(X) = sum_I phi_I(X) p_I, with p_I the nodal PARAMETER
// positions (reference position plus nodal parameter displacement; MLS does
// not interpolate, so p_I is not where node I is). Linear reproduction gives
// F = sum_I p_I (x) grad0 phi_I; the code subtracts the mean of p first
// (sum_I grad0 phi_I = 0) so that a grain far from the origin loses no digits.
//
// Locking remedy (nu -> 0.5): the stiff volumetric energy is evaluated with a
// projected Jacobian, the shear part with the point values,
//   E = sum_q w_q [ mu/2 (I1 - 3 - 2 ln J_q) + lambda/2 (ln Jbar_q)^2 ],
//   Jhat_K = sum_q w_q phi_K(X_q) J_q / V_K,   V_K = sum_q w_q phi_K(X_q),
//   Jbar_q = sum_K phi_K(X_q) Jhat_K,
// i.e. J is projected onto the nodal MLS field (lumped L2 projection) before
// the bulk penalty sees it. That leaves one volume constraint per node
// against two degrees of freedom per node (constraint ratio 2, the ideal
// count in 2D), where the plain point-wise energy imposes one per quadrature
// point (about six per node with the 3-point rule) and locks. A uniform J is
// projected onto itself (partition of unity), so the patch test still holds
// exactly. The forces are the exact gradient of E:
//   f_I = sum_q w_q [ mu (F - F^-T) + pbar_q cof F_q ] grad0 phi_I(X_q),
//   pi_q = lambda ln(Jbar_q) / Jbar_q,  pihat_K = sum_q w_q phi_K pi_q / V_K,
//   pbar_q = sum_K phi_K(X_q) pihat_K.
// `projected_volume = false` gives the plain (locking) energy for comparison.
#include "meshfree/efg_forces.hpp"
#include "meshfree/maxwell.hpp"
#include "meshfree/soft_kernel.hpp"

#include <vector>

namespace sg::mf {

struct SoftMaterial {
  double E = 5e6;          // [Pa] Young's modulus (seed 001 rubber)
  double nu = 0.495;       // [-] Poisson's ratio (seed 001)
  double density = 1150;   // [kg/m^3] tyre rubber
  MaxwellParams maxwell;   // viscoelastic branch on the mu-term (maxwell.hpp); off by default
};

// One step of the Maxwell branch for internal_forces: the state of every
// quadrature point (maxwell_state_size doubles each, advanced in place), the
// step, and what comes back: the branch's share of the nodal forces [N/m]
// (for its work) and its stored energy [J/m].
struct MaxwellStep {
  double* state = nullptr;
  double dt = 0;                        // [s]
  geom::Vec2* branch_force = nullptr;   // [N/m] per node, written
  double energy = 0;                    // [J/m]
};

struct SoftSettings {
  double spacing = 0.0025;       // [m] node spacing h (boundary ring and interior lattice)
  int quadrature_order = 1;      // 1: one point per cell, 2: three points per cell
  MlsSettings mls{2.0};          // support sizing (2 x local spacing: ~12 neighbours) and acceptance
  bool projected_volume = true;  // locking remedy (see above); false only for studies
};

// Rows of a sparse linear map from nodal values to points: value(point b) =
// sum over the row of phi * value(node).
struct PointRows {
  std::vector<int> start, node;
  std::vector<double> phi;
  int size() const { return static_cast<int>(start.size()) - 1; }
};

class SoftModel {
 public:
  // outline: any simple closed contour [m] (either orientation). The model
  // is centred at the outline's area centroid. Throws std::invalid_argument
  // (bad material, h not > 0, h larger than the grain, too few nodes) or
  // std::runtime_error (an MLS point without enough neighbours).
  SoftModel(const geom::Contour& outline, const SoftMaterial& mat, const SoftSettings& s = {});

  int nodes() const { return static_cast<int>(X_.size()); }
  int boundary_count() const { return ring_.size(); }
  const std::vector<geom::Vec2>& reference() const { return X_; }  // [m] node positions X_I
  const std::vector<double>& mass() const { return mass_; }        // [kg/m] lumped
  const std::vector<double>& volume() const { return volume_; }    // [m^2] V_K of the projection
  const PointRows& ring_rows() const { return ring_; }             // phi_I(X_b) per ring point
  double total_mass() const { return total_mass_; }                // [kg/m]
  double area() const { return area_; }                           // [m^2] of the ring polygon
  const geom::Contour& ring_reference() const { return ring_X_; }  // [m] boundary points, CCW
  const std::vector<double>& ring_tributary() const { return ring_len_; }  // [m]
  // [kg/m] effective mass of each ring point, 1 / sum_I phi_I(X_b)^2 / m_I:
  // the inertia a force at that point alone meets (contact damping).
  const std::vector<double>& ring_mass() const { return ring_m_; }
  const SoftMaterial& material() const { return mat_; }
  const NeoHookean& law() const { return law_; }
  const EfgTables& tables() const { return t_; }
  const SoftSettings& settings() const { return s_; }
  double spacing() const { return s_.spacing; }

  // Current boundary points x_b = sum_I phi_I(X_b) p_I (and the same map for
  // velocities): the contour that contact sees.
  void interpolate_ring(const geom::Vec2* p, geom::Vec2* out) const;
  // f_I += sum_b phi_I(X_b) F_b: forces at the boundary points carried to
  // the nodal parameters (the transpose of interpolate_ring, so the work of
  // the contact forces is the same on both sides).
  void spread_ring_forces(const geom::Vec2* F_b, geom::Vec2* f) const;

  // Internal forces f_I = dE/dp_I [N/m] (written, not added) and the stored
  // energy E [J/m]. Throws std::domain_error on an inverted material point.
  double internal_forces(const geom::Vec2* p, geom::Vec2* f) const { return internal_forces(p, f, nullptr); }
  // With the Maxwell branch (material().maxwell on and mx given): the
  // equilibrium mu-term scaled by (1 - g1), plus the overstress F Q; the
  // returned energy is the equilibrium part (the branch's is mx->energy).
  double internal_forces(const geom::Vec2* p, geom::Vec2* f, MaxwellStep* mx) const;
  // The same for kernel_lanes bodies of this shape at once (soft_kernel.hpp:
  // each table entry is read once for all of them); p[l], f[l], mx[l] per
  // lane (mx null, or non-null for every lane), energy[l] written. Bit-for-
  // bit the single-body results. Throws InvertedPoint (a std::domain_error
  // naming its lane) if any lane has an inverted point.
  void internal_forces_batch(const geom::Vec2* const* p, geom::Vec2* const* f, double* energy,
                             MaxwellStep* const* mx) const;
  int quadrature_points() const { return static_cast<int>(t_.w.size()); }

  // Cauchy stress [Pa] at every quadrature point (the bulk part is the
  // projected pressure pbar of the remedy), and F at one point.
  std::vector<Mat2> cauchy_stress(const geom::Vec2* p) const;
  Mat2 deformation_gradient(const geom::Vec2* p, int q) const;

  // Highest angular frequency [rad/s] of the free body, linearised about the
  // reference state, by power iteration on M^-1 K (Rayleigh quotient, to a
  // relative change below 1e-6). Computed once and cached.
  double max_frequency() const { return omega_max_; }
  // Gershgorin bound on the highest eigenvalue of M^-1 K_c [1/s^2] for a
  // penalty k [Pa/m] on every ring point (contact stiffness added to the body).
  double contact_eigen_bound(double k) const;

 private:
  double estimate_max_frequency() const;
  KernelView kernel_view() const;
  double projected_pressure(const std::vector<double>& J, std::vector<double>& pbar) const;

  SoftMaterial mat_;
  SoftSettings s_;
  NeoHookean law_;
  std::vector<geom::Vec2> X_;
  EfgTables t_;
  std::vector<double> mass_, volume_;  // [kg/m], [m^2] V_K = sum_q w_q phi_K
  std::vector<double> inv_volume_;     // [1/m^2]
  std::vector<double> k_dx_, k_dy_;    // [1/m] grad0 phi split by component for the kernel
  PointRows ring_;
  geom::Contour ring_X_;
  std::vector<double> ring_len_, ring_m_;
  double total_mass_ = 0, area_ = 0, omega_max_ = 0;
};

}  // namespace sg::mf
