// Soft EFG grains in the World: conservation in free flight, an undamped
// bounce on a frictionless wall, and the stable step.
#include "support/scenes.hpp"

#include "geometry/contour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace sg {
namespace {

constexpr double kRadius = 0.02;  // [m] seed-001 grain, d = 4 cm

int add_rubber_disc(World& w, double h, Vec2 x) {
  const int s = w.add_soft_shape("rubber", geom::circle_polygon(kRadius, 64), mf::SoftMaterial{},
                                 mf::SoftSettings{h});
  return w.add_soft_body(s, 0, x, 0.3);
}

struct Momentum {
  Vec2 p{0, 0};
  double L = 0;
};

Momentum momentum(const World& w) {
  Momentum m;
  const SoftBodies& s = w.soft();
  for (std::size_t j = 0; j < s.p.size(); ++j) {
    m.p += s.ms[j] * s.v[j];
    m.L += s.ms[j] * (s.p[j].x() * s.v[j].y() - s.p[j].y() * s.v[j].x());
  }
  return m;
}

// Leapfrog keeps sum m v and sum m x_{n+1} x v_{n+1/2} exactly when the
// internal forces sum to zero and have no torque (an objective energy).
TEST(SoftWorld, FreeFlightConservesLinearAndAngularMomentum) {
  World w = test::make_world(ContactParams{}, {0, 0});
  const int b = add_rubber_disc(w, 0.004, {0.3, 0.4});
  SoftBodies& s = w.soft();
  for (std::size_t j = 0; j < s.p.size(); ++j) {
    const Vec2 r = s.p[j] - w.bodies().x[b];
    s.v[j] = Vec2(1.5, -0.5) + 40.0 * Vec2(-r.y(), r.x());  // 40 rad/s spin: it deforms
  }
  w.initialise();
  w.step();
  const Momentum m0 = momentum(w);
  for (int i = 0; i < 5000; ++i) w.step();
  const Momentum m1 = momentum(w);
  const double pscale = w.bodies().mass[b] * 1.6;
  const double Lscale = w.bodies().mass[b] * (0.4 * 1.6 + 40 * kRadius * kRadius);
  std::cout << "free flight: |dp|/p = " << (m1.p - m0.p).norm() / pscale
            << ", |dL|/L = " << std::abs(m1.L - m0.L) / Lscale << ", elastic " << w.energy().elastic << " J/m\n";
  EXPECT_GT(w.energy().elastic, 0);  // the spin really strains the disc
  EXPECT_LT((m1.p - m0.p).norm(), 1e-10 * pscale);
  EXPECT_LT(std::abs(m1.L - m0.L), 1e-10 * Lscale);
}

// Selective mass scaling (s = 25) in free flight under gravity, spinning so
// that it deforms: the centre of mass falls at g and the true momentum
// sum m v gains exactly M g t, the true angular momentum about the centre
// stays (both to round-off: the rigid part of the accelerations uses the
// true mass and inertia), while the uniform scaling would fall at g / s.
TEST(SoftWorld, SelectiveMassScalingKeepsTheRigidMotion) {
  WorldSettings ws;
  ws.gravity = {0, -9.81};
  ws.mass_scaling = 25;
  ws.selective_mass_scaling = true;
  World w(ws);
  w.add_material({"rubber", 1150});
  const int b = add_rubber_disc(w, 0.004, {0.3, 0.4});
  SoftBodies& s = w.soft();
  for (std::size_t j = 0; j < s.p.size(); ++j) {
    const Vec2 r = s.p[j] - w.bodies().x[b];
    s.v[j] = Vec2(1.5, -0.5) + 40.0 * Vec2(-r.y(), r.x());
  }
  w.initialise();
  auto true_momentum = [&](Vec2 xc) {
    Momentum m;
    for (std::size_t j = 0; j < s.p.size(); ++j) {
      const Vec2 r = s.p[j] - xc;
      m.p += s.m[j] * s.v[j];
      m.L += s.m[j] * (r.x() * s.v[j].y() - r.y() * s.v[j].x());
    }
    return m;
  };
  w.step();
  const Momentum m0 = true_momentum(w.bodies().x[b]);
  const double t0 = w.time();
  for (int i = 0; i < 5000; ++i) w.step();
  const Momentum m1 = true_momentum(w.bodies().x[b]);
  const double M = w.bodies().mass[b], t = w.time() - t0;
  const Vec2 expected = m0.p + M * t * ws.gravity;
  const double pscale = M * 1.6, Lscale = M * 40 * kRadius * kRadius;
  std::cout << "selective free flight over " << t << " s (dt " << w.dt() << " s): |dp - M g t| / p = "
            << (m1.p - expected).norm() / pscale << ", |dL| / L = " << std::abs(m1.L - m0.L) / Lscale << ", elastic "
            << w.energy().elastic << " J/m\n";
  EXPECT_GT(w.energy().elastic, 0);
  EXPECT_LT((m1.p - expected).norm(), 1e-10 * pscale);
  EXPECT_LT(std::abs(m1.L - m0.L), 1e-6 * Lscale);
}

// The same bounce as below with selective scaling (s = 9): the energy with the
// scaled kinetic energy 1/2 v.M_s.v closes within 1%, and the step is longer
// than the unscaled one by at least 2 (sqrt(9) = 3 for the internal modes;
// the penalty's bound is looser).
TEST(SoftWorld, SelectiveMassScalingBounceConservesEnergy) {
  auto bounce = [](double scaling, double* dt) {
    WorldSettings ws;
    ws.gravity = {0, -9.81};
    ws.mass_scaling = scaling;
    ws.selective_mass_scaling = true;
    World w(ws);
    w.add_material({"grain", 2650});
    w.set_contact(0, 0, ContactParams{1e9, 1e9, 0.0, 0.0});
    test::add_base(w, 0.5);
    const int b = add_rubber_disc(w, 0.004, {0.0, kRadius + 0.05});
    w.initialise();
    w.step();
    *dt = w.dt();
    const double e0 = w.energy().total(), scale = w.bodies().mass[b] * 9.81 * 0.05;
    double worst = 0;
    bool rebounded = false;
    while (w.time() < 0.25) {
      w.step();
      worst = std::max(worst, std::abs(w.energy().total() - e0));
      if (w.bodies().v[b].y() > 0.5) rebounded = true;
    }
    EXPECT_TRUE(rebounded);
    return worst / scale;
  };
  double dt1 = 0, dt9 = 0;
  bounce(1, &dt1);
  const double err = bounce(9, &dt9);
  std::cout << "selective bounce: dt " << dt9 << " s against " << dt1 << " s unscaled, worst |dE| / E_drop " << err << "\n";
  EXPECT_LT(err, 0.01);
  EXPECT_GT(dt9, 2 * dt1);
}

// Dropped from 5 cm onto a frictionless, undamped base: the energy
// (kinetic + gravity + elastic + contact) stays within 1% over the impact,
// and the disc comes back up.
TEST(SoftWorld, UndampedBounceConservesEnergy) {
  World w = test::make_world(ContactParams{1e9, 1e9, 0.0, 0.0}, {0, -9.81});
  test::add_base(w, 0.5);
  const int b = add_rubber_disc(w, 0.004, {0.0, kRadius + 0.05});
  w.initialise();
  w.step();
  const double e0 = w.energy().total();
  const double scale = w.bodies().mass[b] * 9.81 * 0.05;  // drop energy [J/m]
  double worst = 0, min_y = 1, peak_elastic = 0;
  bool touched = false, rebounded = false;
  while (w.time() < 0.25) {
    w.step();
    worst = std::max(worst, std::abs(w.energy().total() - e0));
    min_y = std::min(min_y, w.bodies().x[b].y());
    peak_elastic = std::max(peak_elastic, w.energy().elastic);
    if (w.stats().contact_points > 0) touched = true;
    if (touched && w.bodies().v[b].y() > 0.5) rebounded = true;
  }
  std::cout << "bounce: dt " << w.dt() << " s, worst |dE| / E_drop = " << worst / scale
            << ", peak elastic " << peak_elastic << " J/m, lowest centre " << min_y << " m\n";
  EXPECT_TRUE(touched);
  EXPECT_TRUE(rebounded);
  EXPECT_GT(peak_elastic, 0.05 * scale);  // the disc really deforms
  EXPECT_LT(worst, 0.01 * scale);
}

TEST(SoftWorld, StableStepComesFromTheBodyFrequency) {
  World w = test::make_world(ContactParams{1e9, 1e9, 0.0, 0.0}, {0, -9.81});
  add_rubber_disc(w, 0.004, {0.0, 0.1});
  w.initialise();
  const mf::SoftModel& m = w.soft_model(0);
  EXPECT_LT(w.stable_dt_bound(), 2 / m.max_frequency());  // contact stiffens it further
  EXPECT_GT(w.stable_dt_bound(), 0.2 / m.max_frequency());
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

// Contact length [m] of soft body i on the rigid bodies `others`: the ring
// tributary length of the soft grain's boundary points inside them.
double contact_length(const World& w, int i, const std::vector<int>& others) {
  const std::vector<double>& trib = w.soft_model(i).ring_tributary();
  double L = 0;
  for (int k = 0; k < w.node_count(i); ++k)
    for (int r : others)
      if (geom::contains(w.outline_world(r), w.nodes(i)[k])) L += trib[k];
  return L;
}

// Deepest point of any soft ring node inside a rigid outline, and of any
// rigid contour node inside the soft ring [m]: a node that crossed a
// segment would show up as a depth of the order of the grain size.
double deepest_crossing(const World& w, int soft, const std::vector<int>& rigid) {
  double worst = 0;
  const geom::Contour ring = w.outline_world(soft);
  for (int r : rigid) {
    const geom::Contour o = w.outline_world(r);
    for (const Vec2& p : ring)
      if (geom::contains(o, p)) worst = std::max(worst, geom::boundary_distance(o, p));
    for (int k = 0; k < w.node_count(r); ++k) {
      const Vec2 p = w.nodes(r)[k];
      if (geom::contains(ring, p)) worst = std::max(worst, geom::boundary_distance(ring, p));
    }
  }
  return worst;
}

// A rubber disc rests in the notch between two angular grains that stand on
// the base between the side walls; a lid comes down at 0.1 m/s (the disc's
// slowest mode has a period of ~1 ms: quasi-static) and squeezes it.
// The disc must conform: contact length with the rigid grains grows with the
// load, and no node ever crosses a segment.
TEST(SoftWorld, DiscSqueezedBetweenAngularGrainsConforms) {
  const double d = 0.04;
  World w = test::make_world(ContactParams{1e9, 1e9, 0.5, 0.7}, {0, -9.81});
  // Right-angled triangles, legs d (base) and 0.85 d (vertical): the left
  // one has its vertical leg on the left wall, the right one on the right
  // wall, and their slopes (40 deg) meet at the middle of the base in a V.
  const geom::Contour left{{0, 0}, {d, 0}, {0, 0.85 * d}};
  const geom::Contour right{{0, 0}, {d, 0}, {d, 0.85 * d}};
  const int sl = w.add_polygon_shape("left", left), sr = w.add_polygon_shape("right", right);
  const double W = 2.0 * d, gap = 1e-4;  // [m]
  w.add_wall({"base", {W, 0}, {0, 0}, {0, 1}, {0, 0}, 0, {0, 0}});
  w.add_wall({"left", {0, 0}, {0, 0.3}, {1, 0}, {0, 0}, 0, {0, 0}});
  w.add_wall({"right", {W, 0.3}, {W, 0}, {-1, 0}, {0, 0}, 0, {0, 0}});
  const double yc = 0.85 * d / 3 + gap;  // bodies sit at their centroids
  const int a = w.add_body(sl, 0, {d / 3 + gap, yc}, 0);
  const int b = w.add_body(sr, 0, {W - d / 3 - gap, yc}, 0);
  // The disc touches both slopes when its centre is r / sin(49.6 deg) above the V.
  const double r = 0.5 * d, yd = r / std::sin(std::atan2(1.0, 0.85)) + 2e-3;
  const int s = w.add_soft_shape("rubber", geom::circle_polygon(r, 48), mf::SoftMaterial{},
                                 mf::SoftSettings{0.004});
  const int disc = w.add_soft_body(s, 0, {0.5 * W, yd}, 0);
  const double y_lid = yd + r + 5e-3;  // [m] 5 mm above the disc
  const int lid = w.add_wall({"lid", {0, y_lid}, {W, y_lid}, {0, -1}, {0, 0}, 0, {0, 0}});
  w.initialise();
  // Settle under gravity, then bring the lid down at 0.2 m/s until it pushes.
  while (w.time() < 0.1) w.step();
  std::vector<double> lengths, loads;
  double crossing = 0;
  const double lid_stop = yd + r - 0.2 * d;  // [m] 20% of d below the disc's top
  w.walls()[lid].velocity = {0, -0.1};
  double next = 0;
  while (w.walls()[lid].a.y() > lid_stop) {
    w.step();
    if (w.time() > next) {
      next = w.time() + 0.01;
      crossing = std::max(crossing, deepest_crossing(w, disc, {a, b}));
      if (w.walls()[lid].force.norm() > 0) {
        loads.push_back(w.walls()[lid].force.norm());
        lengths.push_back(contact_length(w, disc, {a, b}));
      }
    }
  }
  for (std::size_t k = 0; k < loads.size(); ++k) std::cout << "  load " << loads[k] << " N/m, contact " << lengths[k] << " m\n";
  ASSERT_GE(loads.size(), 4u);
  std::cout << "squeeze: lid load " << loads.front() << " -> " << loads.back() << " N/m, contact length "
            << lengths.front() << " -> " << lengths.back() << " m, deepest node " << crossing << " m\n";
  EXPECT_GT(loads.back(), 5 * loads.front());
  EXPECT_GT(lengths.back(), 1.5 * lengths.front());  // it conforms to the faces
  // Non-decreasing within the noise of one node spacing.
  for (std::size_t k = 1; k < lengths.size(); ++k) EXPECT_GT(lengths[k], lengths[k - 1] - 0.004) << k;
  // Penalty depth only: load / (k_n * contact length) ~ 0.3 mm here, far
  // below a node spacing (4 mm); a crossed node would be ~ d deep.
  EXPECT_LT(crossing, 0.25 * 0.004);
}

}  // namespace
}  // namespace sg

