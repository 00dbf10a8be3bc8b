// Soft rings keep their query grids over steps (shape_query.hpp): the run
// must not depend on when a grid was last built. A mixed soft-rigid pile is
// stepped with the grids rebuilt every step, with the default margin and
// with a wide one: the states are identical bit for bit, and the default
// margin builds far fewer grids.
#include "core/state_hash.hpp"
#include "support/scenes.hpp"

#include "geometry/contour.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace sg {
namespace {

struct Outcome {
  std::uint64_t hash = 0;
  long long builds = 0;
  int contacts = 0;  // most body-body contacts in one step
};

// Two rows of d = 4 cm grains, soft discs and rigid squares alternating, 1 mm
// apart and 0.5 mm above the base, under 20 g so that they press into each
// other within a few hundred steps.
Outcome run(double margin, int steps) {
  WorldSettings s;
  s.gravity = {0, -200};  // [m/s^2]
  s.soft_query_margin = margin;
  World w(s);
  w.add_material({"grain", 2650});
  w.set_contact(0, 0, ContactParams{1e9, 1e9, 0.5, 0.7});
  test::add_box(w, 0.21, 0.3);
  const int soft = w.add_soft_shape("rubber", geom::circle_polygon(0.02, 26), mf::SoftMaterial{},
                                    mf::SoftSettings{0.005});
  const int rigid = w.add_polygon_shape("sq", test::square(0.036));
  for (int i = 0; i < 10; ++i) {
    const Vec2 x(0.0215 + 0.041 * (i % 5), 0.0205 + 0.041 * (i / 5));
    if ((i + i / 5) % 2) w.add_body(rigid, 0, x, 0.1 * i);
    else w.add_soft_body(soft, 0, x, 0.2 * i);
  }
  w.initialise();
  Outcome o;
  for (int i = 0; i < steps; ++i) {
    w.step();
    o.contacts = std::max(o.contacts, w.stats().body_contacts);
  }
  o.hash = state_hash(w);
  o.builds = w.soft_query_builds();
  return o;
}

TEST(SoftQueryReuse, TheRunDoesNotDependOnWhenTheGridsWereBuilt) {
  const int steps = 3000, soft = 6;
  const Outcome every = run(0.0, steps), kept = run(0.1, steps), wide = run(1.0, steps);
  EXPECT_GE(every.contacts, 6);  // the grains press on each other
  EXPECT_EQ(every.builds, static_cast<long long>(steps) * soft);
  EXPECT_LT(kept.builds, every.builds / 10) << kept.builds;
  EXPECT_EQ(kept.hash, every.hash);
  EXPECT_EQ(wide.hash, every.hash);
}

}  // namespace
}  // namespace sg
