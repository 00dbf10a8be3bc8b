#include "meshfree/soft_fields.hpp"

#include <Eigen/LU>

#include <array>
#include <cmath>

namespace sg::mf {
namespace {
constexpr int fields = 6;  // s_xx, s_yy, s_xy, J, E_xx - E_yy, E_xy
using Values = std::array<double, fields>;

std::vector<Values> quadrature_values(const SoftModel& m, const geom::Vec2* p) {
  const std::vector<Mat2> sigma = m.cauchy_stress(p);
  std::vector<Values> v(sigma.size());
  for (std::size_t q = 0; q < sigma.size(); ++q) {
    const Mat2 F = m.deformation_gradient(p, static_cast<int>(q));
    const Mat2 E = 0.5 * (F.transpose() * F - Mat2::Identity());
    v[q] = {sigma[q](0, 0), sigma[q](1, 1), sigma[q](0, 1), F.determinant(), E(0, 0) - E(1, 1), E(0, 1)};
  }
  return v;
}

// Quadrature points -> nodes (lumped L2 projection) -> ring points.
std::vector<Values> to_ring(const SoftModel& m, const std::vector<Values>& at_q) {
  const EfgTables& t = m.tables();
  std::vector<Values> nodal(m.nodes(), Values{});
  for (std::size_t q = 0; q < at_q.size(); ++q)
    for (int k = t.start[q]; k < t.start[q + 1]; ++k)
      for (int f = 0; f < fields; ++f) nodal[t.node[k]][f] += t.w[q] * t.phi[k] * at_q[q][f];
  for (int i = 0; i < m.nodes(); ++i)
    for (double& x : nodal[i]) x /= m.volume()[i];
  const PointRows& r = m.ring_rows();
  std::vector<Values> ring(r.size(), Values{});
  for (int b = 0; b < r.size(); ++b)
    for (int k = r.start[b]; k < r.start[b + 1]; ++k)
      for (int f = 0; f < fields; ++f) ring[b][f] += r.phi[k] * nodal[r.node[k]][f];
  return ring;
}
}  // namespace

std::vector<RingInvariants> ring_invariants(const SoftModel& m, const geom::Vec2* p) {
  const std::vector<Values> ring = to_ring(m, quadrature_values(m, p));
  std::vector<RingInvariants> out(ring.size());
  for (std::size_t b = 0; b < ring.size(); ++b) {
    const Values& v = ring[b];
    out[b].pressure = -0.5 * (v[0] + v[1]);
    out[b].shear = std::hypot(0.5 * (v[0] - v[1]), v[2]);
    out[b].area_ratio = v[3];
    out[b].shear_strain = std::hypot(0.5 * v[4], v[5]);
  }
  return out;
}

}  // namespace sg::mf