#include "meshfree/static_solver.hpp"

namespace sg {
namespace {

// Explicit quasi-static squeeze of a rubber disc between two frictionless
// plates against the implicit static solver on the same model and penalty:
// plate force within 2% up to 20% diametral compression. Quasi-static by a
// slow approach (8 mm in 2 s) with mass scaling 100 (slowest mode ~45 Hz,
// 90 periods per run) and a light deformation damping (alpha = 20/s: ~5% of
// critical for that mode; its viscous force is ~0.1% of the plate force).
// Returns the largest relative force difference. selective: the scaling on
// the deformation only, and the bottom plate held still, so the disc's
// centre moves down at v while it is squeezed (its rigid motion keeps the
// true inertia).
double squeeze_against_static_solver(bool selective) {
  const double R = kRadius, D = 2 * R, h = R / 5;
  WorldSettings ws;
  ws.gravity = {0, 0};
  ws.mass_scaling = 100;
  ws.selective_mass_scaling = selective;
  ws.soft_damping = 20;
  World w(ws);
  w.add_material({"rubber", 1150});
  w.set_contact(0, 0, ContactParams{1e9, 1e9, 0.0, 0.0});
  const int s = w.add_soft_shape("rubber", geom::circle_polygon(R, 64), mf::SoftMaterial{}, mf::SoftSettings{h});
  const int b = w.add_soft_body(s, 0, {0, 0}, 0);
  double y0 = INFINITY, y1 = -INFINITY;
  for (const Vec2& X : w.soft_model(b).ring_reference()) {
    y0 = std::min(y0, X.y());
    y1 = std::max(y1, X.y());
  }
  const double T = 2.0, v = 0.2 * D / (2 * T);  // [s], [m/s] per plate
  const double v_bottom = selective ? 0.0 : v, v_top = selective ? 2 * v : v;
  const int bottom = w.add_wall({"bottom", {R, y0}, {-R, y0}, {0, 1}, {0, v_bottom}, 0, {0, 0}});
  const int top = w.add_wall({"top", {-R, y1}, {R, y1}, {0, -1}, {0, -v_top}, 0, {0, 0}});
  w.initialise();
  const std::vector<double> at{0.05 * D, 0.10 * D, 0.15 * D, 0.20 * D};
  mf::PlateCompression pc;
  pc.k = 1e9;
  const mf::PlateSolution ref = mf::compress_between_plates(w.soft_model(b), at, pc);
  std::size_t next = 0;
  double worst = 0;
  while (next < at.size()) {
    w.step();
    const double approach = (w.walls()[bottom].a.y() - y0) + (y1 - w.walls()[top].a.y());
    if (approach < at[next]) continue;
    const double f_explicit = 0.5 * (w.walls()[top].force.norm() + w.walls()[bottom].force.norm());
    const double f_static = ref.states[next].force;
    const double err = std::abs(f_explicit - f_static) / f_static;
    worst = std::max(worst, err);
    std::cout << (selective ? "selective " : "uniform ") << "squeeze " << at[next] / D * 100 << "%: explicit "
              << f_explicit << " N/m, static " << f_static << " N/m, difference " << 100 * err << "%, area change "
              << 100 * (w.current_area(b) / w.area(b) - 1) << "%, dt " << w.dt() << " s\n";
    ++next;
  }
  return worst;
}

TEST(SoftWorld, ExplicitQuasiStaticSqueezeMatchesTheStaticSolver) { EXPECT_LT(squeeze_against_static_solver(false), 0.02); }

TEST(SoftWorld, SelectiveMassScalingKeepsTheQuasiStaticSqueeze) { EXPECT_LT(squeeze_against_static_solver(true), 0.02); }

}  // namespace
}  // namespace sg

