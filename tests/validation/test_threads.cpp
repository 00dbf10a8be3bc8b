// Thread count and results (issue 8): every parallel loop of a rigid step
// (contours, narrow phase with the fused contact law) writes only its own
// body or pair, and the sums over pairs run serially in pair order, so a
// run gives the same state, bit for bit, with 1 and 2 threads.
#include "support/scenes.hpp"

#include "core/state_hash.hpp"
#include "geometry/contour.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>

namespace sg {
namespace {

// 320 rigid grains (pentagons, squares and disks) fall into a box with a
// moving lid, with rolling resistance on the disk contacts: more than 64
// bodies and 256 candidate pairs, so every loop runs threaded.
struct Outcome {
  std::uint64_t hash = 0;
  int contacts = 0;
  int rolling = 0;
  double energy[5] = {};  // stored, damping, friction, wall work, kinetic [J/m]
};

Outcome settle(int threads) {
  omp_set_num_threads(threads);
  ContactParams p{1e9, 1e9, 0.5, 0.7};
  p.rolling_mu = 0.1;
  p.rolling_damping = 0.3;
  World w = test::make_world(p, {0, -9.81});
  test::add_box(w, 0.6, 0.735);
  // The lid comes down at 0.5 m/s from 9 mm above the top row and catches
  // it in free fall after about 0.023 s: wall work, whatever the packing does.
  w.walls().back().velocity = Vec2(0, -0.5);
  const int sq = w.add_polygon_shape("sq", test::square(0.03));
  const int pent = w.add_polygon_shape("pent", geom::circle_polygon(0.017, 5));
  const int disk = w.add_disk_shape(0.015);
  for (int i = 0; i < 320; ++i) {
    const Vec2 x(0.03 + 0.036 * (i % 16), 0.025 + 0.036 * (i / 16));
    const int s = i % 3 == 0 ? sq : i % 3 == 1 ? pent : disk;
    w.add_body(s, 0, x, 0.37 * i);
  }
  w.initialise();
  Outcome o;
  for (int i = 0; i < 6000; ++i) {
    w.step();
    o.contacts = std::max(o.contacts, w.stats().body_contacts);
    int r = 0;
    for (const PairState& q : w.pairs()) r += q.rolling;
    o.rolling = std::max(o.rolling, r);
  }
  o.hash = state_hash(w);
  const EnergyBalance& e = w.energy();
  const double terms[5] = {e.stored, e.damping, e.friction, e.wall_work, e.kinetic};
  std::copy(terms, terms + 5, o.energy);
  return o;
}

TEST(Threads, RigidPackingIsTheSameWithOneAndTwoThreads) {
  const Outcome one = settle(1), two = settle(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GE(one.contacts, 200);  // a packing, not a gas
  EXPECT_GE(one.rolling, 20);    // rolling springs are in play
  EXPECT_EQ(one.contacts, two.contacts);
  EXPECT_EQ(one.hash, two.hash);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(one.energy[k], two.energy[k]) << "energy term " << k;  // bits
  EXPECT_GT(one.energy[3], 0);  // the lid did work on the grains
}

}  // namespace
}  // namespace sg
