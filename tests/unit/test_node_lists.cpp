// The narrow phase's shortcuts must not change its answer (issue 8): the
// fine outside bits of ShapeQuery against the plain distance search, and the
// per-pass node lists of collide_bodies against the scan of every node, over
// a random walk of two angular bodies in and out of contact.
#include "contact/narrow_phase.hpp"
#include "contact/shape_query.hpp"
#include "geometry/contour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace sg {
namespace {
using geom::Vec2;

// A non-convex, angular outline of about 4 cm with short edges at its
// rounded corners (as the measured shapes of data/shapes have).
geom::Contour angular_outline() {
  geom::Contour c;
  const double r[] = {0.022, 0.017, 0.024, 0.012, 0.021, 0.019, 0.025, 0.015};
  for (int k = 0; k < 8; ++k) {
    const double t0 = 2 * 3.14159265358979 * k / 8;
    for (int j = 0; j < 3; ++j) {  // three vertices per lobe: short edges
      const double t = t0 + 0.06 * (j - 1);
      c.emplace_back(r[k] * std::cos(t), r[k] * std::sin(t));
    }
  }
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ShapeQuery, FineOutsideBitsGiveTheAnswerOfTheDistanceSearch) {
  const geom::Contour c = angular_outline();
  const ShapeQuery fast(c, 0.005, 1.25e-4, true), plain(c, 0.005, 1.25e-4, false);
  std::mt19937_64 rng(11);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  int inside = 0, outside_near = 0, probed = 0;
  for (int k = 0; k < 200000; ++k) {
    // Points within 3 mm of the outline: where the fine bits decide.
    const double t = 2 * 3.14159265358979 * u();
    const double rr = 0.010 + 0.018 * u();
    const Vec2 p(rr * std::cos(t), rr * std::sin(t));
    ShapeHit a, b;
    ShapeQuery::Probe probe;
    const bool in_fast = fast.inside(p, a, &probe), in_plain = plain.inside(p, b);
    ASSERT_EQ(in_fast, in_plain) << p.transpose();
    if (in_fast) {
      ++inside;
      EXPECT_TRUE(same_bits(a.depth, b.depth) && same_bits(a.normal.x(), b.normal.x()) &&
                  same_bits(a.grad, b.grad) && a.edge == b.edge);
    } else if (plain.signed_depth(p, b) && b.depth > -0.003) {
      ++outside_near;
    }
    if (probe.valid) {  // the search inside() kept gives signed_depth's bits
      ++probed;
      ShapeHit from_probe, direct;
      ASSERT_EQ(fast.signed_depth(probe, from_probe), fast.signed_depth(p, direct));
      EXPECT_TRUE(same_bits(from_probe.depth, direct.depth) && same_bits(from_probe.normal.y(), direct.normal.y()) &&
                  same_bits(from_probe.grad, direct.grad));
    }
  }
  EXPECT_GT(inside, 20000);
  EXPECT_GT(outside_near, 20000);
  EXPECT_GT(probed, 1000);  // outside within 0.2 mm of the outline (the fine bits answer farther out)
}

struct Body {
  geom::ContourNodes nodes;
  ShapeQuery query;
  double bound = 0;
  Vec2 x{0, 0};
  double theta = 0;
  geom::Contour world;
  BodyGeom geom() {
    const double ct = std::cos(theta), st = std::sin(theta);
    world.clear();
    Aabb box{{1e9, 1e9}, {-1e9, -1e9}};
    for (const Vec2& n : nodes.nodes) {
      world.emplace_back(x + Vec2(ct * n.x() - st * n.y(), st * n.x() + ct * n.y()));
      box.lo = box.lo.cwiseMin(world.back());
      box.hi = box.hi.cwiseMax(world.back());
    }
    BodyGeom g;
    g.x = x;
    g.cos_t = ct;
    g.sin_t = st;
    g.query = &query;
    g.nodes = world.data();
    g.tributary = nodes.tributary.data();
    g.n_nodes = static_cast<int>(world.size());
    g.node_radius = bound;
    g.box = box;
    return g;
  }
};

bool same_points(const std::vector<ContactPoint>& a, const std::vector<ContactPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].node != b[i].node || a[i].pass != b[i].pass || !same_bits(a[i].depth, b[i].depth) ||
        !same_bits(a[i].area, b[i].area) || !same_bits(a[i].energy, b[i].energy) ||
        !same_bits(a[i].normal.x(), b[i].normal.x()) || !same_bits(a[i].normal.y(), b[i].normal.y()) ||
        !same_bits(a[i].point.x(), b[i].point.x()))
      return false;
  return true;
}

TEST(NarrowPhase, NodeListsGiveTheContactsOfTheFullScan) {
  const geom::Contour c = angular_outline();
  Body a{geom::discretise(c, 0.0025), ShapeQuery(c, 0.005, 1.25e-4)}, b = a;
  for (const Vec2& v : c) a.bound = std::max(a.bound, v.norm());
  b.bound = a.bound;
  b.x = {0.045, 0.0};
  std::mt19937_64 rng(7);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5; };
  PairNodeLists lists;
  int touching = 0, steps = 0, reused = 0;
  for (int k = 0; k < 20000; ++k) {
    // A random walk of b around a: mostly small steps (lists kept), now and
    // then a jump (rebuilt); pulled back when it drifts apart or too deep.
    const double jump = k % 500 == 0 ? 4e-3 : 1e-4;
    b.x += jump * Vec2(u(), u());
    b.theta += 20 * jump * u();
    a.theta += 5 * jump * u();
    const double dist = b.x.norm();
    if (dist > 0.048) b.x *= 0.047 / dist;
    if (dist < 0.030) b.x *= 0.031 / dist;
    const Vec2 built_at = lists.pass[0].rel;
    std::vector<ContactPoint> with, without;
    const BodyGeom ga = a.geom(), gb = b.geom();
    collide_bodies(ga, gb, NarrowPhaseSettings{}, with, &lists);
    collide_bodies(ga, gb, NarrowPhaseSettings{}, without);
    ASSERT_TRUE(same_points(with, without)) << "step " << k << ": " << with.size() << " vs " << without.size();
    touching += !with.empty();
    reused += lists.pass[0].valid && lists.pass[0].rel == built_at;
    ++steps;
  }
  EXPECT_GT(touching, steps / 4);   // the walk was in contact much of the time
  EXPECT_LT(touching, steps);       // and apart some of it
  EXPECT_GT(reused, steps / 2);     // the lists were kept over most steps
  EXPECT_LT(lists.pass[0].nodes.size(), a.nodes.nodes.size());  // a list shorter than the contour
}

}  // namespace
}  // namespace sg
