#pragma once
// Total-Lagrangian EFG internal forces of one soft body (issue 3, step 1).
//
// Shape functions and their reference gradients are evaluated once at every
// quadrature point of the reference configuration and stored flat (CSR-like:
// qp -> support nodes). With u_I the nodal PARAMETERS (not displacements:
// MLS does not interpolate), each step computes at every quadrature point
//   F = I + sum_I u_I (x) grad0 phi_I,      P = P(F) (Neo-Hookean)
// and the internal nodal forces
//   f_I = sum_q w_q P_q grad0 phi_I(X_q)    [N/m]  (= dE/du_I, E = sum_q w_q W(F_q)).
// The volumetric locking remedy for nu -> 0.5 is NOT in this kernel yet.
#include "meshfree/integration_cells.hpp"
#include "meshfree/mls.hpp"
#include "meshfree/neo_hookean.hpp"

#include <vector>

namespace sg::mf {

struct EfgTables {
  std::vector<int> start;            // qp q's entries are [start[q], start[q+1])
  std::vector<int> node;             // support node of each entry
  std::vector<double> phi;           // [-] phi_I(X_q)
  std::vector<geom::Vec2> dphi;      // [1/m] grad0 phi_I(X_q)
  std::vector<double> w;             // [m^2] quadrature weight per qp
  int nodes = 0;
};

EfgTables make_tables(const Mls& mls, const Cells& cells, int node_count);

// Lumped (row-sum) mass per node [kg/m]: m_I = rho sum_q w_q phi_I(X_q).
std::vector<double> lumped_mass(const EfgTables& t, double density);

// Deformation gradient at quadrature point q for nodal parameters u.
Mat2 deformation_gradient(const EfgTables& t, int q, const std::vector<geom::Vec2>& u);

// Internal forces f (resized to the node count) and the stored energy [J/m].
double internal_forces(const EfgTables& t, const NeoHookean& m, const std::vector<geom::Vec2>& u,
                       std::vector<geom::Vec2>& f);

}  // namespace sg::mf
