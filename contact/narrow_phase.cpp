#include "contact/narrow_phase.hpp"

#include <cmath>

namespace sg {
using geom::Vec2;
namespace {

// Signed depth of world point p in body b (> 0 inside), with the outward
// unit direction of -grad(depth) in world axes, |grad(depth)| and the nearest
// edge. False when p is too far out.
bool signed_in_body(const BodyGeom& b, const Vec2& p, ShapeHit& hit) {
  if (b.disk) {
    const Vec2 d = p - b.x;
    const double r = d.norm();
    if (r <= 1e-300) return false;
    hit = ShapeHit{b.radius - r, d / r, 1.0, -1, 0.0};
    return true;
  }
  if (!b.query->signed_depth(b.to_body(p), hit)) return false;
  hit.normal = b.to_world_dir(hit.normal);
  return true;
}

// As signed_in_body, for the common question "is p inside, and how deep".
bool inside_body(const BodyGeom& b, const Vec2& p, ShapeHit& hit) {
  if (b.disk) return signed_in_body(b, p, hit) && hit.depth > 0;
  if (!b.query->inside(b.to_body(p), hit)) return false;
  hit.normal = b.to_world_dir(hit.normal);
  return true;
}

struct RawHit {
  int k;          // node index on the penetrating body
  double depth;   // [m]
  Vec2 q;         // [m] p + depth * n
  Vec2 n;         // outward unit normal of the other body (direction of -grad depth)
  double grad = 1;  // |grad depth|: scales the force (smooth minimum, shape_query.hpp)
  int edge = -1;    // nearest edge of the other body and the parameter on it
  double t = 0;
};

// Points of one pass from its hits (sorted by node), see the header for the
// potential. weight: scales the penalty of this pass (1: DESIGN.md).
template <class DepthFn>
void emit(const BodyGeom& from, const std::vector<RawHit>& hits, std::uint8_t pass, double sign,
          double weight, const DepthFn& depth_of, std::vector<ContactPoint>& out) {
  const int m = static_cast<int>(hits.size()), n = from.n_nodes;
  if (m == 0) return;
  const std::size_t first = out.size();
  for (const RawHit& h : hits) {
    ContactPoint c;
    c.node = h.k;
    c.pass = pass;
    c.depth = h.depth;
    c.point = 0.5 * (from.nodes[h.k] + h.q);
    c.normal = sign * h.n;
    c.edge = h.edge;
    c.t = h.t;
    out.push_back(c);
  }
  thread_local std::vector<ContactPoint> outside;  // no allocation per call in the step
  outside.clear();
  for (int i = 0; i < m; ++i) {
    const RawHit& h = hits[i];
    const Vec2& p = from.nodes[h.k];
    // Segment to the next node: shared with the next hit if it penetrates too.
    const int j = (h.k + 1) % n;
    const int ni = (i + 1) % m;
    const double L = (from.nodes[j] - p).norm() * weight;
    const double sa = h.depth;
    if (m > 1 && hits[ni].k == j) {
      const double sb = hits[ni].depth;
      out[first + i].area += L * (2 * sa + sb) / 6;
      out[first + ni].area += L * (sa + 2 * sb) / 6;
      out[first + i].length += L / 2;  // d area / d approach (see below)
      out[first + ni].length += L / 2;
      out[first + i].energy += L * (sa * sa + sa * sb + sb * sb) / 12;
      out[first + ni].energy += L * (sa * sa + sa * sb + sb * sb) / 12;
    }
    // Segments to outside neighbours, on either side.
    for (int side = -1; side <= 1; side += 2) {
      const int nb = (h.k + side + n) % n;
      const int nh = (i + side + m) % m;
      if (m > 1 && hits[nh].k == nb) continue;
      const Vec2& pb = from.nodes[nb];
      const double Lb = (pb - p).norm() * weight;
      // The neighbour's own signed depth (< 0: outside), so that U is a
      // function of each node's position alone and the forces are its gradient.
      ShapeHit hb;
      if (!depth_of(nb, pb, hb)) continue;  // farther than the reach: no share
      const double sb = std::min(hb.depth, 0.0);
      const double den = sa - sb;
      out[first + i].area += Lb * sa * sa * (2 * sa - 3 * sb) / (6 * den * den);
      out[first + i].length += Lb * sa * (sa - 2 * sb) / (2 * den * den);
      out[first + i].energy += Lb * sa * sa * sa / (6 * den);
      ContactPoint c;
      c.node = nb;
      c.pass = pass;
      c.point = pb;
      c.normal = sign * hb.normal;
      c.edge = hb.edge;
      c.t = hb.t;
      c.area = Lb * sa * sa * sa / (6 * den * den) * hb.grad;
      outside.push_back(c);
    }
  }
  // length: the tangent of the node's share, d area / d delta when every
  // depth grows by delta (the pair's normal stiffness is k_n sum length).
  // It is at most half of each adjacent segment, so a pass never counts more
  // than the contour. (The secant area / depth is not: a node that has just
  // entered next to a deep neighbour takes L (2 sa + sb) / 6 of area with a
  // depth sa -> 0, and area / depth grew without bound, 90 m for a 2.5 mm
  // segment, with the tangential spring and the pair's dashpot built on it.)
  for (int i = 0; i < m; ++i) out[first + i].area *= hits[i].grad;  // force = k_n * area * normal = -dU/dp exactly
  out.insert(out.end(), outside.begin(), outside.end());
}

// True unless world point p is more than margin outside body `into`.
bool within(const BodyGeom& into, const Vec2& p, double margin) {
  if (into.disk) return (p - into.x).squaredNorm() < (into.radius + margin) * (into.radius + margin);
  return into.query->within(into.to_body(p), margin);
}

// Rebuilds the list unless the nodes of `from` moved less than its margin
// relative to `into` since its build. A rotation by delta moves a node at
// radius r by the chord 2 r |sin(delta / 2)| = r |(c, s) - (c0, s0)|.
void refresh(NodeList& l, const BodyGeom& from, const BodyGeom& into) {
  const Vec2 rel = into.to_body(from.x);
  const double c = from.cos_t * into.cos_t + from.sin_t * into.sin_t;
  const double s = from.sin_t * into.cos_t - from.cos_t * into.sin_t;
  const double moved = (rel - l.rel).norm() + from.node_radius * std::sqrt((c - l.c) * (c - l.c) + (s - l.s) * (s - l.s));
  if (l.valid && moved < 0.999 * l.margin) return;  // 0.1%: the rounding of node positions
  l.margin = into.disk ? 0.1 * into.radius : 0.4 * into.query->reach();
  l.nodes.clear();
  for (int k = 0; k < from.n_nodes; ++k)
    if (within(into, from.nodes[k], l.margin)) l.nodes.push_back(k);
  l.rel = rel;
  l.c = c;
  l.s = s;
  l.valid = true;
}

// The outside neighbours of penetrating nodes need their signed depth
// (emit); the scan already searched the nearest edge for most of them. Kept:
// the probe of the node tested just before a hit, of a node tested just
// after one, and of node n-1 when node 0 is a hit (the wrap).
class NeighbourProbes {
 public:
  explicit NeighbourProbes(int n) : n_(n) {
    kept_.clear();
    probe_[1 - slot_].valid = false;
  }
  ShapeQuery::Probe& current() { return probe_[slot_]; }
  // Node k (tested in increasing order) penetrates.
  void hit(int k) {
    const ShapeQuery::Probe& before = probe_[1 - slot_];
    if (before.valid && prev_ == (k + n_ - 1) % n_) keep(prev_, before);
  }
  // Node k is outside with current() valid; hits: those found so far.
  void outside(int k, const std::vector<RawHit>& hits) {
    if (!hits.empty() && (hits.back().k == (k + n_ - 1) % n_ || hits.front().k == (k + 1) % n_))
      keep(k, probe_[slot_]);
    prev_ = k;
    slot_ = 1 - slot_;
  }
  const ShapeQuery::Probe* find(int k) const {
    for (const auto& [kn, pr] : kept_)
      if (kn == k) return &pr;
    return nullptr;
  }

