#include "meshfree/soft_body.hpp"

#include "geometry/contour.hpp"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sg::mf {
using geom::Vec2;
namespace {

void check(const SoftMaterial& m, const SoftSettings& s, const geom::Contour& outline) {
  if (!(m.E > 0) || !std::isfinite(m.E)) throw std::invalid_argument("soft grain: E must be > 0 [Pa]");
  if (!(m.nu > -1 && m.nu < 0.5))
    throw std::invalid_argument("soft grain: nu = " + std::to_string(m.nu) + " must be in (-1, 0.5)");
  if (!(m.density > 0) || !std::isfinite(m.density))
    throw std::invalid_argument("soft grain: density must be > 0 [kg/m^3]");
  if (!(s.spacing > 0)) throw std::invalid_argument("soft grain: node spacing must be > 0 [m]");
  if (!(m.maxwell.ratio >= 0 && m.maxwell.ratio < 1))
    throw std::invalid_argument("soft grain: maxwell_ratio must be in [0, 1)");
  if (m.maxwell.on() && !(m.maxwell.time > 0 && std::isfinite(m.maxwell.time)))
    throw std::invalid_argument("soft grain: maxwell_time must be > 0 [s]");
  if (outline.size() < 3) throw std::invalid_argument("soft grain: outline needs >= 3 vertices");
  const geom::PolygonProps pr = geom::polygon_props(geom::counterclockwise(outline));
  // An MLS field needs several nodes across the grain: 2 A / P is the
  // inradius of a disc and a fair width of any grain.
  const double width = 4 * pr.area / geom::perimeter(outline);
  if (s.spacing > 0.5 * width)
    throw std::invalid_argument("soft grain: node spacing " + std::to_string(s.spacing) +
                                " m is too large for a grain " + std::to_string(width) +
                                " m wide; use <= " + std::to_string(0.5 * width));
}

PointRows rows_at(const Mls& mls, const std::vector<Vec2>& pts) {
  PointRows r;
  r.start.push_back(0);
  for (const Vec2& x : pts) {
    const ShapeValues s = mls.evaluate(x);
    r.node.insert(r.node.end(), s.nodes.begin(), s.nodes.end());
    r.phi.insert(r.phi.end(), s.phi.begin(), s.phi.end());
    r.start.push_back(static_cast<int>(r.node.size()));
  }
  return r;
}

Vec2 mean(const Vec2* p, int n) {
  Vec2 s(0, 0);
  for (int i = 0; i < n; ++i) s += p[i];
  return s / n;
}

}  // namespace

SoftModel::SoftModel(const geom::Contour& outline, const SoftMaterial& mat, const SoftSettings& s)
    : mat_(mat), s_(s) {
  check(mat, s, outline);
  law_ = NeoHookean::from_young(mat.E, mat.nu);
  const geom::Contour ccw = geom::counterclockwise(outline);
  const Vec2 c = geom::polygon_props(ccw).centroid;
  geom::Contour centred;
  for (const Vec2& v : ccw) centred.push_back(v - c);
  const NodeCloud cloud = make_node_cloud(centred, s.spacing);
  if (cloud.x.size() < 7)
    throw std::invalid_argument("soft grain: only " + std::to_string(cloud.x.size()) +
                                " nodes; reduce the node spacing");
  X_ = cloud.x;
  const Mls mls(cloud, s.mls);
  const Cells cells = make_cells(cloud, s.quadrature_order);
  t_ = make_tables(mls, cells, nodes());
  mass_ = lumped_mass(t_, mat.density);
  volume_ = lumped_mass(t_, 1.0);
  for (int k = 0; k < nodes(); ++k)
    if (!(volume_[k] > 0))
      throw std::runtime_error("soft grain: node " + std::to_string(k) +
                               " has no positive integration weight; increase the MLS support");
  for (double m : mass_) total_mass_ += m;
  for (double v : volume_) inv_volume_.push_back(1 / v);
  for (const Vec2& g : t_.dphi) {
    k_dx_.push_back(g.x());
    k_dy_.push_back(g.y());
  }
  for (double w : t_.w) area_ += w;
  ring_X_.assign(X_.begin(), X_.begin() + cloud.boundary_count);
  ring_ = rows_at(mls, ring_X_);
  const int nb = cloud.boundary_count;
  ring_len_.resize(nb);
  for (int b = 0; b < nb; ++b)
    ring_len_[b] = 0.5 * ((ring_X_[(b + 1) % nb] - ring_X_[b]).norm() +
                          (ring_X_[b] - ring_X_[(b + nb - 1) % nb]).norm());
  for (int b = 0; b < nb; ++b) {
    double inv = 0;
    for (int k = ring_.start[b]; k < ring_.start[b + 1]; ++k) inv += ring_.phi[k] * ring_.phi[k] / mass_[ring_.node[k]];
    ring_m_.push_back(1 / inv);
  }
  omega_max_ = estimate_max_frequency();
}

