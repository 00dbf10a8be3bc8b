#include "meshfree/efg_forces.hpp"

namespace sg::mf {

EfgTables make_tables(const Mls& mls, const Cells& cells, int node_count) {
  EfgTables t;
  t.nodes = node_count;
  t.start.push_back(0);
  for (const QuadraturePoint& qp : cells.qp) {
    const ShapeValues s = mls.evaluate(qp.x);  // throws with a clear message on poor support
    t.node.insert(t.node.end(), s.nodes.begin(), s.nodes.end());
    t.phi.insert(t.phi.end(), s.phi.begin(), s.phi.end());
    t.dphi.insert(t.dphi.end(), s.dphi.begin(), s.dphi.end());
    t.w.push_back(qp.w);
    t.start.push_back(static_cast<int>(t.node.size()));
  }
  return t;
}

std::vector<double> lumped_mass(const EfgTables& t, double density) {
  std::vector<double> m(t.nodes, 0.0);
  for (std::size_t q = 0; q + 1 < t.start.size(); ++q)
    for (int k = t.start[q]; k < t.start[q + 1]; ++k) m[t.node[k]] += density * t.w[q] * t.phi[k];
  return m;
}

Mat2 deformation_gradient(const EfgTables& t, int q, const std::vector<geom::Vec2>& u) {
  Mat2 F = Mat2::Identity();
  for (int k = t.start[q]; k < t.start[q + 1]; ++k) F += u[t.node[k]] * t.dphi[k].transpose();
  return F;
}

double internal_forces(const EfgTables& t, const NeoHookean& m, const std::vector<geom::Vec2>& u,
                       std::vector<geom::Vec2>& f) {
  f.assign(t.nodes, geom::Vec2(0, 0));
  double energy = 0;
  const int nq = static_cast<int>(t.w.size());
  for (int q = 0; q < nq; ++q) {
    const Mat2 F = deformation_gradient(t, q, u);
    const Mat2 P = m.first_piola(F);
    energy += t.w[q] * m.energy(F);
    for (int k = t.start[q]; k < t.start[q + 1]; ++k) f[t.node[k]] += t.w[q] * (P * t.dphi[k]);
  }
  return energy;
}

}  // namespace sg::mf
