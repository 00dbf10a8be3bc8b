#include "contact/shape_query.hpp"

#include <algorithm>
#include <cmath>

namespace sg {
using geom::Vec2;

ShapeQuery::ShapeQuery(const geom::Contour& outline, double reach, double smooth, bool classify_cells) {
  assign(outline.data(), static_cast<int>(outline.size()), reach, smooth, classify_cells);
}

// Every buffer keeps its capacity: soft outlines are rebuilt every step.
void ShapeQuery::assign(const Vec2* outline, int n, double reach, double smooth, bool classify_cells) {
  v_.assign(outline, outline + n);
  reach_ = reach;
  smooth_ = smooth;
  auto next = [n](int i) { return i + 1 == n ? 0 : i + 1; };
  edge_n_.resize(n);
  vert_n_.resize(n);
  Vec2 lo = v_[0], hi = v_[0];
  for (int i = 0; i < n; ++i) {
    const Vec2 e = v_[next(i)] - v_[i];
    edge_n_[i] = Vec2(e.y(), -e.x()).normalized();  // right of a CCW edge = outside
    lo = lo.cwiseMin(v_[i]);
    hi = hi.cwiseMax(v_[i]);
  }
  for (int i = 0; i < n; ++i) vert_n_[i] = (edge_n_[i == 0 ? n - 1 : i - 1] + edge_n_[i]).normalized();
  edges_.resize(n);
  for (int i = 0; i < n; ++i) {
    edges_[i].a = v_[i];
    edges_[i].ab = v_[next(i)] - v_[i];
    edges_[i].len2 = edges_[i].ab.squaredNorm();
  }
  inner_lo_ = lo;
  inner_hi_ = hi;
  lo = lo.array() - reach_;
  hi = hi.array() + reach_;
  // Cells of about reach/2 keep each list short; at most 64 x 64.
  const Vec2 ext = hi - lo;
  cell_ = std::max({ext.x() / 64, ext.y() / 64, std::min(0.5 * reach_, std::max(ext.x(), ext.y()) / 4)});
  lo_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell_)));
  // Counting sort of (cell, edge) entries: edges in index order per cell.
  // Cell range of each edge's box grown by the reach: x0, x1, y0, y1.
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  edge_cells_.resize(4 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec2 a = v_[i], b = v_[next(i)];
    const Vec2 elo = a.cwiseMin(b).array() - reach_, ehi = a.cwiseMax(b).array() + reach_;
    std::int32_t* r = &edge_cells_[4 * static_cast<std::size_t>(i)];
    r[0] = std::max(0, static_cast<int>(std::floor((elo.x() - lo_.x()) / cell_)));
    r[1] = std::min(nx_ - 1, static_cast<int>(std::floor((ehi.x() - lo_.x()) / cell_)));
    r[2] = std::max(0, static_cast<int>(std::floor((elo.y() - lo_.y()) / cell_)));
    r[3] = std::min(ny_ - 1, static_cast<int>(std::floor((ehi.y() - lo_.y()) / cell_)));
  }
  // Local restrict pointers: an int store may alias nx_ and the vectors'
  // data pointers, which the compiler would reload for every entry.
  const std::size_t nx = static_cast<std::size_t>(nx_);
  const std::int32_t* __restrict range = edge_cells_.data();
  cell_start_.assign(cells + 1, 0);
  std::int32_t* __restrict start = cell_start_.data();
  for (int i = 0; i < n; ++i) {
    const std::int32_t* r = range + 4 * static_cast<std::size_t>(i);
    for (int y = r[2]; y <= r[3]; ++y)
      for (int x = r[0]; x <= r[1]; ++x) ++start[static_cast<std::size_t>(y) * nx + x + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  cell_edges_.resize(cell_start_[cells]);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  std::int32_t* __restrict fill = fill_.data();
  std::int32_t* __restrict list = cell_edges_.data();
  for (int i = 0; i < n; ++i) {
    const std::int32_t* r = range + 4 * static_cast<std::size_t>(i);
    for (int y = r[2]; y <= r[3]; ++y)
      for (int x = r[0]; x <= r[1]; ++x) list[fill[static_cast<std::size_t>(y) * nx + x]++] = i;
  }
  fine_outside_.clear();
  // A cell no edge's box touches is wholly inside or wholly outside: its
  // centre decides.
  cell_outside_.assign(cells, 0);
  for (int y = 0; y < ny_ && classify_cells; ++y)
    for (int x = 0; x < nx_; ++x) {
      const Vec2 clo = lo_ + cell_ * Vec2(x, y), chi = clo + Vec2(cell_, cell_);
      bool touched = false;
      for (int i = 0; i < n && !touched; ++i) {
        const Vec2 a = v_[i], b = v_[(i + 1) % n];
        const Vec2 elo = a.cwiseMin(b), ehi = a.cwiseMax(b);
        touched = elo.x() <= chi.x() && ehi.x() >= clo.x() && elo.y() <= chi.y() && ehi.y() >= clo.y();
      }
      if (!touched && !geom::contains(v_, 0.5 * (clo + chi))) cell_outside_[static_cast<std::size_t>(y) * nx_ + x] = 1;
    }
  if (classify_cells) classify_fine_cells();
}

// A fine cell is wholly outside when its centre is outside and farther from
// the outline than its half diagonal (plus a margin for the rounding of the
// cell index). The side and distance come from nearest(), the query's own
// answer, so the fast path never disagrees with it.
void ShapeQuery::classify_fine_cells() {
  const int fnx = nx_ * kFine, fny = ny_ * kFine;
  const double fine = cell_ / kFine, clear = 0.5 * std::sqrt(2.0) * fine * (1 + 1e-6);
  fine_outside_.assign((static_cast<std::size_t>(fnx) * fny + 63) / 64, 0);
  for (int y = 0; y < fny; ++y)
    for (int x = 0; x < fnx; ++x) {
      const std::size_t c = static_cast<std::size_t>(y / kFine) * nx_ + x / kFine;
      const Vec2 centre = lo_ + fine * Vec2(x + 0.5, y + 0.5);
      Nearest m;
      const bool out = cell_outside_[c] ? true
                       : nearest(centre, c, m) ? m.sigma < 0 && m.dmin > clear
                                               : reach_ > clear && !geom::contains(v_, centre);
      const std::size_t bit = static_cast<std::size_t>(y) * fnx + x;
      if (out) fine_outside_[bit / 64] |= std::uint64_t{1} << (bit % 64);
    }
}

// fx, fy: the point in cell units, inside the grid.
bool ShapeQuery::fine_outside(double fx, double fy) const {
  const std::size_t bit = static_cast<std::size_t>(fy * kFine) * (static_cast<std::size_t>(nx_) * kFine) +
                          static_cast<std::size_t>(fx * kFine);
  return (fine_outside_[bit / 64] >> (bit % 64)) & 1;
}

// The grid cell of p, and p in cell units; false when p is off the grid
// (then farther than the reach from the outline).
bool ShapeQuery::locate(const Vec2& p, std::size_t& c, double& fx, double& fy) const {
  fx = (p.x() - lo_.x()) / cell_;
  fy = (p.y() - lo_.y()) / cell_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return false;
  c = static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx);
  return true;
}

