#pragma once
// Small scenes shared by tests and benchmarks (STYLE.md: the same scene
// builders serve apps, tests and benchmarks).
#include "core/world.hpp"

namespace sg::test {

inline World make_world(const ContactParams& p, Vec2 gravity, double dt_safety = 0.8,
                        double node_spacing = 0.0025) {
  WorldSettings s;
  s.gravity = gravity;
  s.dt_safety = dt_safety;
  s.node_spacing = node_spacing;
  World w(s);
  w.add_material({"grain", 2650});
  w.set_contact(0, 0, p);
  return w;
}

// Horizontal base wall along y = 0 from x = -L to L, grains above it.
inline int add_base(World& w, double L = 1.0) {
  return w.add_wall({"base", {L, 0}, {-L, 0}, {0, 1}, {0, 0}, 0, {0, 0}});
}

// Closed rectangular box [0, W] x [0, H] with inward normals.
inline void add_box(World& w, double W, double H) {
  w.add_wall({"base", {W, 0}, {0, 0}, {0, 1}, {0, 0}, 0, {0, 0}});
  w.add_wall({"left", {0, 0}, {0, H}, {1, 0}, {0, 0}, 0, {0, 0}});
  w.add_wall({"right", {W, H}, {W, 0}, {-1, 0}, {0, 0}, 0, {0, 0}});
  w.add_wall({"lid", {0, H}, {W, H}, {0, -1}, {0, 0}, 0, {0, 0}});
}

inline geom::Contour square(double a) {
  return {{-a / 2, -a / 2}, {a / 2, -a / 2}, {a / 2, a / 2}, {-a / 2, a / 2}};
}

inline void run_for(World& w, double seconds) {
  w.initialise();
  while (w.time() < seconds) w.step();
}

}  // namespace sg::test
