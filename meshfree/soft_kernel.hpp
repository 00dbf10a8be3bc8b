#pragma once
// The EFG internal-force kernel of SoftModel (soft_body.hpp has the
// formulas), for one body or for a batch of `kernel_lanes` bodies of one
// shape at once.
//
// Why a batch: the bodies of one shape share their tables (support nodes,
// phi, grad0 phi per entry, 28 bytes per entry, ~150 kB for a 4 cm disc at
// h = 2.5 mm), which live in L2 and were streamed three times per body per
// step. With the nodal values of the batch interleaved (node i of lanes
// 0..L-1 side by side) every table entry is read once for L bodies and the
// per-lane arithmetic is a contiguous vector operation instead of a gather
// (8 lanes: one AVX-512 register, two AVX2 ones). Measured: 4x fewer ns per
// quadrature point than one body at a time (docs/performance.md).
//
// Results do not depend on the batching: each lane runs the same sequence of
// IEEE operations as a single body (no cross-lane sums, no fused
// multiply-add: the file is built with -ffp-contract=off), so a body's forces
// and energy are bit-identical whether it ran alone or in any lane of any
// batch (unit test SoftKernel.BatchEqualsSingleBodiesBitForBit), and so for
// any thread count.
#include "geometry/contour.hpp"
#include "meshfree/maxwell.hpp"

#include <stdexcept>
#include <string>

namespace sg::mf {

struct MaxwellStep;

constexpr int kernel_lanes = 8;

// Read-only view of one shape's tables and law.
struct KernelView {
  int nodes = 0, points = 0;
  const int* start = nullptr;          // point q's entries: [start[q], start[q + 1])
  const int* node = nullptr;           // support node of each entry
  const double* phi = nullptr;         // [-]
  const double* dx = nullptr;          // [1/m] d phi / dX
  const double* dy = nullptr;          // [1/m] d phi / dY
  const double* w = nullptr;           // [m^2] per point
  const double* inv_volume = nullptr;  // [1/m^2] per node, 1 / V_K
  double mu = 0, lambda = 0;           // [Pa]
  bool projected = true;               // projected-J bulk energy (locking remedy)
  MaxwellParams maxwell;
};

// An inverted (or blown-up) quadrature point, in lane `lane` of the call.
struct InvertedPoint : std::domain_error {
  InvertedPoint(const std::string& what, int lane) : std::domain_error(what), lane(lane) {}
  int lane;
};

// One body: f_I = dE/dp_I written, returns E [J/m]. mx may be null (no
// Maxwell branch). Throws InvertedPoint on an inverted point.
double kernel_single(const KernelView& v, const geom::Vec2* p, geom::Vec2* f, MaxwellStep* mx);

// kernel_lanes bodies: p[l], f[l], mx[l] (null or all non-null) per lane;
// energy[l] written. Throws InvertedPoint (the first lane found) if any lane
// has an inverted point.
void kernel_batch(const KernelView& v, const geom::Vec2* const* p, geom::Vec2* const* f, double* energy,
                  MaxwellStep* const* mx);

}  // namespace sg::mf
