// Neo-Hookean plane strain against its own energy (finite differences), the
// linear-elastic small-strain limit, objectivity and the rest state.
#include "meshfree/neo_hookean.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace sg::mf {
namespace {

const NeoHookean rubber = NeoHookean::from_young(5e6, 0.495);  // seed 001

Mat2 sample_F() {
  Mat2 F;
  F << 1.08, 0.13, -0.05, 0.91;  // finite stretch and shear, det > 0
  return F;
}

TEST(NeoHookean, LameConstantsFromYoungAndPoisson) {
  EXPECT_NEAR(rubber.mu, 5e6 / (2 * 1.495), 1e-9);
  EXPECT_NEAR(rubber.lambda, 5e6 * 0.495 / (1.495 * 0.01), 1e-3);
  EXPECT_GT(rubber.lambda / rubber.mu, 90);  // nearly incompressible
  EXPECT_THROW(NeoHookean::from_young(5e6, 0.5), std::invalid_argument);
  EXPECT_THROW(NeoHookean::from_young(-1, 0.3), std::invalid_argument);
}

TEST(NeoHookean, RestStateIsStressFree) {
  EXPECT_NEAR(rubber.energy(Mat2::Identity()), 0, 1e-12);
  EXPECT_NEAR(rubber.first_piola(Mat2::Identity()).norm(), 0, 1e-9);
  EXPECT_NEAR(rubber.cauchy_33(Mat2::Identity()), 0, 1e-9);
}

TEST(NeoHookean, StressIsTheDerivativeOfTheEnergy) {
  const Mat2 F = sample_F();
  const Mat2 P = rubber.first_piola(F);
  const double h = 1e-7;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      Mat2 Fp = F, Fm = F;
      Fp(i, j) += h;
      Fm(i, j) -= h;
      const double fd = (rubber.energy(Fp) - rubber.energy(Fm)) / (2 * h);
      EXPECT_NEAR(P(i, j), fd, 1e-6 * P.norm()) << i << j;
    }
}

TEST(NeoHookean, TangentIsTheDerivativeOfTheStress) {
  const Mat2 F = sample_F();
  const Tangent A = rubber.tangent(F);
  const double h = 1e-7;
  for (int k = 0; k < 2; ++k)
    for (int l = 0; l < 2; ++l) {
      Mat2 Fp = F, Fm = F;
      Fp(k, l) += h;
      Fm(k, l) -= h;
      const Mat2 dP = (rubber.first_piola(Fp) - rubber.first_piola(Fm)) / (2 * h);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) EXPECT_NEAR(A(2 * i + j, 2 * k + l), dP(i, j), 1e-6 * A.norm());
    }
  // Symmetric (hyperelastic: second derivatives of one energy).
  EXPECT_NEAR((A - A.transpose()).norm(), 0, 1e-9 * A.norm());
}

TEST(NeoHookean, SmallStrainLimitIsLinearPlaneStrainElasticity) {
  Mat2 H;
  H << 2e-6, 1e-6, -3e-6, -1e-6;  // displacement gradient
  const Mat2 eps = 0.5 * (H + H.transpose());
  const Mat2 linear = rubber.lambda * eps.trace() * Mat2::Identity() + 2 * rubber.mu * eps;
  const Mat2 sigma = rubber.cauchy(Mat2::Identity() + H);
  EXPECT_NEAR((sigma - linear).norm(), 0, 1e-4 * linear.norm());
  // Out of plane: sigma_33 = lambda tr(eps) for plane strain.
  EXPECT_NEAR(rubber.cauchy_33(Mat2::Identity() + H), rubber.lambda * eps.trace(), 1e-4 * std::abs(rubber.lambda * eps.trace()));
}

TEST(NeoHookean, ObjectiveUnderRotation) {
  const Mat2 F = sample_F();
  const double t = 0.7;
  Mat2 R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  EXPECT_NEAR(rubber.energy(R * F), rubber.energy(F), 1e-9 * rubber.energy(F));
  EXPECT_NEAR((rubber.first_piola(R * F) - R * rubber.first_piola(F)).norm(), 0, 1e-9 * rubber.first_piola(F).norm());
  const Mat2 s = rubber.cauchy(F);
  EXPECT_NEAR((rubber.cauchy(R * F) - R * s * R.transpose()).norm(), 0, 1e-9 * s.norm());
}

TEST(NeoHookean, InvertedMaterialIsAnError) {
  Mat2 F;
  F << 1, 0, 0, -0.1;
  EXPECT_THROW(rubber.first_piola(F), std::domain_error);
  EXPECT_THROW(rubber.energy(Mat2::Zero()), std::domain_error);
}

}  // namespace
}  // namespace sg::mf