bool ShapeQuery::inside(const Vec2& p, ShapeHit& hit, Probe* probe) const {
  std::size_t c;
  double fx, fy;
  if (!locate(p, c, fx, fy)) return false;
  if (cell_outside_[c] || (!fine_outside_.empty() && fine_outside(fx, fy))) return false;
  Nearest local;
  Nearest& m = probe ? probe->m : local;
  if (!nearest(p, c, m)) return false;
  if (m.sigma < 0) {  // outside: no blending needed now
    if (probe) probe->p = p, probe->cell = c, probe->valid = true;
    return false;
  }
  finish(p, c, m, hit);
  return hit.depth > 0;
}

bool ShapeQuery::signed_depth(const Probe& probe, ShapeHit& hit) const {
  finish(probe.p, probe.cell, probe.m, hit);
  return std::abs(hit.depth) <= reach_;
}

bool ShapeQuery::signed_depth(const Vec2& p, ShapeHit& hit) const {
  std::size_t c;
  double fx, fy;
  if (!locate(p, c, fx, fy)) return false;
  Nearest m;
  if (!nearest(p, c, m)) return false;
  finish(p, c, m, hit);
  return std::abs(hit.depth) <= reach_;
}

bool ShapeQuery::within(const Vec2& p, double margin) const {
  std::size_t c;
  double fx, fy;
  if (!locate(p, c, fx, fy)) return false;
  Nearest m;
  if (!nearest(p, c, m)) return false;
  return m.sigma > 0 || m.dmin <= margin;
}

