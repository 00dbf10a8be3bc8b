#include "core/contact_network.hpp"

#include "geometry/input_error.hpp"
#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sg {

const char* contact_type_name(ContactType t) {
  switch (t) {
    case ContactType::rigid_rigid: return "rigid_rigid";
    case ContactType::rigid_soft: return "rigid_soft";
    case ContactType::soft_soft: return "soft_soft";
    case ContactType::wall: return "wall";
  }
  return "?";
}

namespace {

// Mean distance between consecutive contour nodes of body i [m].
double node_spacing(const ContactNetwork& n, int i) {
  const int a = n.contour_start[i], m = n.contour_start[i + 1] - a;
  if (m < 2) return 0;
  double len = 0;
  for (int k = 0; k < m; ++k) len += (n.contour[a + (k + 1) % m] - n.contour[a + k]).norm();
  return len / m;
}

// Length of body i's contour between consecutive penetrating nodes [m]
// (exact for a flat face; a curved contact is short by less than one node
// spacing at each end).
double covered_length(const ContactNetwork& n, int i, std::vector<int>& nodes) {
  const int a = n.contour_start[i], m = n.contour_start[i + 1] - a;
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  double len = 0;
  for (int k : nodes)
    if (k >= 0 && k < m && std::binary_search(nodes.begin(), nodes.end(), (k + 1) % m))
      len += (n.contour[a + (k + 1) % m] - n.contour[a + k]).norm();
  return len;
}

ContactType type_of(const ContactNetwork& n, int a, int b) {
  if (b < 0) return ContactType::wall;
  const int soft = n.soft(a) + n.soft(b);
  return soft == 0 ? ContactType::rigid_rigid : soft == 1 ? ContactType::rigid_soft : ContactType::soft_soft;
}

// Single-linkage clusters of the points closer than `gap` [m].
int count_patches(const std::vector<NetPoint>& pts, int first, int count, double gap) {
  std::vector<int> parent(count);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (int i = 0; i < count; ++i)
    for (int j = i + 1; j < count; ++j)
      if ((pts[first + i].point - pts[first + j].point).norm() < gap) parent[root(i)] = root(j);
  int roots = 0;
  for (int i = 0; i < count; ++i) roots += root(i) == i;
  return roots;
}

// Resultant, normal, patches and length of contact c from its points.
void finish_contact(const ContactNetwork& n, const NetworkSettings& s, NetContact& c) {
  Vec2 F(0, 0), N(0, 0), P(0, 0);
  std::vector<int> nodes[2];
  for (int k = c.first; k < c.first + c.count; ++k) {
    const NetPoint& p = n.points[k];
    F += p.force;
    N += p.fn * p.normal;
    P += p.point;
    if (p.depth > 0 && p.node >= 0) nodes[p.pass].push_back(p.node);
  }
  c.type = type_of(n, c.a, c.b);
  c.force = F;
  c.normal = N.norm() > 0 ? Vec2(N.normalized()) : n.points[c.first].normal;
  c.fn = F.dot(c.normal);
  c.ft = (F - c.fn * c.normal).norm();
  c.point = P / c.count;
  c.length = covered_length(n, c.a, nodes[0]);
  if (c.b >= 0) c.length = std::max(c.length, covered_length(n, c.b, nodes[1]));
  const double h = std::max(node_spacing(n, c.a), c.b >= 0 ? node_spacing(n, c.b) : 0.0);
  c.patches = count_patches(n.points, c.first, c.count, s.patch_gap * h);
}

void finish(ContactNetwork& n, const NetworkSettings& s) {
  for (NetContact& c : n.contacts) finish_contact(n, s, c);
}

NetPoint net_point(const ContactPoint& c) {
  NetPoint p;
  p.point = c.point;
  p.force = c.fn * c.normal + c.ft;
  p.fn = c.fn;
  p.normal = c.normal;
  p.depth = c.depth;
  p.node = c.node;
  p.pass = c.pass;
  return p;
}
}  // namespace