void SoftModel::interpolate_ring(const Vec2* p, Vec2* out) const {
  for (int b = 0; b < ring_.size(); ++b) {
    Vec2 x(0, 0);
    for (int k = ring_.start[b]; k < ring_.start[b + 1]; ++k) x += ring_.phi[k] * p[ring_.node[k]];
    out[b] = x;
  }
}

void SoftModel::spread_ring_forces(const Vec2* F, Vec2* f) const {
  for (int b = 0; b < ring_.size(); ++b)
    for (int k = ring_.start[b]; k < ring_.start[b + 1]; ++k) f[ring_.node[k]] += ring_.phi[k] * F[b];
}

KernelView SoftModel::kernel_view() const {
  KernelView v;
  v.nodes = nodes();
  v.points = quadrature_points();
  v.start = t_.start.data();
  v.node = t_.node.data();
  v.phi = t_.phi.data();
  v.dx = k_dx_.data();
  v.dy = k_dy_.data();
  v.w = t_.w.data();
  v.inv_volume = inv_volume_.data();
  v.mu = law_.mu;
  v.lambda = law_.lambda;
  v.projected = s_.projected_volume;
  v.maxwell = mat_.maxwell;
  return v;
}

double SoftModel::internal_forces(const Vec2* p, Vec2* f, MaxwellStep* mx) const {
  return kernel_single(kernel_view(), p, f, mx);
}

void SoftModel::internal_forces_batch(const Vec2* const* p, Vec2* const* f, double* energy,
                                      MaxwellStep* const* mx) const {
  kernel_batch(kernel_view(), p, f, energy, mx);
}

// Passes 2-5 of the remedy: project J to the nodes and back to the points,
// then the bulk pressure the same way (see the header). Returns the bulk
// energy [J/m].
double SoftModel::projected_pressure(const std::vector<double>& J, std::vector<double>& pbar) const {
  const int n = nodes();
  const int nq = static_cast<int>(t_.w.size());
  const double lambda = law_.lambda;
  thread_local std::vector<double> nodal, pi;
  nodal.assign(n, 0.0);
  for (int q = 0; q < nq; ++q)
    for (int k = t_.start[q]; k < t_.start[q + 1]; ++k) nodal[t_.node[k]] += t_.w[q] * t_.phi[k] * J[q];
  for (int i = 0; i < n; ++i) nodal[i] /= volume_[i];
  pi.resize(nq);
  double energy = 0;
  for (int q = 0; q < nq; ++q) {
    double Jb = 0;
    for (int k = t_.start[q]; k < t_.start[q + 1]; ++k) Jb += t_.phi[k] * nodal[t_.node[k]];
    if (!(Jb > 0))
      throw std::domain_error("soft grain: projected J = " + std::to_string(Jb) +
                              " <= 0 at quadrature point " + std::to_string(q) + " (inverted material)");
    const double lnJ = std::log(Jb);
    energy += t_.w[q] * 0.5 * lambda * lnJ * lnJ;
    pi[q] = lambda * lnJ / Jb;
  }
  nodal.assign(n, 0.0);
  for (int q = 0; q < nq; ++q)
    for (int k = t_.start[q]; k < t_.start[q + 1]; ++k) nodal[t_.node[k]] += t_.w[q] * t_.phi[k] * pi[q];
  for (int i = 0; i < n; ++i) nodal[i] /= volume_[i];
  pbar.resize(nq);
  for (int q = 0; q < nq; ++q) {
    double pb = 0;
    for (int k = t_.start[q]; k < t_.start[q + 1]; ++k) pb += t_.phi[k] * nodal[t_.node[k]];
    pbar[q] = pb;
  }
  return energy;
}

