// EFG internal forces, three sweeps over the shape's tables (the formulas
// are in soft_body.hpp):
//  A: F, the shear stress w P_dev and cof F per point; w phi J to the nodes;
//  B: Jbar = sum phi Jhat, the bulk pressure, w phi pi to the nodes;
//  C: pbar = sum phi pihat, f_I += (w P_dev + w pbar cof F) grad0 phi_I.
// The unprojected law adds its bulk part in A and skips B. Every nodal and
// per-point scratch value is stored lane-interleaved, [i][lane], so a table
// entry is read once for all W lanes (see soft_kernel.hpp); the x and y
// values of a node are one block, [i][x lanes, y lanes].
// The lane packs are passed by value only between inlined functions of this
// file, so the compiler's note that their ABI differs with and without AVX
// concerns no call.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "meshfree/soft_kernel.hpp"

#include "meshfree/log_series.hpp"
#include "meshfree/soft_body.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sg::mf {
using geom::Vec2;
namespace {

// J above this is a blown-up body, not a deformation (and outside the range
// log_series is written for).
constexpr double j_max = 1e100;

[[noreturn]] void inverted(const char* what, double J, int q, int lane) {
  std::string m = "soft grain: ";
  m += what;
  m += " = " + std::to_string(J) + (J > 0 ? " is not below 1e100" : " <= 0") + " at quadrature point " +
       std::to_string(q) + " (inverted material)";
  throw InvertedPoint(m, lane);
}

// Lane packs: W = 1 is a double, W = kernel_lanes a GCC vector of doubles
// (lowered to whatever the build's ISA has); the arithmetic is written once
// for both, so a lane performs exactly the scalar operations.
template <int W>
struct VectorOf;
// U is T at the alignment of a double: the scratch arrays hold lane packs
// at any multiple of 8 bytes. Loads and stores go through U, a vector of
// doubles, and not through memcpy: a memcpy store may alias anything, which
// made the compiler reload every scratch and table pointer after each store.
template <>
struct VectorOf<4> {
  typedef double T __attribute__((vector_size(4 * sizeof(double))));
  typedef double U __attribute__((vector_size(4 * sizeof(double)), aligned(8)));
};
template <>
struct VectorOf<8> {
  typedef double T __attribute__((vector_size(8 * sizeof(double))));
  typedef double U __attribute__((vector_size(8 * sizeof(double)), aligned(8)));
};

template <int W>
struct Pack {
  using T = typename VectorOf<W>::T;
  using U = typename VectorOf<W>::U;
  static T load(const double* p) { return *reinterpret_cast<const U*>(p); }
  static void store(double* p, T v) { *reinterpret_cast<U*>(p) = v; }
  static double get(T v, int l) { return v[l]; }
  static void set(T& v, int l, double x) { v[l] = x; }
};
template <>
struct Pack<1> {
  using T = double;
  static T load(const double* p) { return *p; }
  static void store(double* p, T v) { *p = v; }
  static double get(T v, int) { return v; }
  static void set(T& v, int, double x) { v = x; }
};

template <int W>
[[gnu::always_inline]] inline void check_lanes(const char* what, typename Pack<W>::T J, int q) {
  for (int l = 0; l < W; ++l) {
    const double x = Pack<W>::get(J, l);
    if (!(x > 0 && x < j_max)) inverted(what, x, q, l);
  }
}

template <int W>
[[gnu::always_inline]] inline typename Pack<W>::T log_lanes(typename Pack<W>::T x) {
  return log_series(x);  // one vector evaluation for all lanes
}

// Scratch of one call, lane-interleaved; thread_local so that OpenMP threads
// running bodies side by side never share it.
struct Scratch {
  std::vector<double> buf;
  double *ux, *uy, *nodal, *pi, *fx, *fy, *Pw, *cof, *FQw;
  void size(int n, int nq, int W, bool branch) {
    const std::size_t nW = static_cast<std::size_t>(n) * W, qW = static_cast<std::size_t>(nq) * W;
    // The arrays start on a 64-byte line and hold whole packs of W doubles,
    // so no 8-lane pack (64 bytes) straddles two cache lines.
    buf.resize(6 * nW + (branch ? 12 : 8) * qW + 8);
    const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(buf.data());
    ux = buf.data() + ((64 - a % 64) % 64) / sizeof(double);
    // x and y of a node side by side ([i][x lanes, y lanes]): the two packs
    // a support entry reads or writes are one 2W-double block.
    uy = ux + W, nodal = ux + 2 * nW, pi = nodal + nW, fx = pi + nW, fy = fx + W;
    Pw = fx + 2 * nW, cof = Pw + 4 * qW, FQw = cof + 4 * qW;
  }
};

template <int W>
[[gnu::always_inline]] inline void shift_positions(const KernelView& v, const Vec2* const* p, Scratch& s) {
  const int n = v.nodes;
  for (int l = 0; l < W; ++l) {
    Vec2 m(0, 0);  // the mean: sum grad0 phi_I = 0, so F does not change and no digits are lost
    for (int i = 0; i < n; ++i) m += p[l][i];
    m /= n;
    for (int i = 0; i < n; ++i) {
      s.ux[i * 2 * W + l] = p[l][i].x() - m.x();
      s.uy[i * 2 * W + l] = p[l][i].y() - m.y();
    }
  }
}

// The Maxwell branch at point q, lane by lane (scalar: it is an option).
template <int W>
[[gnu::always_inline]] inline void maxwell_point(const KernelView& v, int q, const double* F, MaxwellStep* const* mx,
                                                 double* P, double* B) {
  const double w = v.w[q];
  for (int l = 0; l < W; ++l) {
    const double F00 = F[0 * W + l], F01 = F[1 * W + l], F10 = F[2 * W + l], F11 = F[3 * W + l];
    const double Cq[3] = {F00 * F00 + F10 * F10, F00 * F01 + F10 * F11, F01 * F01 + F11 * F11};
    double* st = mx[l]->state + maxwell_state_size * static_cast<std::size_t>(q);
    maxwell_update(v.maxwell, v.mu, mx[l]->dt, Cq, st);
    B[0 * W + l] = w * (F00 * st[0] + F01 * st[1]);
    B[1 * W + l] = w * (F00 * st[1] + F01 * st[2]);
    B[2 * W + l] = w * (F10 * st[0] + F11 * st[1]);
    B[3 * W + l] = w * (F10 * st[1] + F11 * st[2]);
    for (int c = 0; c < 4; ++c) P[c * W + l] += B[c * W + l];
    mx[l]->energy += w * maxwell_energy(v.maxwell, v.mu, st);
  }
}

// Sweep A at point q, lanes side by side.
template <int W>
[[gnu::always_inline]] inline void sweep_a_point(const KernelView& v, int q, double eq, MaxwellStep* const* mx,
                                                 Scratch& s, typename Pack<W>::T& E) {
  using K = Pack<W>;
  using T = typename K::T;
  const int* __restrict node = v.node;
  const double* __restrict dx = v.dx;
  const double* __restrict dy = v.dy;
  const double* __restrict ux = s.ux;
  const double* __restrict uy = s.uy;
  const int k0 = v.start[q], k1 = v.start[q + 1];
  T F00{}, F01{}, F10{}, F11{};
  for (int k = k0; k < k1; ++k) {
    const double a = dx[k], b = dy[k];
    const T x = K::load(&ux[node[k] * 2 * W]), y = K::load(&uy[node[k] * 2 * W]);
    F00 += x * a;
    F01 += x * b;
    F10 += y * a;
    F11 += y * b;
  }
  const T J = F00 * F11 - F01 * F10;
  check_lanes<W>("det F", J, q);
  const double w = v.w[q], mu = v.mu, lambda = v.lambda;
  double* P = &s.Pw[4 * W * static_cast<std::size_t>(q)];
  double* C = &s.cof[4 * W * static_cast<std::size_t>(q)];
  const T lnJ = log_lanes<W>(J);
  // cof F = J F^-T = [F11, -F10; -F01, F00]; F^-T = cof / J.
  const T c00 = F11, c01 = -F10, c10 = -F01, c11 = F00;
  const T a = mu / J;
  K::store(P + 0 * W, w * (mu * F00 - a * c00) * eq);
  K::store(P + 1 * W, w * (mu * F01 - a * c01) * eq);
  K::store(P + 2 * W, w * (mu * F10 - a * c10) * eq);
  K::store(P + 3 * W, w * (mu * F11 - a * c11) * eq);
  E += w * 0.5 * mu * (F00 * F00 + F01 * F01 + F10 * F10 + F11 * F11 - 2 - 2 * lnJ) * eq;
  if (mx[0]) {  // overstress Q (second Piola-Kirchhoff): first Piola part F Q
    double F[4 * W];
    K::store(F + 0 * W, F00), K::store(F + 1 * W, F01), K::store(F + 2 * W, F10), K::store(F + 3 * W, F11);
    maxwell_point<W>(v, q, F, mx, P, &s.FQw[4 * W * static_cast<std::size_t>(q)]);
  }
  if (v.projected) {
    K::store(C + 0 * W, w * c00), K::store(C + 1 * W, w * c01);
    K::store(C + 2 * W, w * c10), K::store(C + 3 * W, w * c11);
    const double* __restrict phi = v.phi;
    double* __restrict nodal = s.nodal;
    for (int k = k0; k < k1; ++k) {
      const double wphi = w * phi[k];
      double* nd = &nodal[node[k] * W];
      K::store(nd, K::load(nd) + wphi * J);
    }
  } else {  // bulk part at the point: pressure lambda lnJ / J times cof
    const T b = w * lambda * lnJ / J;
    for (int c = 0; c < 4; ++c) {
      const T cc = c == 0 ? c00 : c == 1 ? c01 : c == 2 ? c10 : c11;
      K::store(P + c * W, K::load(P + c * W) + b * cc);
      K::store(C + c * W, T{});
    }
    E += w * 0.5 * lambda * lnJ * lnJ;
  }
}

// Sweep B: Jbar at the points from the nodal Jhat, the bulk pressure back to
// the nodes (pihat).
template <int W>
[[gnu::always_inline]] inline void sweep_b(const KernelView& v, Scratch& s, typename Pack<W>::T& E) {
  using K = Pack<W>;
  using T = typename K::T;
  const int n = v.nodes, nq = v.points;
  const int* __restrict start = v.start;
  const int* __restrict node = v.node;
  const double* __restrict phi = v.phi;
  const double* __restrict inv_volume = v.inv_volume;
  double* __restrict nodal = s.nodal;
  double* __restrict pi = s.pi;
  const double lambda = v.lambda;
  for (int i = 0; i < n; ++i) K::store(&nodal[i * W], K::load(&nodal[i * W]) * inv_volume[i]);
  std::fill(pi, pi + static_cast<std::size_t>(n) * W, 0.0);
  for (int q = 0; q < nq; ++q) {
    const int k0 = start[q], k1 = start[q + 1];
    T Jb{};
    for (int k = k0; k < k1; ++k) Jb += phi[k] * K::load(&nodal[node[k] * W]);
    check_lanes<W>("projected J", Jb, q);
    const double w = v.w[q];
    const T lnJ = log_lanes<W>(Jb);
    E += w * 0.5 * lambda * lnJ * lnJ;
    const T wpi = w * lambda * lnJ / Jb;
    for (int k = k0; k < k1; ++k) {
      double* pp = &pi[node[k] * W];
      K::store(pp, K::load(pp) + wpi * phi[k]);
    }
  }
  for (int i = 0; i < n; ++i) K::store(&pi[i * W], K::load(&pi[i * W]) * inv_volume[i]);
}

// Sweep C: nodal forces of the stresses S = P (+ pbar cof) per point.
template <int W>
[[gnu::always_inline]] inline void sweep_c(const KernelView& v, const double* Pw, bool pressure, Scratch& s) {
  using K = Pack<W>;
  using T = typename K::T;
  const int n = v.nodes, nq = v.points;
  const int* __restrict start = v.start;
  const int* __restrict node = v.node;
  const double* __restrict phi = v.phi;
  const double* __restrict dx = v.dx;
  const double* __restrict dy = v.dy;
  const double* __restrict pi = s.pi;
  const double* __restrict cof = s.cof;
  double* __restrict fx = s.fx;
  double* __restrict fy = s.fy;
  std::fill(fx, fx + static_cast<std::size_t>(n) * 2 * W, 0.0);  // fx and fy
  for (int q = 0; q < nq; ++q) {
    const int k0 = start[q], k1 = start[q + 1];
    T pb{};
    if (pressure)
      for (int k = k0; k < k1; ++k) pb += phi[k] * K::load(&pi[node[k] * W]);
    const double* P = &Pw[4 * W * static_cast<std::size_t>(q)];
    const double* C = &cof[4 * W * static_cast<std::size_t>(q)];
    const T S00 = K::load(P + 0 * W) + pb * K::load(C + 0 * W);
    const T S01 = K::load(P + 1 * W) + pb * K::load(C + 1 * W);
    const T S10 = K::load(P + 2 * W) + pb * K::load(C + 2 * W);
    const T S11 = K::load(P + 3 * W) + pb * K::load(C + 3 * W);
    for (int k = k0; k < k1; ++k) {
      const double a = dx[k], b = dy[k];
      double* gx = &fx[node[k] * 2 * W];
      double* gy = &fy[node[k] * 2 * W];
      K::store(gx, K::load(gx) + (S00 * a + S01 * b));
      K::store(gy, K::load(gy) + (S10 * a + S11 * b));
    }
  }
}

template <int W>
[[gnu::always_inline]] inline void store_forces(int n, const Scratch& s, Vec2* const* f) {
  for (int l = 0; l < W; ++l)
    for (int i = 0; i < n; ++i) f[l][i] = Vec2(s.fx[i * 2 * W + l], s.fy[i * 2 * W + l]);
}

template <int W>
[[gnu::always_inline]] inline void run(const KernelView& v, const Vec2* const* p, Vec2* const* f, double* energy,
                                       MaxwellStep* const* mx) {
  thread_local Scratch s;
  const bool branch = v.maxwell.on() && mx[0];
  MaxwellStep* const none[W] = {};
  if (!branch) mx = none;
  s.size(v.nodes, v.points, W, branch);
  shift_positions<W>(v, p, s);
  // Equilibrium share of the mu-term (1: purely elastic).
  const double eq = branch ? 1 - v.maxwell.ratio : 1.0;
  typename Pack<W>::T E{};
  if (branch)
    for (int l = 0; l < W; ++l) mx[l]->energy = 0;
  std::fill(s.nodal, s.nodal + static_cast<std::size_t>(v.nodes) * W, 0.0);
  for (int q = 0; q < v.points; ++q) sweep_a_point<W>(v, q, eq, mx, s, E);
  if (v.projected) sweep_b<W>(v, s, E);
  sweep_c<W>(v, s.Pw, v.projected, s);
  store_forces<W>(v.nodes, s, f);
  if (branch) {  // the branch's share of the forces, for its work (World)
    sweep_c<W>(v, s.FQw, false, s);
    Vec2* fb[W];
    for (int l = 0; l < W; ++l) fb[l] = mx[l]->branch_force;
    store_forces<W>(v.nodes, s, fb);
  }
  for (int l = 0; l < W; ++l) energy[l] = Pack<W>::get(E, l);
}

}  // namespace

double kernel_single(const KernelView& v, const Vec2* p, Vec2* f, MaxwellStep* mx) {
  double e = 0;
  run<1>(v, &p, &f, &e, &mx);
  return e;
}

// Three builds of the batch, picked at load time for the CPU (the 8 lanes
// fill one AVX-512 or two AVX2 registers); all give the same bits, since
// none fuses multiply-adds.
__attribute__((target_clones("avx512f", "avx2", "default"))) void kernel_batch(const KernelView& v, const Vec2* const* p,
                                                                      Vec2* const* f, double* energy,
                                                                      MaxwellStep* const* mx) {
  run<kernel_lanes>(v, p, f, energy, mx);
}

}  // namespace sg::mf