 private:
  void keep(int k, const ShapeQuery::Probe& p) {
    if (kept_.empty() || kept_.back().first != k) kept_.emplace_back(k, p);
  }
  static thread_local std::vector<std::pair<int, ShapeQuery::Probe>> kept_;
  static thread_local ShapeQuery::Probe probe_[2];  // current and the last outside node's
  int n_, slot_ = 0, prev_ = -1;
};
thread_local std::vector<std::pair<int, ShapeQuery::Probe>> NeighbourProbes::kept_;
thread_local ShapeQuery::Probe NeighbourProbes::probe_[2];

// Node k of `from` against `into`: appended to hits when it penetrates.
void test_node(const BodyGeom& from, const BodyGeom& into, int k, NeighbourProbes& probes,
               std::vector<RawHit>& hits) {
  const Vec2& p = from.nodes[k];
  if (p.x() < into.box.lo.x() || p.x() > into.box.hi.x() || p.y() < into.box.lo.y() || p.y() > into.box.hi.y())
    return;
  ShapeHit s;
  if (into.disk) {
    if (inside_body(into, p, s)) hits.push_back({k, s.depth, p + s.depth * s.normal, s.normal, s.grad, s.edge, s.t});
    return;
  }
  ShapeQuery::Probe& cur = probes.current();
  cur.valid = false;
  if (into.query->inside(into.to_body(p), s, &cur)) {
    s.normal = into.to_world_dir(s.normal);
    hits.push_back({k, s.depth, p + s.depth * s.normal, s.normal, s.grad, s.edge, s.t});
    probes.hit(k);
  } else if (cur.valid) {
    probes.outside(k, hits);
  }
}

// One pass: nodes of `from` against body `into`. sign = +1 when `from` is a.
// list: the pass's node list, or null (every node is tested).
void node_pass(const BodyGeom& from, const BodyGeom& into, std::uint8_t pass, double sign, NodeList* list,
               std::vector<RawHit>& hits, std::vector<ContactPoint>& out) {
  hits.clear();
  NeighbourProbes probes(from.n_nodes);
  if (list && from.node_radius > 0 && into.node_radius > 0) {
    refresh(*list, from, into);
    for (const std::int32_t k : list->nodes) test_node(from, into, k, probes, hits);
  } else {
    for (int k = 0; k < from.n_nodes; ++k) test_node(from, into, k, probes, hits);
  }
  auto depth_of = [&into, &probes](int k, const Vec2& q, ShapeHit& s) {
    const ShapeQuery::Probe* pr = probes.find(k);
    if (!pr) return signed_in_body(into, q, s);
    if (!into.query->signed_depth(*pr, s)) return false;
    s.normal = into.to_world_dir(s.normal);
    return true;
  };
  emit(from, hits, pass, sign, 1.0, depth_of, out);
}

// Elastic normal force and energy of an analytic disk contact of depth d
// (the header's law; c.area = f_n / k_n, c.energy = U / k_n).
void disk_law(double len, double d, double d_ref, ContactPoint& c) {
  c.length = len;
  if (d_ref > 0) {
    const double s = std::sqrt(d / d_ref);
    c.area = len * d * s;
    c.energy = 0.4 * len * d * d * s;
    c.stiff = 1.5 * s;
    return;
  }
  c.area = len * d;
  c.energy = 0.5 * len * d * d;
}

bool disk_disk(const BodyGeom& a, const BodyGeom& b, double len, double d_ref, ContactPoint& c) {
  const Vec2 d = a.x - b.x;
  const double dist = d.norm();
  const double overlap = a.radius + b.radius - dist;
  if (overlap <= 0 || dist <= 1e-300) return false;
  c.normal = d / dist;
  c.depth = overlap;
  c.point = b.x + (b.radius - 0.5 * overlap) * c.normal;
  disk_law(len, overlap, d_ref, c);
  return true;
}
}  // namespace

void collide_bodies(const BodyGeom& a, const BodyGeom& b, const NarrowPhaseSettings& s,
                    std::vector<ContactPoint>& out, PairNodeLists* lists) {
  if (!a.box.overlaps(b.box)) return;
  if (a.disk && b.disk) {
    ContactPoint c;
    if (disk_disk(a, b, s.disk_contact_length, s.hertz_depth, c)) out.push_back(c);
    return;
  }
  thread_local std::vector<RawHit> hits;
  node_pass(a, b, 0, +1.0, lists ? &lists->pass[0] : nullptr, hits, out);
  node_pass(b, a, 1, -1.0, lists ? &lists->pass[1] : nullptr, hits, out);
}

void collide_wall(const BodyGeom& a, const WallGeom& w, const NarrowPhaseSettings& s,
                  std::vector<ContactPoint>& out) {
  const Vec2 ab = w.b - w.a;
  const double len2 = ab.squaredNorm();
  auto test = [&](const Vec2& p, double extra, ContactPoint& c) {
    const double gap = (p - w.a).dot(w.normal) - extra;  // < 0: penetrating
    if (gap >= 0 || gap < -w.reach) return false;
    const double t = (p - w.a).dot(ab);
    if (t < 0 || t > len2) return false;
    c.depth = -gap;
    c.normal = w.normal;
    c.point = p - (extra + 0.5 * gap) * w.normal;
    return true;
  };
  if (a.disk) {
    ContactPoint c;
    if (test(a.x, a.radius, c)) {
      disk_law(s.disk_contact_length, c.depth, s.hertz_depth, c);
      out.push_back(c);
    }
    return;
  }
  thread_local std::vector<RawHit> hits;
  hits.clear();
  for (int k = 0; k < a.n_nodes; ++k) {
    ContactPoint c;
    if (test(a.nodes[k], 0.0, c)) hits.push_back({k, c.depth, a.nodes[k] + c.depth * w.normal, w.normal});
  }
  auto depth_of = [&w](int, const Vec2& q, ShapeHit& s) {
    s = ShapeHit{-(q - w.a).dot(w.normal), w.normal, 1.0, -1, 0.0};  // solid side behind the wall
    return true;
  };
  emit(a, hits, 0, +1.0, 1.0, depth_of, out);
}

}  // namespace sg
