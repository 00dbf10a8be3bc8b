#pragma once
// The contact network of one state, as the micromechanics sees it
// (docs/micromechanics.md), built from a live World or from a snapshot, so
// that runs and `softgrain analyze` measure exactly the same thing.
//
// What "a contact" is. The narrow phase makes one contact POINT per
// penetrating node (both passes), so two grains pressed flat together touch
// at many points, and two non-convex grains can touch at several separate
// places. Here all points between one pair of bodies make ONE contact:
//   - force  F = sum of the point forces (normal + tangential) on body a [N/m];
//   - normal n = direction of sum fn_i n_i (from b towards a), the resultant
//     normal force; fn = F . n its normal component [N/m] (a pulling dashpot
//     can make it slightly negative); ft = |F - fn n| [N/m];
//   - points: the count of node contact points is kept, and the points are
//     grouped into PATCHES, separate touching places: two points are in the
//     same patch when they are closer than `patch_gap` x the larger contour
//     node spacing of the two bodies (single linkage). One patch is a single
//     contact, several a multiple contact (seed 004's EE1 and EEm).
//   - length: the contact length [m], the larger over the two passes of the
//     length of the contour between consecutive penetrating nodes (depth > 0)
//     of that pass's body; a corner in a face is seen by one pass, flat on
//     flat by both. Exact for flat faces; a curved contact comes out short by
//     less than one node spacing at each end.
// A grain-wall contact is a contact with the wall (b < 0 is wall -(b + 1));
// coordination numbers count grain-grain contacts only.
#include "core/snapshot.hpp"
#include "core/world.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sg {

enum class ContactType : std::uint8_t { rigid_rigid = 0, rigid_soft = 1, soft_soft = 2, wall = 3 };
const char* contact_type_name(ContactType t);  // "rigid_rigid", ...

struct NetPoint {
  Vec2 point{0, 0};   // [m]
  Vec2 force{0, 0};   // [N/m] on body a
  double fn = 0;      // [N/m] the point's normal force
  Vec2 normal{0, 0};  // unit, from b towards a
  double depth = 0;   // [m]
  int node = -1;      // penetrating node (-1: analytic disk contact)
  int pass = 0;       // 0: a's node in b, 1: b's node in a
};

struct NetContact {
  int a = 0, b = 0;                  // bodies; b < 0 is wall -(b + 1)
  ContactType type = ContactType::rigid_rigid;
  Vec2 force{0, 0};                  // [N/m] resultant on a
  Vec2 normal{0, 1};                 // unit, from b towards a
  double fn = 0, ft = 0;             // [N/m]
  Vec2 point{0, 0};                  // [m] mean of the points
  int first = 0, count = 0;          // its points: points[first, first + count)
  int patches = 1;                   // separate touching places
  double length = 0;                 // [m] contact length
  bool wall() const { return b < 0; }
};

struct NetWall {
  Vec2 a{0, 0}, b{0, 0};             // [m]
  Vec2 normal{0, 1};                 // unit, towards the grains
  Vec2 force{0, 0};                  // [N/m] of the grains on the wall
};

struct ContactNetwork {
  // Bodies.
  std::vector<BodyKind> kind;
  std::vector<Vec2> x, v;                 // [m], [m/s] centre of mass (soft: of the nodes)
  std::vector<double> omega, mass;        // [rad/s] (soft: L / I of the nodes), [kg/m]
  std::vector<double> area, area_now;     // [m^2] reference and current (soft: deformed ring)
  std::vector<int> contour_start{0};      // body i's nodes: contour[contour_start[i], [i + 1])
  std::vector<Vec2> contour;              // [m] world contour nodes (counter-clockwise)
  std::vector<NetWall> walls;
  std::vector<NetContact> contacts;       // grain-grain and grain-wall
  std::vector<NetPoint> points;
  double time = 0;                        // [s]
  std::size_t size() const { return kind.size(); }
  bool soft(int i) const { return kind[i] == BodyKind::soft; }
};

struct NetworkSettings {
  double patch_gap = 3.0;  // [-] points closer than this x node spacing are one touching place
};

ContactNetwork contact_network(const World& w, const NetworkSettings& s = {});
// InputError (naming `path`) when the snapshot has no contacts/ group.
ContactNetwork contact_network(const SnapshotData& d, const std::string& path, const NetworkSettings& s = {});

}  // namespace sg