ContactNetwork contact_network(const World& w, const NetworkSettings& s) {
  ContactNetwork n;
  const Bodies& b = w.bodies();
  n.time = w.time();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const int k = static_cast<int>(i);
    n.kind.push_back(b.kind[i]);
    n.x.push_back(b.x[i]);
    n.v.push_back(b.v[i]);
    n.omega.push_back(b.omega[i]);
    n.mass.push_back(b.mass[i]);
    n.area.push_back(w.area(k));
    n.area_now.push_back(w.current_area(k));
    n.contour.insert(n.contour.end(), w.nodes(k), w.nodes(k) + w.node_count(k));
    n.contour_start.push_back(static_cast<int>(n.contour.size()));
  }
  for (const Wall& wl : w.walls()) n.walls.push_back({wl.a, wl.b, wl.normal, wl.force});
  for (const PairState& p : w.pairs()) {
    if (p.points.empty()) continue;
    NetContact c;
    c.a = p.id.a;
    c.b = p.id.b;
    c.first = static_cast<int>(n.points.size());
    c.count = static_cast<int>(p.points.size());
    for (const ContactPoint& q : p.points) n.points.push_back(net_point(q));
    n.contacts.push_back(c);
  }
  finish(n, s);
  return n;
}

ContactNetwork contact_network(const SnapshotData& d, const std::string& path, const NetworkSettings& s) {
  ContactNetwork n;
  n.time = d.time;
  const std::size_t N = d.kind.size();
  for (std::size_t i = 0; i < N; ++i) {
    if (d.kind[i] > static_cast<std::uint8_t>(BodyKind::soft))
      throw InputError(path, 0, "bodies/kind", std::string("body ").append(std::to_string(i)).append(" has unknown kind"));
    n.kind.push_back(static_cast<BodyKind>(d.kind[i]));
    n.x.push_back(d.position[i]);
    n.v.push_back(d.velocity[i]);
    n.omega.push_back(d.omega[i]);
    n.mass.push_back(d.mass[i]);
    n.area.push_back(d.area[i]);
    const geom::Contour ring(d.contour.begin() + d.contour_offset[i], d.contour.begin() + d.contour_offset[i + 1]);
    const bool soft = n.kind.back() == BodyKind::soft && ring.size() >= 3;
    n.area_now.push_back(soft ? geom::polygon_props(ring).area : d.area[i]);
    n.contour.insert(n.contour.end(), ring.begin(), ring.end());
    n.contour_start.push_back(static_cast<int>(n.contour.size()));
  }
  for (std::size_t k = 0; k < d.wall_a.size(); ++k)
    n.walls.push_back({d.wall_a[k], d.wall_b[k], d.wall_normal[k], d.wall_force[k]});
  if (!d.has_contacts) throw InputError(path, 0, "contacts", "missing group (snapshot written without contacts)");
  for (std::size_t k = 0; k < d.contact_a.size(); ++k) {
    NetContact c;
    c.a = d.contact_a[k];
    c.b = d.contact_b[k];
    c.first = static_cast<int>(n.points.size());
    n.contacts.push_back(c);
  }
  for (std::size_t k = 0; k < d.point_contact.size(); ++k) {
    NetPoint p;
    p.point = d.point_xy[k];
    p.force = d.point_force[k];
    p.fn = d.point_fn[k];
    p.normal = d.point_normal[k];
    p.depth = d.point_depth[k];
    p.node = d.point_node[k];
    p.pass = d.point_pass[k] != 0;
    NetContact& c = n.contacts[d.point_contact[k]];
    if (c.count == 0) c.first = static_cast<int>(n.points.size());
    ++c.count;
    n.points.push_back(p);
  }
  for (std::size_t k = 0; k < n.contacts.size(); ++k)
    if (n.contacts[k].count == 0)
      throw InputError(path, 0, "contact_points/contact", std::string("contact ").append(std::to_string(k)).append(" has no points"));
  finish(n, s);
  return n;
}

}  // namespace sg