Mat2 SoftModel::deformation_gradient(const Vec2* p, int q) const {
  const Vec2 pm = mean(p, nodes());
  Mat2 F = Mat2::Zero();
  for (int k = t_.start[q]; k < t_.start[q + 1]; ++k) F += (p[t_.node[k]] - pm) * t_.dphi[k].transpose();
  return F;
}

std::vector<Mat2> SoftModel::cauchy_stress(const Vec2* p) const {
  const int nq = static_cast<int>(t_.w.size());
  std::vector<Mat2> sigma(nq);
  std::vector<double> J(nq), pbar;
  std::vector<Mat2> F(nq);
  for (int q = 0; q < nq; ++q) {
    F[q] = deformation_gradient(p, q);
    J[q] = F[q].determinant();
    if (!(J[q] > 0)) throw std::domain_error("soft grain: det F <= 0 (inverted material)");
  }
  if (s_.projected_volume) projected_pressure(J, pbar);
  for (int q = 0; q < nq; ++q) {
    const double pv = s_.projected_volume ? pbar[q] : law_.lambda * std::log(J[q]) / J[q];
    sigma[q] = law_.mu * (F[q] * F[q].transpose() - Mat2::Identity()) / J[q] + pv * Mat2::Identity();
  }
  return sigma;
}

// Power iteration on M^-1 K at the reference state, K y by a central
// difference of the internal forces (exact for the linearised operator up to
// O(eps^2)). The Rayleigh quotient y^T K y / y^T M y approaches the top
// eigenvalue from below; the start vector mixes every node so no mode is
// missed, and the iteration runs until the quotient changes by < 1e-6.
double SoftModel::estimate_max_frequency() const {
  const int n = nodes();
  std::vector<Vec2> y(n), fp(n), fm(n), pp(n), pmv(n);
  for (int i = 0; i < n; ++i)  // deterministic, non-smooth start
    y[i] = Vec2(std::sin(12.9898 * i + 1.0), std::cos(78.233 * i + 2.0));
  double lam = 0;
  for (int it = 0; it < 5000; ++it) {
    double ymax = 0;
    for (const Vec2& v : y) ymax = std::max(ymax, v.cwiseAbs().maxCoeff());
    const double eps = 1e-7 * s_.spacing / ymax;
    for (int i = 0; i < n; ++i) {
      pp[i] = X_[i] + eps * y[i];
      pmv[i] = X_[i] - eps * y[i];
    }
    internal_forces(pp.data(), fp.data());
    internal_forces(pmv.data(), fm.data());
    double yKy = 0, yMy = 0;
    for (int i = 0; i < n; ++i) {
      const Vec2 Ky = (fp[i] - fm[i]) / (2 * eps);
      yKy += y[i].dot(Ky);
      yMy += mass_[i] * y[i].squaredNorm();
      y[i] = Ky / mass_[i];
    }
    double ynew = 0;
    for (const Vec2& v : y) ynew = std::max(ynew, v.cwiseAbs().maxCoeff());
    for (Vec2& v : y) v /= ynew;  // keep it O(1): the growth per iteration is ~w^2
    const double next = yKy / yMy;
    const bool done = it > 20 && std::abs(next - lam) < 1e-6 * next;
    lam = next;
    if (done) break;
  }
  return std::sqrt(std::max(lam, 0.0));
}

double SoftModel::contact_eigen_bound(double k) const {
  // Kc_IJ = k sum_b L_b phi_I(b) phi_J(b); Gershgorin on M^-1 Kc row I.
  std::vector<double> row(nodes(), 0.0);
  for (int b = 0; b < ring_.size(); ++b) {
    double abs_sum = 0;
    for (int e = ring_.start[b]; e < ring_.start[b + 1]; ++e) abs_sum += std::abs(ring_.phi[e]);
    for (int e = ring_.start[b]; e < ring_.start[b + 1]; ++e)
      row[ring_.node[e]] += k * ring_len_[b] * std::abs(ring_.phi[e]) * abs_sum;
  }
  double best = 0;
  for (int i = 0; i < nodes(); ++i) best = std::max(best, row[i] / mass_[i]);
  return best;
}

}  // namespace sg::mf
