#include "contact/broad_phase.hpp"

#include <algorithm>
#include <cmath>

namespace sg {
using geom::Vec2;

std::vector<CandidatePair> find_candidates(const std::vector<Aabb>& bodies,
                                           const std::vector<Aabb>& walls, double margin) {
  std::vector<CandidatePair> out;
  const int n = static_cast<int>(bodies.size());
  if (n > 0) {
    std::vector<Aabb> box(n);
    Vec2 lo = bodies[0].lo, hi = bodies[0].hi;
    double cell = 0;
    for (int i = 0; i < n; ++i) {
      box[i] = bodies[i].inflated(margin);
      lo = lo.cwiseMin(box[i].lo);
      hi = hi.cwiseMax(box[i].hi);
      cell = std::max({cell, box[i].hi.x() - box[i].lo.x(), box[i].hi.y() - box[i].lo.y()});
    }
    cell = std::max(cell, 1e-12);
    // Far-flung bodies must not make the grid huge: cap the cell count.
    const Vec2 ext = hi - lo;
    cell = std::max({cell, ext.x() / 4096, ext.y() / 4096});
    const int nx = static_cast<int>(ext.x() / cell) + 1, ny = static_cast<int>(ext.y() / cell) + 1;
    auto cell_of = [&](int i, int& cx, int& cy) {
      const Vec2 c = 0.5 * (box[i].lo + box[i].hi);
      cx = std::min(nx - 1, static_cast<int>((c.x() - lo.x()) / cell));
      cy = std::min(ny - 1, static_cast<int>((c.y() - lo.y()) / cell));
    };
    // Counting sort of bodies by cell: deterministic and allocation-light.
    std::vector<int> start(static_cast<std::size_t>(nx) * ny + 1, 0), order(n), cid(n);
    for (int i = 0; i < n; ++i) {
      int cx, cy;
      cell_of(i, cx, cy);
      cid[i] = cy * nx + cx;
      ++start[cid[i] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i) order[fill[cid[i]]++] = i;
    for (int i = 0; i < n; ++i) {
      const int cx = cid[i] % nx, cy = cid[i] / nx;
      for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
          const int c = y * nx + x;
          for (int k = start[c]; k < start[c + 1]; ++k) {
            const int j = order[k];
            if (j > i && box[i].overlaps(box[j])) out.push_back({i, j});
          }
        }
    }
    std::sort(out.begin(), out.end());
  }
  for (int i = 0; i < n; ++i) {
    const Aabb bi = bodies[i].inflated(margin);
    for (int w = 0; w < static_cast<int>(walls.size()); ++w)
      if (bi.overlaps(walls[w].inflated(margin))) out.push_back({i, -(w + 1)});
  }
  return out;
}

}  // namespace sg
