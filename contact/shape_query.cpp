#include "contact/shape_query.hpp"

#include <algorithm>
#include <cmath>

namespace sg {
using geom::Vec2;

ShapeQuery::ShapeQuery(const geom::Contour& outline, double reach, double smooth, bool classify_cells,
                       double margin)
    : v_(outline), reach_(reach), smooth_(smooth), margin_(margin), classify_(classify_cells) {
  build();
}

bool ShapeQuery::move(const Vec2* pts) {
  const std::size_t n = v_.size();
  std::copy(pts, pts + n, v_.begin());
  // 0.999: the cell lists cover reach + margin; the slack (a thousandth of
  // the margin) dwarfs the round-off of the cell indices.
  const double allowed = 0.999 * margin_;
  for (std::size_t i = 0; i < n; ++i)
    if ((v_[i] - built_[i]).squaredNorm() >= allowed * allowed) {
      build();
      return true;
    }
  return false;
}

Vec2 ShapeQuery::edge_normal(int i) const {
  const int n = static_cast<int>(v_.size());
  const Vec2 e = v_[(i + 1) % n] - v_[i];
  return Vec2(e.y(), -e.x()).normalized();  // right of a CCW edge = outside
}

Vec2 ShapeQuery::vertex_normal(int i) const {
  const int n = static_cast<int>(v_.size());
  return (edge_normal((i + n - 1) % n) + edge_normal(i)).normalized();  // pseudo-normal
}

// The grid around the current vertices: every edge in each cell within
// reach + margin of the edge's box (counting sort: edges in index order per
// cell), and the cells no vertex can reach within the margin classified.
void ShapeQuery::build() {
  built_ = v_;
  const int n = static_cast<int>(v_.size());
  const double pad = reach_ + margin_;
  Vec2 lo = v_[0], hi = v_[0];
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(v_[i]);
    hi = hi.cwiseMax(v_[i]);
  }
  lo = lo.array() - pad;
  hi = hi.array() + pad;
  // Cells of about reach/2 keep each list short; at most 64 x 64.
  const Vec2 ext = hi - lo;
  cell_ = std::max({ext.x() / 64, ext.y() / 64, std::min(0.5 * reach_, std::max(ext.x(), ext.y()) / 4)});
  lo_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell_)));
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  auto for_cells_of = [&](int i, auto&& fn) {
    const Vec2 a = v_[i], b = v_[(i + 1) % n];
    const Vec2 elo = a.cwiseMin(b).array() - pad, ehi = a.cwiseMax(b).array() + pad;
    const int x0 = std::max(0, static_cast<int>(std::floor((elo.x() - lo_.x()) / cell_)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((ehi.x() - lo_.x()) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((elo.y() - lo_.y()) / cell_)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((ehi.y() - lo_.y()) / cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) fn(static_cast<std::size_t>(y) * nx_ + x);
  };
  cell_start_.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) for_cells_of(i, [&](std::size_t c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_edges_.resize(cell_start_[cells]);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) for_cells_of(i, [&](std::size_t c) { cell_edges_[fill_[c]++] = i; });
  // A cell that no edge's box, grown by the margin, touches is wholly inside
  // or wholly outside the outline, and stays so while no vertex moves more
  // than the margin (the outline never crosses the cell): its centre decides.
  cell_outside_.assign(cells, 0);
  for (int y = 0; y < ny_ && classify_; ++y)
    for (int x = 0; x < nx_; ++x) {
      const Vec2 clo = lo_ + cell_ * Vec2(x, y), chi = clo + Vec2(cell_, cell_);
      bool touched = false;
      for (int i = 0; i < n && !touched; ++i) {
        const Vec2 a = v_[i], b = v_[(i + 1) % n];
        const Vec2 elo = a.cwiseMin(b).array() - margin_, ehi = a.cwiseMax(b).array() + margin_;
        touched = elo.x() <= chi.x() && ehi.x() >= clo.x() && elo.y() <= chi.y() && ehi.y() >= clo.y();
      }
      if (!touched && !geom::contains(v_, 0.5 * (clo + chi))) cell_outside_[static_cast<std::size_t>(y) * nx_ + x] = 1;
    }
}

bool ShapeQuery::inside(const Vec2& p, ShapeHit& hit) const {
  const double fx = (p.x() - lo_.x()) / cell_, fy = (p.y() - lo_.y()) / cell_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return false;
  const std::size_t c = static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx);
  if (cell_outside_[c]) return false;
  Nearest m;
  Near near[kMaxNear];
  int count = 0;
  if (!nearest(p, c, m, near, count) || m.sigma < 0) return false;  // outside: no blending needed
  finish(p, c, m, near, count, hit);
  return hit.depth > 0;
}

bool ShapeQuery::signed_depth(const Vec2& p, ShapeHit& hit) const {
  const double fx = (p.x() - lo_.x()) / cell_, fy = (p.y() - lo_.y()) / cell_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return false;
  const std::size_t c = static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx);
  Nearest m;
  Near near[kMaxNear];
  int count = 0;
  if (!nearest(p, c, m, near, count)) return false;
  finish(p, c, m, near, count, hit);
  return std::abs(hit.depth) <= reach_;
}

