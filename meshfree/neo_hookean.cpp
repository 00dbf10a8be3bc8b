#include "meshfree/neo_hookean.hpp"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sg::mf {
namespace {
double det_checked(const Mat2& F) {
  const double J = F.determinant();
  // An inverted (or flattened) material point has no Neo-Hookean energy: the
  // caller must stop the run with a diagnosis, not continue with NaNs.
  if (!(J > 0)) throw std::domain_error("Neo-Hookean: det F = " + std::to_string(J) + " <= 0 (inverted material)");
  return J;
}
int voigt(int i, int j) { return 2 * i + j; }
}  // namespace

NeoHookean NeoHookean::from_young(double E, double nu) {
  if (!(E > 0)) throw std::invalid_argument("Young's modulus must be > 0");
  if (!(nu > -1 && nu < 0.5)) throw std::invalid_argument("Poisson's ratio must be in (-1, 0.5)");
  return {E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))};
}

double NeoHookean::energy(const Mat2& F) const {
  const double lnJ = std::log(det_checked(F));
  const double I1 = F.squaredNorm() + 1;  // tr(C) with C_33 = 1
  return 0.5 * mu * (I1 - 3 - 2 * lnJ) + 0.5 * lambda * lnJ * lnJ;
}

Mat2 NeoHookean::first_piola(const Mat2& F) const {
  const double lnJ = std::log(det_checked(F));
  const Mat2 FinvT = F.inverse().transpose();
  return mu * (F - FinvT) + lambda * lnJ * FinvT;
}

Mat2 NeoHookean::cauchy(const Mat2& F) const {
  const double J = det_checked(F);
  return (mu * (F * F.transpose() - Mat2::Identity()) + lambda * std::log(J) * Mat2::Identity()) / J;
}

double NeoHookean::cauchy_33(const Mat2& F) const {
  const double J = det_checked(F);
  return lambda * std::log(J) / J;
}

Tangent NeoHookean::tangent(const Mat2& F) const {
  const double lnJ = std::log(det_checked(F));
  const Mat2 Fi = F.inverse();
  Tangent A = Tangent::Zero();
  for (int i = 0; i < 2; ++i)
    for (int J = 0; J < 2; ++J)
      for (int k = 0; k < 2; ++k)
        for (int L = 0; L < 2; ++L)
          A(voigt(i, J), voigt(k, L)) = mu * (i == k) * (J == L) + (mu - lambda * lnJ) * Fi(L, i) * Fi(J, k) +
                                        lambda * Fi(J, i) * Fi(L, k);
  return A;
}

}  // namespace sg::mf
