#include "meshfree/mls.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sg::mf {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

void check_settings(const MlsSettings& s) {
  if (!(s.support_factor > 0) || !std::isfinite(s.support_factor))
    throw std::invalid_argument("MLS: support_factor must be a finite value > 0");
  if (s.min_neighbours < 3)
    throw std::invalid_argument("MLS: min_neighbours must be >= 3 (linear basis has 3 terms)");
  if (!(s.max_condition > 1)) throw std::invalid_argument("MLS: max_condition must be > 1");
}

void check_cloud(const NodeCloud& c) {
  if (c.x.empty()) throw std::invalid_argument("MLS: the node cloud is empty");
  if (c.spacing.size() != c.x.size())
    throw std::invalid_argument("MLS: node cloud has " + std::to_string(c.x.size()) + " positions but " +
                                std::to_string(c.spacing.size()) + " spacings");
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (!c.x[i].allFinite() || !(c.spacing[i] > 0) || !std::isfinite(c.spacing[i]))
      throw std::invalid_argument("MLS: node " + std::to_string(i) +
                                  " has a non-finite position or a spacing not > 0");
}

std::string where(const geom::Vec2& x) {
  std::ostringstream o;
  o.precision(6);
  o << "MLS at (" << x.x() << ", " << x.y() << "): ";
  return o.str();
}


void check_conditioning(const Mat3& A, const geom::Vec2& x, std::size_t n, double max_condition) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(A, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (lo > 0 && hi <= max_condition * lo) return;
  const double condition = lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
  std::ostringstream o;
  o.precision(3);
  o << where(x) << "moment matrix is ill-conditioned (condition " << condition << " > " << max_condition
    << ") with " << n << " nodes in support (collinear neighbours?); increase support_factor";
  throw std::runtime_error(o.str());
}

}  // namespace

double cubic_spline(double r) {
  if (r <= 0.5) return 2.0 / 3.0 - 4 * r * r + 4 * r * r * r;
  if (r <= 1.0) return 4.0 / 3.0 - 4 * r + 4 * r * r - 4.0 / 3.0 * r * r * r;
  return 0;
}

double cubic_spline_dr_over_r(double r) {
  if (r <= 0.5) return -8 + 12 * r;
  if (r <= 1.0) return (-4 + 8 * r - 4 * r * r) / r;
  return 0;
}

// Everything about one evaluation point that the shape functions need.
struct Mls::Moments {
  std::vector<Vec3> p;           // [-] scaled shifted basis at each support node
  std::vector<double> w;         // [-] weights
  std::vector<geom::Vec2> dw;    // [1/m] weight gradients
  Mat3 A = Mat3::Zero();         // [-] moment matrix
  Mat3 dA[2] = {Mat3::Zero(), Mat3::Zero()};  // [1/m] its x and y derivatives
  double L = 0;                  // [m] basis length scale
};

Mls::Mls(const NodeCloud& c, MlsSettings s) : s_(s), x_(c.x) {
  check_settings(s_);
  check_cloud(c);
  R_.resize(x_.size());
  for (std::size_t i = 0; i < x_.size(); ++i) R_[i] = s_.support_factor * c.spacing[i];
  build_grid();
}

double Mls::support_radius(int node) const { return R_.at(static_cast<std::size_t>(node)); }

void Mls::build_grid() {
  geom::Vec2 lo = x_.front(), hi = x_.front();
  for (const geom::Vec2& p : x_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Cells no smaller than the largest radius keep queries to 3 x 3 cells; the
  // floor at extent/1024 bounds the grid's memory for sparse, spread clouds.
  const double extent = (hi - lo).maxCoeff();  // [m]
  cell_ = std::max(*std::max_element(R_.begin(), R_.end()), extent / 1024);
  origin_ = lo;
  nx_ = static_cast<int>((hi.x() - lo.x()) / cell_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / cell_) + 1;
  std::vector<int> cell_of(x_.size());
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const int ix = std::min(nx_ - 1, static_cast<int>((x_[i].x() - lo.x()) / cell_));
    const int iy = std::min(ny_ - 1, static_cast<int>((x_[i].y() - lo.y()) / cell_));
    cell_of[i] = iy * nx_ + ix;
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  cell_nodes_.resize(x_.size());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < x_.size(); ++i) cell_nodes_[fill[cell_of[i]]++] = static_cast<int>(i);
}

