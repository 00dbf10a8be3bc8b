// EFG internal-force kernel: ns per integration point and node-steps per
// second for a set of seed-001 rubber discs (d = 4 cm), 1 and 2 threads.
// Threads split the bodies (each body's forces are summed by one thread, so
// the result does not depend on the thread count).
#include "bench_efg.hpp"

#include "geometry/contour.hpp"
#include "meshfree/soft_body.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <random>

namespace sg::bench {
namespace {
using clk = std::chrono::steady_clock;

using Bodies = std::vector<std::vector<geom::Vec2>>;

// One body per call, or kernel_lanes bodies of the shape per call (the
// World's path); threads split the calls.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One pass over all bodies: wall seconds returned, this thread's CPU seconds
// added to cpu (with one thread: the time the kernel really ran, without the
// time other processes held the core).
double pass(const mf::SoftModel& m, const Bodies& p, Bodies& f, bool batched, double& cpu) {
  const int bodies = static_cast<int>(p.size());
  const double c0 = thread_cpu_seconds();
  const auto t0 = clk::now();
  if (!batched) {
#pragma omp parallel for schedule(static)
    for (int b = 0; b < bodies; ++b) m.internal_forces(p[b].data(), f[b].data());
  } else {
    constexpr int L = mf::kernel_lanes;
#pragma omp parallel for schedule(static)
    for (int b = 0; b < bodies / L; ++b) {
      const geom::Vec2* pl[L];
      geom::Vec2* fl[L];
      double e[L];
      for (int l = 0; l < L; ++l) pl[l] = p[L * b + l].data(), fl[l] = f[L * b + l].data();
      m.internal_forces_batch(pl, fl, e, nullptr);
    }
  }
  const double wall = std::chrono::duration<double>(clk::now() - t0).count();
  cpu += thread_cpu_seconds() - c0;
  return wall;
}

// The fastest of `repeats` timings of `calls` passes: the machine is shared,
// and the minimum is the run that other processes disturbed least (the
// median is reported beside it). The batched rows take 25 repeats, about
// 1 s: other tenants of the host slow a core for seconds at a time, and a
// shorter row is either all disturbed or not at all.
Row kernel(const mf::SoftModel& m, int bodies, int threads, int calls, bool batched, int repeats) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2e-4, 2e-4);  // [m] a strained state
  Bodies p(bodies, m.reference()), f(bodies, std::vector<geom::Vec2>(m.nodes()));
  for (auto& b : p)
    for (geom::Vec2& x : b) x += geom::Vec2(u(rng), u(rng));
  omp_set_num_threads(threads);
  double cpu_best = 1e300;
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    double t = 0, cpu = 0;
    for (int c = 0; c < calls; ++c) t += pass(m, p, f, batched, cpu);
    times.push_back(t);
    cpu_best = std::min(cpu_best, cpu);
  }
  std::sort(times.begin(), times.end());
  const double s = times.front(), median = times[times.size() / 2];
  const double qp = static_cast<double>(m.tables().w.size()) * bodies * calls;
  const double nbr = static_cast<double>(m.tables().node.size()) / m.tables().w.size();
  const std::string name = std::string("efg_internal_forces_") + (batched ? "batch_" : "") + std::to_string(threads) + "t";
  Row r{name, bodies, calls, s, "", 1e9 * s / qp};
  r.note = std::to_string(m.nodes()) + " nodes, " + std::to_string(m.tables().w.size()) + " qp, " +
           std::to_string(nbr).substr(0, 4) + " neighbours/qp per disc; " +
           std::to_string(static_cast<long long>(m.nodes() * bodies * calls / s)) + " node-steps/s; best of " +
           std::to_string(repeats) + ", median " + std::to_string(1e9 * median / qp).substr(0, 5) + " ns/qp";
  if (threads == 1)
    r.note += "; thread CPU time " + std::to_string(1e9 * cpu_best / qp).substr(0, 5) + " ns/qp";
  return r;
}
}  // namespace

std::vector<Row> efg_kernel_rows() {
  // Seed-001 rubber disc, h = 2.5 mm, default quadrature and support.
  const mf::SoftModel m(geom::circle_polygon(0.02, 50), mf::SoftMaterial{}, mf::SoftSettings{0.0025});
  // bodies: a multiple of kernel_lanes.
  std::vector<Row> rows;
  for (bool batched : {false, true})
    for (int threads : {1, 2}) rows.push_back(kernel(m, 64, threads, 40, batched, batched ? 25 : 5));
  return rows;
}

}  // namespace sg::bench
