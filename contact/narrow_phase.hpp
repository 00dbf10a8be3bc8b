#pragma once
// Narrow phase: node-to-segment contact points between two bodies, and the
// analytic fast paths for disks.
//
// Polygon-polygon (and polygon-disk) contacts use both passes: A's contour
// nodes against B's outline, then B's nodes against A's, each with the full
// penalty of DESIGN.md section 2 (force on a node = k_n * gap * tributary
// length), so the result does not depend on which body is called A. A corner
// pressed into a face is seen almost only by the corner's pass; a flat face
// on a flat face is seen by both, so its stiffness is 2 k_n per unit contact
// length (a grain on a wall, one pass, has k_n). Halving each pass would
// make flat-flat contacts k_n but halve corner contacts, whose penetration
// then exceeds 1% of d under seed-001 loads. Every node that is
// inside the other body makes its own point: several contact points between
// one pair (non-convex grains, corner in a notch) come out naturally.
//
// Normal forces come from one potential per pass, the penalty energy of the
// penetrating part of the contour, U = k_n/2 * integral of depth^2 ds, with
// the depth linear along each sub-segment between nodes (exact integral).
// A sub-segment with both nodes inside gives U = k L (s_a^2 + s_a s_b + s_b^2)/6;
// one with only node a inside ends where the depth line crosses zero, with
// the outside node's depth s_b < 0 taken from a's tangent line, and gives
// U = k L s_a^3 / (6 (s_a - s_b)). Node forces are the derivatives of U, so
//  - a flat face pressed over a length a has stiffness k_n a, whatever h;
//  - a corner pressed into a face stiffens as the contact grows (f ~ d^2),
//    as the continuum penalty does;
//  - the outside neighbour of a penetrating node also gets a (small) push,
//    which is what makes the forces conservative when the grains rotate.
// Such neighbour points have depth 0 and no tangential spring.
#include "contact/broad_phase.hpp"
#include "contact/shape_query.hpp"

#include <cstdint>
#include <vector>

namespace sg {

// A body as the narrow phase sees it, all in world coordinates.
struct BodyGeom {
  bool disk = false;             // analytic rigid disk (soft bodies are outlines)
  geom::Vec2 x{0, 0};            // [m] centre of mass
  double cos_t = 1, sin_t = 0;   // rotation of the body frame
  double radius = 0;             // [m] disks only
  const ShapeQuery* query = nullptr;  // polygons: outline in the body frame
  const geom::Vec2* nodes = nullptr;  // [m] contour nodes, world
  const double* tributary = nullptr;  // [m] tributary length per node
  int n_nodes = 0;
  double node_radius = 0;        // [m] rigid bodies: bound on |node - x|; 0: no rigid frame (soft)
  Aabb box;                      // [m] exact box of the contour
  geom::Vec2 to_body(const geom::Vec2& p) const {
    const geom::Vec2 d = p - x;
    return {cos_t * d.x() + sin_t * d.y(), -sin_t * d.x() + cos_t * d.y()};
  }
  geom::Vec2 to_world_dir(const geom::Vec2& d) const {
    return {cos_t * d.x() - sin_t * d.y(), sin_t * d.x() + cos_t * d.y()};
  }
};

struct WallGeom {
  geom::Vec2 a{0, 0}, b{0, 0};   // [m] end points
  geom::Vec2 normal{0, 1};       // unit, pointing into the grains' side
  double reach = 0;              // [m] deepest penetration still detected
};

struct ContactPoint {
  std::int32_t node = -1;       // penetrating node (-1: analytic disk contact)
  std::uint8_t pass = 0;        // 0: a's node in b, 1: b's node in a
  geom::Vec2 point{0, 0};       // [m] where the force acts on both bodies
  geom::Vec2 normal{0, 0};      // unit, from b towards a
  double depth = 0;             // [m] penetration >= 0 (0: outside neighbour)
  double area = 0;              // [m^2] dU/ds / k_n: elastic normal force = k_n * area
  double energy = 0;            // [m^3] U / k_n assigned to this point
  double length = 0;            // [m] effective tributary length, d area / d depth (a
                                //     node's tangent share): tangential stiffness
                                //     k_t * length, damping share
  double stiff = 1;             // [-] tangent normal stiffness / (k_n length): 1 for the
                                //     linear law, 3/2 sqrt(d / d_ref) for Hertz (dashpot)
  std::int32_t edge = -1;       // outline edge of the other body nearest to the node
  double t = 0;                 // [-] where on that edge (a soft body takes the
                                //     reaction there, split (1 - t, t) to its end points)
  geom::Vec2 vrel{0, 0};        // [m/s] velocity of a minus b at point (set by the World)
  // Filled by the contact law:
  double fn = 0;                // [N/m] normal force on a (along normal)
  geom::Vec2 ft{0, 0};          // [N/m] tangential force on a
  geom::Vec2 fd{0, 0};          // [N/m] its dashpot part (normal + tangential) on a
  geom::Vec2 fs{0, 0};          // [N/m] its tangential spring or sliding part on a
};

struct NarrowPhaseSettings {
  double disk_contact_length = 0.0;  // [m] stiffness length of analytic disk contacts
  // Hertz-type law of the analytic disk contacts (disk-disk, disk-wall):
  // f_n = k_n L d (d / d_ref)^(1/2), U = 2/5 k_n L d^(5/2) / d_ref^(1/2);
  // the secant stiffness equals k_n L at d = d_ref. 0: linear (f_n = k_n L d).
  double hertz_depth = 0.0;          // [m] d_ref
};

// Appends the contact points of body a against body b.
// Verlet-style list of one node pass of two rigid bodies: the nodes of
// `from` that were inside `into` or at most `margin` outside it, at a
// relative pose (from's centre and rotation in into's frame). While the
// nodes have moved less than the margin relative to `into` since (a bound
// from the relative translation and rotation), no other node can be inside,
// so the pass tests only these: the same hits, in the same order.
struct NodeList {
  std::vector<std::int32_t> nodes;
  geom::Vec2 rel{0, 0};          // [m] from's centre in into's body frame at the build
  double c = 1, s = 0;           // cos, sin of the relative rotation at the build
  double margin = 0;             // [m]
  bool valid = false;
};
struct PairNodeLists {
  NodeList pass[2];              // 0: a's nodes in b, 1: b's nodes in a
};

// lists: optional, kept by the caller between steps for this pair (a, b).
void collide_bodies(const BodyGeom& a, const BodyGeom& b, const NarrowPhaseSettings& s,
                    std::vector<ContactPoint>& out, PairNodeLists* lists = nullptr);
// Appends the contact points of body a against a wall (b = the wall).
void collide_wall(const BodyGeom& a, const WallGeom& w, const NarrowPhaseSettings& s,
                  std::vector<ContactPoint>& out);

}  // namespace sg
