#pragma once
// Compressible Neo-Hookean material in plane strain (seed 001: rubber grains,
// E = 5 MPa, nu = 0.495), the constitutive kernel of the total-Lagrangian EFG
// forces. With F the in-plane deformation gradient (F33 = 1), J = det F and
// I1 = tr(F^T F) + 1, the stored energy per unit reference volume is
//   W = mu/2 (I1 - 3 - 2 ln J) + lambda/2 (ln J)^2                    [J/m^3]
// and its derivatives
//   P = dW/dF = mu (F - F^-T) + lambda ln J F^-T                      [Pa]
//   A_iJkL = dP_iJ/dF_kL = mu d_ik d_JL + (mu - lambda ln J) Finv_Li Finv_Jk
//                          + lambda Finv_Ji Finv_Lk
//   sigma = (mu (b - I) + lambda ln J I) / J,  sigma_33 = lambda ln J / J.
// The small-strain limit is linear plane-strain elasticity with the Lame
// constants of (E, nu). nu -> 0.5 makes lambda >> mu: the EFG discretisation
// must treat the volumetric part so that it does not lock (issue 3).
#include <Eigen/Core>

namespace sg::mf {

using Mat2 = Eigen::Matrix2d;
using Tangent = Eigen::Matrix4d;  // A in Voigt-like order (11, 12, 21, 22) for F and P

struct NeoHookean {
  double mu = 0;      // [Pa] shear modulus
  double lambda = 0;  // [Pa] first Lame constant
  // From Young's modulus E [Pa] > 0 and Poisson's ratio -1 < nu < 0.5.
  static NeoHookean from_young(double E, double nu);
  double bulk_plane_strain() const { return lambda + mu; }  // [Pa] 2D bulk modulus

  double energy(const Mat2& F) const;               // [J/m^3]; throws if det F <= 0
  Mat2 first_piola(const Mat2& F) const;            // [Pa]
  Mat2 cauchy(const Mat2& F) const;                 // [Pa] in-plane
  double cauchy_33(const Mat2& F) const;            // [Pa] out-of-plane
  Tangent tangent(const Mat2& F) const;             // [Pa]
};

}  // namespace sg::mf
