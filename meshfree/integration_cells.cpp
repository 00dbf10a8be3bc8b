#include "meshfree/integration_cells.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <stdexcept>
#include <utility>
#include <string>

namespace sg::mf {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;  // info: node index
// Face info: nesting depth inside the ring, -1 until reached (0 outside, 1 inside).
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Constrained_triangulation_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;

void check_cloud(const NodeCloud& c, int order) {
  if (order != 1 && order != 2)
    throw std::invalid_argument("integration cells: quadrature order must be 1 or 2, got " +
                                std::to_string(order));
  if (c.boundary_count < 3 || c.boundary_count > static_cast<int>(c.x.size()))
    throw std::invalid_argument("integration cells: boundary_count " + std::to_string(c.boundary_count) +
                                " must be >= 3 and <= the node count " + std::to_string(c.x.size()));
  for (const geom::Vec2& p : c.x)
    if (!p.allFinite()) throw std::invalid_argument("integration cells: node position is not finite");
}

// Vertex handle of every node. CGAL merges coincident points, which would
// leave a node outside all cells (no quadrature support): that is an error.
std::vector<Cdt::Vertex_handle> vertex_of_node(const Cdt& cdt, std::size_t n) {
  std::vector<Cdt::Vertex_handle> v(n);
  for (auto it = cdt.finite_vertices_begin(); it != cdt.finite_vertices_end(); ++it)
    v[static_cast<std::size_t>(it->info())] = it;
  for (std::size_t i = 0; i < n; ++i)
    if (v[i] == Cdt::Vertex_handle())
      throw std::invalid_argument("integration cells: node " + std::to_string(i) +
                                  " coincides with another node");
  return v;
}

// Range insertion sorts the points spatially (near-linear time).
Cdt triangulate(const NodeCloud& c) {
  std::vector<std::pair<K::Point_2, int>> pts;
  pts.reserve(c.x.size());
  for (std::size_t i = 0; i < c.x.size(); ++i)
    pts.emplace_back(K::Point_2(c.x[i].x(), c.x[i].y()), static_cast<int>(i));
  Cdt cdt;
  cdt.insert(pts.begin(), pts.end());
  const std::vector<Cdt::Vertex_handle> v = vertex_of_node(cdt, c.x.size());
  const int nb = c.boundary_count;
  for (int i = 0; i < nb; ++i) cdt.insert_constraint(v[i], v[(i + 1) % nb]);
  return cdt;
}

// Flood fill from the infinite face: crossing a constrained (ring) edge
// deepens the nesting by one, so faces at odd depth are inside the ring.
// O(N), unlike a point-in-polygon test per triangle.
void mark_depth(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::vector<Cdt::Face_handle> next{cdt.infinite_face()};
  for (int depth = 0; !next.empty(); ++depth) {
    std::vector<Cdt::Face_handle> queue = std::move(next), deeper;
    while (!queue.empty()) {
      const Cdt::Face_handle f = queue.back();
      queue.pop_back();
      if (f->info() != -1) continue;
      f->info() = depth;
      for (int e = 0; e < 3; ++e) {
        const Cdt::Face_handle g = f->neighbor(e);
        if (g->info() == -1) (cdt.is_constrained({f, e}) ? deeper : queue).push_back(g);
      }
    }
    next = std::move(deeper);
  }
}

double triangle_area(const geom::Vec2& a, const geom::Vec2& b, const geom::Vec2& d) {
  const geom::Vec2 u = b - a, w = d - a;
  return 0.5 * (u.x() * w.y() - u.y() * w.x());
}

void add_points(const std::array<geom::Vec2, 3>& p, double area, int cell, int order, Cells& out) {
  if (order == 1) {
    out.qp.push_back({(p[0] + p[1] + p[2]) / 3.0, area, cell});
    return;
  }
  for (int k = 0; k < 3; ++k) {
    const geom::Vec2 x = (2.0 / 3.0) * p[k] + (1.0 / 6.0) * (p[(k + 1) % 3] + p[(k + 2) % 3]);
    out.qp.push_back({x, area / 3.0, cell});
  }
}

}  // namespace

Cells make_cells(const NodeCloud& c, int order) {
  check_cloud(c, order);
  Cdt cdt = triangulate(c);
  mark_depth(cdt);
  Cells out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    // Outside faces fill the concavities between the ring and the convex hull.
    if (f->info() % 2 != 1) continue;
    const std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const std::array<geom::Vec2, 3> p{c.x[t[0]], c.x[t[1]], c.x[t[2]]};
    const double area = triangle_area(p[0], p[1], p[2]);  // [m^2] > 0: CGAL faces are CCW
    const int cell = static_cast<int>(out.tri.size());
    out.tri.push_back(t);
    add_points(p, area, cell, order, out);
  }
  return out;
}

}  // namespace sg::mf
