// EFG internal forces of a soft disc: consistency with the stored energy,
// the patch test for a homogeneous deformation, equilibrium and mass.
#include "meshfree/efg_forces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace sg::mf {
namespace {

struct Disc {
  NodeCloud cloud = make_disc_cloud(0.02, 0.004);  // seed-001 grain size, coarse
  Cells cells = make_cells(cloud, 2);
  Mls mls{cloud};
  EfgTables t = make_tables(mls, cells, static_cast<int>(cloud.x.size()));
  NeoHookean rubber = NeoHookean::from_young(5e6, 0.3);  // compressible: no locking question here
};

double area(const Disc& d) {
  double a = 0;
  for (double w : d.t.w) a += w;
  return a;
}

TEST(EfgForces, HomogeneousDeformationIsReproducedExactly) {
  const Disc d;
  Mat2 H;
  H << 0.05, 0.02, -0.01, -0.03;
  std::vector<geom::Vec2> u;
  for (const geom::Vec2& X : d.cloud.x) u.push_back(H * X);  // parameters of a linear field
  for (int q = 0; q < static_cast<int>(d.t.w.size()); ++q)
    EXPECT_NEAR((deformation_gradient(d.t, q, u) - (Mat2::Identity() + H)).norm(), 0, 1e-12);
  // Internal virtual work of a homogeneous variation delta u_I = G X_I
  // equals A P : G (because sum_I grad phi_I X_I^T = I).
  std::vector<geom::Vec2> f;
  internal_forces(d.t, d.rubber, u, f);
  Mat2 G;
  G << 0.3, -0.7, 0.2, 0.5;
  double work = 0;
  for (std::size_t I = 0; I < f.size(); ++I) work += f[I].dot(G * d.cloud.x[I]);
  const Mat2 P = d.rubber.first_piola(Mat2::Identity() + H);
  const double expected = area(d) * (P.array() * G.array()).sum();
  EXPECT_NEAR(work, expected, 1e-10 * std::abs(expected));
}

TEST(EfgForces, ForcesAreTheGradientOfTheStoredEnergy) {
  const Disc d;
  std::mt19937_64 rng(2);
  auto r = [&] { return (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5) * 2e-3; };  // [m]
  std::vector<geom::Vec2> u;
  for (std::size_t I = 0; I < d.cloud.x.size(); ++I) u.emplace_back(r(), r());
  std::vector<geom::Vec2> f, g;
  internal_forces(d.t, d.rubber, u, f);
  const double h = 1e-9;
  for (int I : {0, 5, static_cast<int>(u.size()) / 2, static_cast<int>(u.size()) - 1})
    for (int c = 0; c < 2; ++c) {
      std::vector<geom::Vec2> up = u, um = u;
      up[I][c] += h;
      um[I][c] -= h;
      const double fd = (internal_forces(d.t, d.rubber, up, g) - internal_forces(d.t, d.rubber, um, g)) / (2 * h);
      EXPECT_NEAR(f[I][c], fd, 1e-5 * std::abs(fd) + 1e-3) << "node " << I << " dir " << c;
    }
}

TEST(EfgForces, RigidMotionGivesNoForceAndForcesBalance) {
  const Disc d;
  const double t = 0.4;
  Mat2 R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  std::vector<geom::Vec2> u;
  for (const geom::Vec2& X : d.cloud.x) u.push_back(R * X - X + geom::Vec2(0.01, -0.02));
  std::vector<geom::Vec2> f;
  const double e = internal_forces(d.t, d.rubber, u, f);
  double fmax = 0;
  for (const geom::Vec2& v : f) fmax = std::max(fmax, v.norm());
  EXPECT_NEAR(e, 0, 1e-9);
  EXPECT_LT(fmax, 1e-6);  // N/m, against ~1e3 N/m for 1% strain
  // Any deformation: internal forces sum to zero (sum_I grad phi_I = 0).
  for (std::size_t I = 0; I < u.size(); ++I) u[I] += 0.01 * geom::Vec2(d.cloud.x[I].y(), d.cloud.x[I].x() * d.cloud.x[I].x() * 50);
  internal_forces(d.t, d.rubber, u, f);
  geom::Vec2 sum(0, 0);
  double scale = 0;
  for (const geom::Vec2& v : f) sum += v, scale = std::max(scale, v.norm());
  EXPECT_LT(sum.norm(), 1e-9 * scale);
}

TEST(EfgForces, LumpedMassSumsToTheBodyMass) {
  const Disc d;
  const std::vector<double> m = lumped_mass(d.t, 1150);  // rubber [kg/m^3]
  double total = 0;
  for (double mi : m) total += mi;
  EXPECT_NEAR(total, 1150 * area(d), 1e-12 * total);
  EXPECT_NEAR(area(d), std::numbers::pi * 0.02 * 0.02, 0.01 * std::numbers::pi * 0.02 * 0.02);  // polygonal ring
}

}  // namespace
}  // namespace sg::mf