// Nearest listed edge within the reach, the side of p by the closest
// feature, and the distance to the second-nearest edge.
bool ShapeQuery::nearest(const Vec2& p, std::size_t c, Nearest& m) const {
  const int n = static_cast<int>(v_.size());
  double best = reach_ * reach_, second = INFINITY, best_t = 0;
  int best_edge = -1;
  const std::int32_t k0 = cell_start_[c], k1 = cell_start_[c + 1];
  const bool keep = k1 - k0 <= kKept;
  m.kept = keep ? k1 - k0 : 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    const int i = cell_edges_[k];
    const Edge& e = edges_[i];
    const double t = std::clamp((p - e.a).dot(e.ab) / e.len2, 0.0, 1.0);
    const Vec2 off = e.a + t * e.ab - p;
    const double d2 = off.squaredNorm();
    if (keep) {
      m.off[k - k0] = off;
      m.off2[k - k0] = d2;
    }
    if (d2 < best) {
      second = best_edge >= 0 ? best : second;
      best = d2;
      best_edge = i;
      best_t = t;
    } else if (d2 < second) {
      second = d2;
    }
  }
  if (best_edge < 0) return false;
  m.q = edges_[best_edge].a + best_t * edges_[best_edge].ab;
  m.feature_n = best_t <= 0.0   ? vert_n_[best_edge]
                : best_t >= 1.0 ? vert_n_[(best_edge + 1) % n]
                                : edge_n_[best_edge];
  m.sigma = (p - m.q).dot(m.feature_n) < 0 ? 1.0 : -1.0;  // +1 inside
  m.edge = best_edge;
  m.t = best_t;
  m.dmin = std::sqrt(best);
  m.second = std::sqrt(second);
  return true;
}

// Blended depth and its gradient from the nearest edge (see the header).
void ShapeQuery::finish(const Vec2& p, std::size_t c, const Nearest& m, ShapeHit& hit) const {
  const double dmin = m.dmin;
  hit.edge = m.edge;
  hit.t = m.t;
  if (dmin <= 1e-300) {
    hit.depth = 0;
    hit.normal = m.feature_n;
    hit.grad = 1;
    return;
  }
  const Vec2 u1 = (p - m.q) / dmin;  // grad of the nearest distance
  Vec2 grad_d = u1;
  double d = dmin;
  // The blend changes d by less than eps exp(-(d_2 - d_min)/eps): skip it
  // when the second-nearest edge is 30 eps farther (a relative 1e-13).
  if (smooth_ > 0 && m.second - dmin < 30 * smooth_) {
    double S = 0;
    Vec2 wu(0, 0);
    const std::int32_t k0 = cell_start_[c];
    for (std::int32_t k = k0; k < cell_start_[c + 1]; ++k) {
      Vec2 r;
      double di;
      if (m.kept > 0) {  // the offsets nearest() found, negated: r = p - nearest point
        r = -m.off[k - k0];
        di = std::sqrt(m.off2[k - k0]);
      } else {
        const Edge& ed = edges_[cell_edges_[k]];
        const double t = std::clamp((p - ed.a).dot(ed.ab) / ed.len2, 0.0, 1.0);
        r = p - (ed.a + t * ed.ab);
        di = r.norm();
      }
      // exp(-0) is 1: the nearest edge (and a vertex's second edge) need no call.
      const double w = di == dmin ? 1.0 : std::exp(-(di - dmin) / smooth_);
      if (w < 1e-300 || di <= 1e-300) continue;
      S += w;
      wu += w * r / di;
    }
    if (S > 0) {
      wu /= S;
      const double lnS = std::log(S), e = std::exp(-dmin / smooth_);
      d = dmin - smooth_ * lnS * (1 - e);
      grad_d = u1 + (wu - u1) * (1 - e) - lnS * e * u1;
    }
  }
  if (d <= 0) {  // within ~eps of a vertex with several near edges: on the outline
    hit.depth = 0;
    hit.normal = m.feature_n;
    hit.grad = 0;
    return;
  }
  // -grad(signed depth) = -sigma grad_d: outward on both sides.
  const Vec2 out = -m.sigma * grad_d;
  hit.grad = out.norm();
  hit.normal = hit.grad > 0 ? Vec2(out / hit.grad) : m.feature_n;
  hit.depth = m.sigma * d;
}

}  // namespace sg
