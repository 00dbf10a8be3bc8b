// Ring invariants of a soft grain: a uniform deformation (the patch test)
// must come out exactly at every ring point, because the projection onto the
// nodal field reproduces a uniform value (partition of unity).
#include "meshfree/soft_fields.hpp"

#include "geometry/contour.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

namespace sg::mf {
namespace {
using geom::Vec2;

TEST(SoftFields, UniformStretchIsExactAtEveryRingPoint) {
  const SoftModel m(geom::circle_polygon(0.02, 64), SoftMaterial{}, SoftSettings{0.004});
  Mat2 F;
  F << 0.97, 0.015, 0.01, 1.02;  // compression in x, stretch and shear
  std::vector<Vec2> p;
  for (const Vec2& X : m.reference()) p.push_back(F * X + Vec2(0.3, 0.7));
  const Mat2 s = m.law().cauchy(F);
  const Mat2 E = 0.5 * (F.transpose() * F - Mat2::Identity());
  const double pressure = -0.5 * (s(0, 0) + s(1, 1));
  const double shear = std::hypot(0.5 * (s(0, 0) - s(1, 1)), s(0, 1));
  const double gamma = std::hypot(0.5 * (E(0, 0) - E(1, 1)), E(0, 1));
  const std::vector<RingInvariants> r = ring_invariants(m, p.data());
  ASSERT_EQ(static_cast<int>(r.size()), m.boundary_count());
  for (const RingInvariants& v : r) {
    EXPECT_NEAR(v.area_ratio, F.determinant(), 1e-10);
    EXPECT_NEAR(v.shear_strain, gamma, 1e-10);
    // Stresses are ~1e5..1e6 Pa here; 1e-6 relative is round-off of the sums.
    EXPECT_NEAR(v.pressure, pressure, 1e-6 * std::abs(pressure));
    EXPECT_NEAR(v.shear, shear, 1e-6 * shear);
  }
}

TEST(SoftFields, UndeformedGrainIsStressFree) {
  const SoftModel m(geom::circle_polygon(0.02, 64), SoftMaterial{}, SoftSettings{0.004});
  for (const RingInvariants& v : ring_invariants(m, m.reference().data())) {
    EXPECT_NEAR(v.area_ratio, 1.0, 1e-12);
    EXPECT_NEAR(v.pressure, 0.0, 1e-3);  // Pa, against E = 5 MPa
    EXPECT_NEAR(v.shear_strain, 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace sg::mf
