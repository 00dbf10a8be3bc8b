// Love-Weber stress of a static packing against the wall stresses (issue 6).
// 40 grains (angular polygons and discs, seed-001 contact, frictionless
// walls), and 16 grains of which 5 are rubber discs, settle under gravity in
// a 0.3 m wide box until at rest. By the virial theorem the Love-Weber stress of the whole assembly (window = the
// box up to the packing's top, height H) then equals
//   sigma_xx = sigma_h = (left + right) / 2 / H       (side-wall forces), and
//   sigma_yy = sigma_base * ybar / H                  (base force / width times
//              the grains' mass-weighted mean height over H: the height average
//              of sigma_v(y), which grows from 0 at the top to sigma_base),
// exactly for a packing at rest with its contact points on the walls. What
// is left is the unbalanced force of a packing not quite at rest and the
// half overlap at the wall points (~1e-3); the contract is 2%.
#include "core/deposition.hpp"
#include "core/micromechanics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace sg {
namespace {

// Settles c's packing until at rest and checks the two identities above.
void check_at_rest(const DepositionConfig& c) {
  World w = build_deposition(c);
  w.initialise();
  double weight = 0, ybar = 0;  // [N/m], [m]
  for (double m : w.bodies().mass) weight += m * c.gravity;
  // At rest: unbalanced force below 0.2% of the weight (the deposition's own
  // criterion is 1%) and kinetic energy below 1e-7 m g d per grain.
  const double ke_limit = 1e-7 * weight * c.diameter;
  while (w.time() < 4) {
    w.step();
    if (w.time() > 0.3 && w.stats().unbalanced_ratio < 2e-3 && w.energy().kinetic < ke_limit) break;
  }
  ASSERT_LT(w.time(), 4) << "not at rest: unbalanced " << w.stats().unbalanced_ratio;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) ybar += w.bodies().mass[i] * c.gravity * w.bodies().x[i].y();
  ybar /= weight;
  const ContactNetwork net = contact_network(w);
  const Micromechanics m = micromechanics(net);
  const std::vector<Wall>& walls = w.walls();  // base, left, right
  const double H = m.box.y1 - m.box.y0;        // [m] base to the highest contour node
  const double base = -walls[0].force.y() / c.box_width;
  const double sh = 0.5 * (walls[2].force.x() - walls[1].force.x()) / H;
  const Eigen::Matrix2d& s = m.lw_all.sigma;
  std::cout << "at rest at t = " << w.time() << " s (unbalanced " << w.stats().unbalanced_ratio << "): base "
            << base << " Pa (weight / width " << weight / c.box_width << "), sides " << sh << " Pa, ybar / H "
            << ybar / H << "; Love-Weber sxx " << s(0, 0) << ", syy " << s(1, 1) << ", sxy " << s(0, 1) << " Pa; "
            << m.coordination.contacts << " contacts (" << m.coordination.multiple << " multiple, "
            << m.coordination.points << " points, " << m.coordination.soft << " soft grains)\n";
  EXPECT_FALSE(m.box.lid);
  EXPECT_EQ(m.lw_all.grains, c.count);
  EXPECT_NEAR(base / (weight / c.box_width), 1.0, 0.01);  // the base carries the grains
  EXPECT_NEAR(s(0, 0) / sh, 1.0, 0.02);
  EXPECT_NEAR(s(1, 1) / (base * ybar / H), 1.0, 0.02);
  // (sigma_xy need not vanish: side-wall forces at unequal heights are
  // balanced by the moment of the base forces; it is not checked.)
}

DepositionConfig small_box(int count) {
  DepositionConfig c;
  c.count = count;
  c.box_width = 0.3;
  c.box_height = 0.7;
  c.wall.mu = 0;  // frictionless walls: the side walls carry no vertical load
  return c;
}

TEST(LoveWeber, StaticPackingMatchesTheWallStresses) {
  DepositionConfig c = small_box(40);
  c.disk_fraction = 0.25;
  check_at_rest(c);
}

// The same with soft grains, whose stress moment is that of a deformable
// body in equilibrium (the mean-stress theorem): 16 grains, 5 of them rubber.
TEST(LoveWeber, StaticPackingWithSoftGrainsMatchesTheWallStresses) {
  DepositionConfig c = small_box(16);
  c.box_height = 0.4;
  c.soft_fraction = 0.3;
  c.soft_node_spacing = 0.005;
  c.soft_damping = 200;  // [1/s] as data/examples/deposit_200_srm30.toml
  check_at_rest(c);
}

}  // namespace
}  // namespace sg
