#pragma once
// Packing measurements of a World snapshot (seed 001 section 3).
#include "core/world.hpp"

namespace sg {

struct VoidRatio {
  double hull = 0;         // [-] (A_hull - A_solids) / A_solids, seed 001
  double window = 0;       // [-] void ratio inside the measurement window
  double hull_area = 0;    // [m^2]
  double solid_area = 0;   // [m^2]
  Vec2 window_lo{0, 0}, window_hi{0, 0};  // [m]
};

// Hull method: convex hull of all contour nodes. Window method: the box
// between the side walls and the base, shrunk by one grain size d [m] on the
// walls and base, up to one d below the packing surface (mean height of the
// highest contour point in strips of width d), so wall-ordering effects and
// the rough free surface stay out.
VoidRatio void_ratio(const World& w, double d);

double packing_surface(const World& w, double d);  // [m]

// The summary counts of the runs; core/micromechanics.hpp has the full set
// (mechanical Z, contact types, multiple contacts) on the same contacts.
struct Coordination {
  int contacts = 0;   // body-body pairs in contact
  int rattlers = 0;   // bodies with fewer than 2 contacts (walls included)
  double z = 0;       // 2 Nc / Np
};
Coordination coordination(const World& w);

}  // namespace sg
