// A contact point's length (k_t length, its share of the pair's dashpot,
// the pair's stiffness k_n sum length) is the tangent d area / d delta of
// its share (contact/narrow_phase.cpp): bounded by half of each adjacent
// contour segment, however shallow the node. The secant area / depth it
// replaced grew without bound for a node just inside beside a deep one.
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sg {
namespace {

// Two 3 cm squares (nodes every 2.5 mm): b tilted and pressed into a by
// random offsets, so that along the contact the depths run from deep to
// just inside. Every point's length stays within its node's tributary
// (spacing), and a pass never counts more than the contour.
TEST(ContactLength, ShallowNodesBesideDeepOnesKeepTheirTributaryLength) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tilt(0.02, 0.3), push(1e-5, 1.5e-3), slide(-0.01, 0.01);
  const double spacing = 0.0025, perimeter = 4 * 0.03;
  int shallow = 0;
  double worst = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    World w = test::make_world(ContactParams{}, {0, 0});
    const int s = w.add_polygon_shape("sq", test::square(0.03));
    w.add_body(s, 0, Vec2(0, 0), 0);
    const double th = tilt(rng);
    // b's lowest corner sits push below a's top face (y = 0.015).
    const double drop = 0.015 * (std::cos(th) + std::sin(th));
    w.add_body(s, 0, Vec2(slide(rng), 0.015 + drop - push(rng)), th);
    w.initialise();
    w.detect_contacts();
    for (const PairState& p : w.pairs()) {
      double pass_len[2] = {0, 0};
      double deepest = 0;
      for (const ContactPoint& c : p.points) deepest = std::max(deepest, c.depth);
      for (const ContactPoint& c : p.points) {
        EXPECT_LE(c.length, spacing * (1 + 1e-9)) << "depth " << c.depth;
        worst = std::max(worst, c.length / spacing);
        pass_len[c.pass] += c.length;
        if (c.length > 0 && c.depth < 0.02 * deepest) ++shallow;
      }
      EXPECT_LE(pass_len[0], perimeter);
      EXPECT_LE(pass_len[1], perimeter);
    }
  }
  std::printf("[contact length] %d nodes shallower than 2%% of their contact's deepest; largest length %.3f x spacing\n",
              shallow, worst);
  EXPECT_GE(shallow, 20);  // the case that broke the secant is really in the sample
}

}  // namespace
}  // namespace sg
