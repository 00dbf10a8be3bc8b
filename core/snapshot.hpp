#pragma once
// HDF5 snapshots, schema "softgrain-snapshot" version 1 (docs/snapshot_schema.md).
// Readable from Python with h5py alone; written to NAME.tmp and renamed.
#include "core/world.hpp"

#include <string>
#include <vector>

namespace sg {

constexpr int snapshot_schema_version = 1;

void write_snapshot(const World& w, const std::string& path);

// What a reader gets back (enough for analysis tools: contours and walls).
struct SnapshotData {
  int schema_version = 0;
  double time = 0;                       // [s]
  std::int64_t step = 0;
  std::vector<std::uint8_t> kind;        // BodyKind per body
  std::vector<Vec2> position, velocity;  // [m], [m/s]
  std::vector<double> angle, area;       // [rad], [m^2]
  std::vector<double> omega;             // [rad/s]
  std::vector<double> mass;              // [kg/m]
  std::vector<std::int64_t> contour_offset;  // N+1
  std::vector<Vec2> contour;             // [m] world contour nodes
  std::vector<Vec2> wall_a, wall_b;      // [m]
  std::vector<std::int32_t> material;    // per body
  // Contacts: one row per body pair with points; body_b < 0 is wall -(b+1).
  std::vector<std::int32_t> contact_a, contact_b;
  std::vector<Vec2> contact_force, contact_point;  // [N/m] on body_a, [m] mean point
  std::vector<Vec2> contact_normal;      // [-] resultant normal (unit)
  std::vector<Vec2> wall_normal, wall_force;  // [-] towards the grains, [N/m] of the grains on the wall
  // Soft grains (empty in snapshots without a soft/ group).
  std::vector<std::int32_t> soft_body, soft_shape;
  std::vector<std::int64_t> soft_offset;  // S+1
  std::vector<Vec2> soft_p, soft_v;      // [m], [m/s] nodal parameter positions, velocities
  // Contact points (contact_points/), each with its pair (contacts/body_a,
  // body_b; body_b < 0 is wall -(body_b + 1)); force on body_a.
  bool has_contacts = false;  // the file has contacts/ (every softgrain snapshot does)
  std::vector<std::int64_t> point_contact;
  std::vector<std::int32_t> point_node, point_pass;
  std::vector<Vec2> point_xy, point_normal, point_force;  // [m], [-], [N/m]
  std::vector<double> point_depth, point_fn;               // [m], [N/m]
};
SnapshotData read_snapshot(const std::string& path);  // InputError on bad files

}  // namespace sg