#include "core/state_hash.hpp"

#include <omp.h>

namespace sg {
namespace {

// Threads take whole batches of soft bodies (world_soft.cpp): the same
// state, bit for bit, with 1 and 2 threads. 12 soft discs: one batch of
// mf::kernel_lanes = 8 and four alone.
TEST(SoftWorld, ThreadCountDoesNotChangeTheResult) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    World w = test::make_world(ContactParams{1e9, 1e9, 0.5, 0.7}, {0, -9.81});
    test::add_box(w, 0.2, 0.3);
    const int s = w.add_soft_shape("rubber", geom::circle_polygon(kRadius, 40), mf::SoftMaterial{},
                                   mf::SoftSettings{0.005});
    const int r = w.add_polygon_shape("sq", test::square(0.03));
    for (int i = 0; i < 24; ++i) {
      const Vec2 x(0.03 + 0.045 * (i % 4), 0.03 + 0.045 * (i / 4));
      if (i % 2) w.add_soft_body(s, 0, x, 0.1 * i);
      else w.add_body(r, 0, x, 0.2 * i);
    }
    w.initialise();
    int contacts = 0;
    for (int i = 0; i < 15000; ++i) {
      w.step();
      contacts = std::max(contacts, w.stats().body_contacts);
    }
    EXPECT_GE(contacts, 3);  // grains really touch each other
    return state_hash(w);
  };
  const std::uint64_t one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace sg

// Three discs of one shape are one partial kernel batch, padded with copies
// of the first (world_soft.cpp); one disc alone takes the single-body path.
// Apart and spinning (so they strain), with a Maxwell branch (whose state
// the padding lanes must not touch), each disc of the three must follow the
// lone disc's trajectory bit for bit.
#include <cstring>

namespace sg {
namespace {

TEST(SoftWorld, PaddedBatchLanesFollowTheLoneBodyBitForBit) {
  mf::SoftMaterial visco;
  visco.maxwell = {0.4, 0.002};
  auto run = [&](const std::vector<int>& which) {
    World w = test::make_world(ContactParams{}, {0, 0});
    const int s = w.add_soft_shape("rubber", geom::circle_polygon(0.02, 40), visco, mf::SoftSettings{0.005});
    for (int k : which) w.add_soft_body(s, 0, Vec2(0.3 * k, 0.4), 0.3 * k);
    SoftBodies& sb = w.soft();
    for (std::size_t b = 0; b < which.size(); ++b)
      for (int j = sb.node_start[b]; j < sb.node_start[b + 1]; ++j) {
        const Vec2 r = sb.p[j] - w.bodies().x[static_cast<int>(b)];
        sb.v[j] = Vec2(0.5, 0) + (30.0 + 10 * which[b]) * Vec2(-r.y(), r.x());
      }
    w.initialise();
    for (int i = 0; i < 2000; ++i) w.step();
    EXPECT_GT(w.energy().elastic, 0);
    std::vector<std::vector<Vec2>> nodes;
    for (std::size_t b = 0; b < which.size(); ++b)
      nodes.emplace_back(&sb.p[sb.node_start[b]], &sb.p[sb.node_start[b + 1]]);
    return nodes;
  };
  const auto three = run({0, 1, 2});
  for (int k = 0; k < 3; ++k) {
    const auto alone = run({k});
    ASSERT_EQ(alone[0].size(), three[k].size());
    EXPECT_EQ(std::memcmp(alone[0].data(), three[k].data(), alone[0].size() * sizeof(Vec2)), 0) << "disc " << k;
  }
}

}  // namespace
}  // namespace sg
