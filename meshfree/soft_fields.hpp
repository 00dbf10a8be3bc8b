#pragma once
// Stress and strain invariants of a soft grain at its ring points, for
// pictures and ParaView. Values live at quadrature points; they are carried
// to the ring by the same lumped L2 projection onto the nodal MLS field that
// the locking remedy uses for J (soft_body.hpp):
//   v_hat_K = sum_q w_q phi_K(X_q) v_q / V_K,   v(X_b) = sum_K phi_K(X_b) v_hat_K,
// so a uniform field is reproduced exactly (partition of unity) and the ring
// values are smooth instead of the nearest quadrature point's.
#include "meshfree/soft_body.hpp"

#include <vector>

namespace sg::mf {

// In-plane invariants (plane strain, 2D): compression positive for p.
struct RingInvariants {
  double pressure = 0;     // [Pa] -(s_xx + s_yy) / 2 of the Cauchy stress
  double shear = 0;        // [Pa] sqrt(((s_xx - s_yy) / 2)^2 + s_xy^2), largest in-plane shear stress
  double area_ratio = 1;   // [-] J = det F (1: no area change)
  double shear_strain = 0; // [-] largest in-plane shear of the Green-Lagrange strain E = (F^T F - I) / 2
};

// One entry per ring point (ring_reference() order), for nodal parameters p.
// Throws std::domain_error on an inverted material point.
std::vector<RingInvariants> ring_invariants(const SoftModel& m, const geom::Vec2* p);

}  // namespace sg::mf