// Nearest edge within the reach, the side of p by the closest feature, and
// the distance to the second-nearest edge within the reach; the edges within
// reach go to `near` in index order (count > kMaxNear: too many to keep).
bool ShapeQuery::nearest(const Vec2& p, std::size_t c, Nearest& m, Near* near, int& count) const {
  const int n = static_cast<int>(v_.size());
  const double reach2 = reach_ * reach_;
  double best = reach2, second = INFINITY, best_t = 0;
  int best_edge = -1;
  count = 0;
  for (std::int32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const int i = cell_edges_[k];
    const Vec2& a = v_[i];
    const Vec2& b = v_[i + 1 == n ? 0 : i + 1];
    // A listed edge out of reach plays no part; most are seen to be so from
    // their box alone (no division).
    const double bx = std::max({std::min(a.x(), b.x()) - p.x(), p.x() - std::max(a.x(), b.x()), 0.0});
    const double by = std::max({std::min(a.y(), b.y()) - p.y(), p.y() - std::max(a.y(), b.y()), 0.0});
    if (bx * bx + by * by >= reach2) continue;
    const Vec2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec2 r = p - (a + t * ab);
    const double d2 = r.squaredNorm();
    if (d2 >= reach2) continue;
    if (count < kMaxNear) near[count] = {r, d2};
    ++count;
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
  const Vec2& a = v_[best_edge];
  m.q = a + best_t * (v_[(best_edge + 1) % n] - a);
  m.feature_n = best_t <= 0.0   ? vertex_normal(best_edge)
                : best_t >= 1.0 ? vertex_normal((best_edge + 1) % n)
                                : edge_normal(best_edge);
  m.sigma = (p - m.q).dot(m.feature_n) < 0 ? 1.0 : -1.0;  // +1 inside
  m.edge = best_edge;
  m.t = best_t;
  m.dmin = std::sqrt(best);
  m.second = std::sqrt(second);
  return true;
}

// S = sum of exp(-(d_i - d_min)/eps) over the edges of cell c within reach,
// and wu = the same sum of weight times unit direction (the fallback of
// finish() when nearest() found more edges than it keeps).
double ShapeQuery::blend_sum(const Vec2& p, std::size_t c, double dmin, Vec2& wu) const {
  const int n = static_cast<int>(v_.size());
  const double reach2 = reach_ * reach_;
  double S = 0;
  for (std::int32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const int i = cell_edges_[k];
    const Vec2& a = v_[i];
    const Vec2& b = v_[i + 1 == n ? 0 : i + 1];
    const double bx = std::max({std::min(a.x(), b.x()) - p.x(), p.x() - std::max(a.x(), b.x()), 0.0});
    const double by = std::max({std::min(a.y(), b.y()) - p.y(), p.y() - std::max(a.y(), b.y()), 0.0});
    if (bx * bx + by * by >= reach2) continue;  // as in nearest()
    const Vec2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec2 r = p - (a + t * ab);
    const double d2 = r.squaredNorm();
    if (d2 >= reach2) continue;
    const double di = std::sqrt(d2);
    const double w = std::exp(-(di - dmin) / smooth_);
    if (w < 1e-300 || di <= 1e-300) continue;
    S += w;
    wu += w * r / di;
  }
  return S;
}

// Blended depth and its gradient from the nearest edge (see the header).
void ShapeQuery::finish(const Vec2& p, std::size_t c, const Nearest& m, const Near* near, int count,
                        ShapeHit& hit) const {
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
    if (count > kMaxNear) {
      S = blend_sum(p, c, dmin, wu);
    } else {
      for (int k = 0; k < count; ++k) {
        const double di = std::sqrt(near[k].d2);
        const double w = std::exp(-(di - dmin) / smooth_);
        if (w < 1e-300 || di <= 1e-300) continue;
        S += w;
        wu += w * near[k].r / di;
      }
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
