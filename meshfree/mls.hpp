#pragma once
// Moving least squares (MLS) shape functions for EFG soft grains.
//
// MLS shape functions are NOT interpolating: phi_I(x_J) != delta_IJ. The nodal
// parameters u_I of a soft body are therefore not nodal displacements; the
// displacement at any point, the nodes themselves included, is
//     u(x) = sum_I phi_I(x) u_I,
// and a later stage (update_contours) computes boundary positions through the
// shape functions, as does the distribution of contact forces onto u_I.
//
// Formulas (linear basis, m = 3), for an evaluation point x:
//   r_I = |x - x_I| / R_I,  R_I = support_factor * spacing_I          [m]
//   w(r) = 2/3 - 4 r^2 + 4 r^3                 for r <= 1/2
//        = 4/3 - 4 r + 4 r^2 - 4/3 r^3         for 1/2 < r <= 1, 0 beyond (C2)
//   p_I  = [1, (x_I - x)/L, (y_I - y)/L]  basis shifted to x and scaled by the
//          largest support radius L in play, so A is O(1) whatever the units
//   A    = sum_I w_I p_I p_I^T,  B_I = w_I p_I
//   phi_I = p(x)^T A^{-1} B_I = gamma . B_I, gamma = A^{-1} p(x), p(x) = e_1
// The exact gradient treats the shift as fixed (MLS with an affinely
// transformed basis gives the same phi), so p(x),k = e_{k+1} / L and
//   gamma,k = A^{-1} (p,k - A,k gamma),  A,k = sum_I w_I,k p_I p_I^T
//   phi_I,k = gamma,k . B_I + gamma . (w_I,k p_I).
// Consistency: sum phi_I = 1, sum phi_I x_I = x, sum grad phi_I = 0,
// sum grad phi_I x_I^T = I (to round-off where A is well conditioned).
#include "meshfree/node_cloud.hpp"

#include <vector>

namespace sg::mf {

struct MlsSettings {
  double support_factor = 2.5;  // [-] R_I = support_factor * spacing_I
  int min_neighbours = 4;       // [-] fewest nodes with w > 0 accepted at a point (>= 3)
  double max_condition = 1e10;  // [-] largest accepted condition number of A (scaled basis)
};

struct ShapeValues {
  std::vector<int> nodes;         // nodes with x inside their support (w > 0)
  std::vector<double> phi;        // [-] phi_I(x)
  std::vector<geom::Vec2> dphi;   // [1/m] gradient of phi_I at x
};

class Mls {
 public:
  // Copies the node positions and radii: the Mls does not refer to c later.
  // Throws std::invalid_argument for an empty cloud, sizes that disagree,
  // spacing not > 0 or out-of-range settings.
  Mls(const NodeCloud& c, MlsSettings s = {});

  // Throws std::runtime_error naming the point when it has fewer than
  // min_neighbours nodes in support, or when A is ill-conditioned
  // (collinear neighbours), e.g.
  // "MLS at (0.01, 0): only 2 nodes in support, need >= 4; increase support_factor".
  ShapeValues evaluate(const geom::Vec2& x) const;

  double support_radius(int node) const;  // [m]
  const MlsSettings& settings() const { return s_; }

 private:
  std::vector<int> neighbours(const geom::Vec2& x) const;
  struct Moments;  // per-point weights, basis and moment matrix (mls.cpp)
  Moments moments(const geom::Vec2& x, const std::vector<int>& nodes) const;
  void build_grid();

  MlsSettings s_;
  std::vector<geom::Vec2> x_;  // [m] node positions
  std::vector<double> R_;      // [m] support radii
  // Uniform cell grid (counting sort) with cells of the largest radius, so a
  // query reads only the 3 x 3 cells around the point.
  geom::Vec2 origin_{0, 0};    // [m] lower-left corner of cell (0, 0)
  double cell_ = 0;            // [m] cell size
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;  // size nx*ny + 1, offsets into cell_nodes_
  std::vector<int> cell_nodes_;
};

// Cubic spline weight w(r) and dw/dr divided by r (finite at r = 0).
double cubic_spline(double r);
double cubic_spline_dr_over_r(double r);

}  // namespace sg::mf