// Nodes with |x - x_I| < R_I, in increasing index order (deterministic sums).
std::vector<int> Mls::neighbours(const geom::Vec2& x) const {
  const double fx = std::floor((x.x() - origin_.x()) / cell_);
  const double fy = std::floor((x.y() - origin_.y()) / cell_);
  std::vector<int> out;
  // Far outside the grid (also guards the int conversion): no node reaches.
  if (fx < -1 || fy < -1 || fx > nx_ || fy > ny_) return out;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  for (int iy = std::max(0, cy - 1); iy <= std::min(ny_ - 1, cy + 1); ++iy)
    for (int ix = std::max(0, cx - 1); ix <= std::min(nx_ - 1, cx + 1); ++ix) {
      const int k = iy * nx_ + ix;
      for (int a = cell_start_[k]; a < cell_start_[k + 1]; ++a) {
        const int i = cell_nodes_[a];
        if ((x - x_[i]).squaredNorm() < R_[i] * R_[i]) out.push_back(i);
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

Mls::Moments Mls::moments(const geom::Vec2& x, const std::vector<int>& nodes) const {
  double L = 0;  // [m] basis length scale: keeps A O(1) in any units
  for (int i : nodes) L = std::max(L, R_[i]);
  Moments m;
  m.L = L;
  for (int i : nodes) {
    const geom::Vec2 d = x - x_[i];  // [m]
    const double r = d.norm() / R_[i];
    const Vec3 p(1, -d.x() / L, -d.y() / L);
    const double w = cubic_spline(r);
    const geom::Vec2 dw = cubic_spline_dr_over_r(r) * d / (R_[i] * R_[i]);
    const Mat3 ppt = p * p.transpose();
    m.A += w * ppt;
    m.dA[0] += dw.x() * ppt;
    m.dA[1] += dw.y() * ppt;
    m.p.push_back(p);
    m.w.push_back(w);
    m.dw.push_back(dw);
  }
  return m;
}

ShapeValues Mls::evaluate(const geom::Vec2& x) const {
  if (!x.allFinite()) throw std::runtime_error(where(x) + "the point is not finite");
  ShapeValues sv;
  sv.nodes = neighbours(x);
  const std::size_t n = sv.nodes.size();
  if (n < static_cast<std::size_t>(s_.min_neighbours))
    throw std::runtime_error(where(x) + "only " + std::to_string(n) + " nodes in support, need >= " +
                             std::to_string(s_.min_neighbours) + "; increase support_factor");
  const Moments m = moments(x, sv.nodes);
  check_conditioning(m.A, x, n, s_.max_condition);

  // gamma = A^-1 p(x) with p(x) = e_1 in the shifted basis; its derivatives
  // from A gamma = p(x): gamma,k = A^-1 (p,k - A,k gamma), p,k = e_{k+1} / L.
  const Eigen::LDLT<Mat3> A(m.A);
  const Vec3 gamma = A.solve(Vec3::UnitX());
  const Vec3 dgamma[2] = {A.solve(Vec3::UnitY() / m.L - m.dA[0] * gamma),
                          A.solve(Vec3::UnitZ() / m.L - m.dA[1] * gamma)};
  sv.phi.resize(n);
  sv.dphi.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const double gp = gamma.dot(m.p[a]);
    sv.phi[a] = m.w[a] * gp;
    sv.dphi[a] = m.w[a] * geom::Vec2(dgamma[0].dot(m.p[a]), dgamma[1].dot(m.p[a])) + m.dw[a] * gp;
  }
  return sv;
}

}  // namespace sg::mf
