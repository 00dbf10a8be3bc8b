// softgrain benchmarks: one entry point, a table on stdout and a CSV file.
//   softgrain_bench [OUT.csv] [--steps N]   (N: disk steps, default 50 000)
// 1. 400 angular grains, seed-001 parameters: the whole deposition, from the
//    grid to the equilibrium criterion (free fall and dense packing alike).
// 2. 2000 rigid disks, the system of tests/bench/peer (LAMMPS peer input), with
//    LAMMPS run on the same machine in the same benchmark when `lmp` exists.
//    Then the node-to-segment narrow phase on its final packing: ns per
//    candidate pair (the packing at rest, every candidate pair tested).
// 3. The EFG internal-force kernel of soft grains, 1 and 2 threads.
// 4. Pore pixelization of a 2000-grain snapshot, and the scipy/scikit-image
//    peer on the same mask (bench_pores.hpp); --snapshot PATH to use another.
//   --only NAME runs one group: angular, disks, efg, pores; pores_study runs
//   the resolution study of docs/pores.md, fullscale (or fullscale_srm0,
//   fullscale_srm30) the 2000-grain seed-001 deposition + oedometer wall
//   times (bench_fullscale.hpp), fullscale_quasistatic (or
//   fullscale_quasistatic_srm30) the SRM-0 (SRM-30) oedometer at 5 and 2.5
//   cm/s compared (issue 4); these only when asked.
// Numbers are measurements of this machine: compare ratios, not seconds.
#include "bench_efg.hpp"
#include "bench_fullscale.hpp"
#include "bench_pores.hpp"
#include "core/deposition.hpp"
#include "core/oedometer.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {
using clk = std::chrono::steady_clock;

double seconds_since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

double run_steps(sg::World& w, int steps) {
  w.step();  // first step builds the candidate list
  const auto t0 = clk::now();
  for (int i = 0; i < steps; ++i) w.step();
  return seconds_since(t0);
}

using sg::bench::Row;

Row angular_400() {
  sg::DepositionConfig c = sg::read_deposition_config(SOFTGRAIN_SOURCE_DIR "/data/examples/deposit_400_seed001.toml");
  const sg::DepositionResult r = sg::run_deposition(c, {"/tmp/softgrain_bench_400", true, false});
  return {"deposition_400_angular", 400, r.steps, r.wall_seconds,
          std::string("to equilibrium (") + (r.equilibrium ? "reached" : "NOT reached") + "), " +
              std::to_string(r.time) + " s simulated"};
}

// The narrow phase of the settled 400-grain packing (angular_400's run
// directory): detect_contacts repeated, its narrow-phase stage time over the
// candidate pairs it tested.
Row narrow_phase_400(const std::string& run_dir, int calls) {
  sg::DepositionConfig pk;
  sg::World w = sg::load_packing(run_dir, pk);
  w.profile() = {};
  long long pairs = 0;
  for (int k = 0; k < calls; ++k) {
    w.detect_contacts();
    pairs += static_cast<long long>(w.pairs().size());
  }
  const double s = w.profile()[sg::Stage::narrow_phase];
  Row r{"narrow_phase_400_angular", 400, calls, s, std::to_string(pairs / calls) + " candidate pairs (ns/qp: per pair)"};
  r.per_item_ns = 1e9 * s / static_cast<double>(pairs);
  return r;
}

Row disks_2000(int steps) {
  // tests/bench/peer/README.md: k = 1e6 N/m per contact, dt = 2e-5 s, mu = 0.5.
  sg::DepositionConfig c;
  c.count = 2000;
  c.disk_fraction = 1.0;
  c.box_width = 2.0;
  c.box_height = 4.0;
  c.spacing = 1.2;
  c.disk_contact_length = 0.0025;
  c.grain = {1e6 / 0.0025, 2.0 / 7.0 * 1e6 / 0.0025, 0.5, 0.03};
  c.wall = c.grain;
  c.dt = 2e-5;
  sg::World w = sg::build_deposition(c);
  const double s = run_steps(w, steps);
  return {"deposition_2000_disks", 2000, steps, s, "Hookean disks, dt 2e-5 s"};
}

// A deposited packing for the pore rows: deposited once from `config` into
// `dir` (the 2000-grain one takes about half an hour) and reused.
std::string deposited(const std::string& config, const std::string& dir) {
  const std::string snap = dir + "/final.h5";
  if (!std::filesystem::exists(snap)) {
    std::printf("depositing %s into %s for the pore rows (once)\n", config.c_str(), dir.c_str());
    sg::DepositionConfig c = sg::read_deposition_config(config);
    sg::run_deposition(c, {dir, true, false});
  }
  return snap;
}

Row lammps_2000(int steps) {
  const std::string in = std::string(SOFTGRAIN_SOURCE_DIR) + "/tests/bench/peer/lammps_disk_deposition_2d.in";
  if (std::system("command -v lmp > /dev/null 2>&1") != 0) return {"lammps_2000_disks", 2000, 0, 0, "lmp not installed"};
  const std::string cmd = "sed 's/^run 50000/run " + std::to_string(steps) + "/' " + in +
                          " > /tmp/sg_lmp.in && lmp -in /tmp/sg_lmp.in -log /tmp/sg_lmp.log > /dev/null 2>&1";
  const auto t0 = clk::now();
  const int rc = std::system(cmd.c_str());
  const double whole = seconds_since(t0);
  if (rc) return {"lammps_2000_disks", 2000, steps, whole, "lmp failed"};
  // The peer's own "Loop time of T on 1 procs": the stepping alone, as
  // deposition_2000_disks times only its steps (no set-up, no output).
  std::ifstream log("/tmp/sg_lmp.log");
  double loop = 0;
  for (std::string line; std::getline(log, line);)
    if (line.rfind("Loop time of ", 0) == 0) loop = std::atof(line.c_str() + 13);
  if (loop <= 0) return {"lammps_2000_disks", 2000, steps, whole, "whole lmp process (no loop time in its log)"};
  char note[96];
  std::snprintf(note, sizeof note, "lmp loop time (whole process %.3f s)", whole);
  return {"lammps_2000_disks", 2000, steps, loop, note};
}
}  // namespace

int main(int argc, char** argv) {
  std::string out = "bench.csv", only, snapshot;
  int steps = 50000;  // the LAMMPS peer input runs 50 000 steps
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--steps" && i + 1 < argc) steps = std::atoi(argv[++i]);
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--snapshot" && i + 1 < argc) snapshot = argv[++i];
    else out = a;
  }
  std::vector<Row> rows;
  if (only.empty() || only == "angular") {
    rows.push_back(angular_400());
    rows.push_back(narrow_phase_400("/tmp/softgrain_bench_400", 200));
  }
  double ours = 0, peer = 0;
  if (only.empty() || only == "disks") {
    rows.push_back(disks_2000(steps));
    rows.push_back(lammps_2000(steps));
    ours = rows[rows.size() - 2].seconds;
    peer = rows.back().seconds;
  }
  if (only.empty() || only == "efg")
    for (const Row& r : sg::bench::efg_kernel_rows()) rows.push_back(r);
  if (only.empty() || only == "pores") {
    const std::string snap = snapshot.empty() ? deposited(SOFTGRAIN_SOURCE_DIR "/tests/bench/pores_2000.toml",
                                                          "/tmp/softgrain_bench_pores_2000")
                                              : snapshot;
    for (const Row& r : sg::bench::pores_rows(snap, "/tmp/softgrain_bench_pores")) rows.push_back(r);
  }
  // Full scale (tens of minutes to hours): only when asked.
  if (only == "fullscale" || only == "fullscale_srm0" || only == "fullscale_srm30" ||
      only.rfind("fullscale_quasistatic", 0) == 0)
    for (const Row& r : sg::bench::fullscale_rows("/tmp/softgrain_bench_fullscale",
                                                  only == "fullscale" ? "" : only.substr(10)))
      rows.push_back(r);
  if (only == "pores_study") {
    const std::string snap =
        snapshot.empty() ? deposited(SOFTGRAIN_SOURCE_DIR "/data/examples/demo.toml", "/tmp/softgrain_bench_demo") : snapshot;
    sg::bench::pores_resolution_study(snap, out);
    return 0;
  }
  std::printf("%-26s %7s %8s %10s %14s %8s  %s\n", "benchmark", "bodies", "steps", "seconds", "steps/s", "ns/qp", "note");
  std::ofstream csv(out);
  csv << "benchmark,bodies,steps,seconds,steps_per_second,body_steps_per_second,ns_per_qp,note\n";
  for (const Row& r : rows) {
    const double sps = r.seconds > 0 ? r.steps / r.seconds : 0;
    std::printf("%-26s %7d %8lld %10.3f %14.1f %8.1f  %s\n", r.name.c_str(), r.bodies, r.steps, r.seconds, sps,
                r.per_item_ns, r.note.c_str());
    csv << r.name << ',' << r.bodies << ',' << r.steps << ',' << r.seconds << ',' << sps << ',' << sps * r.bodies
        << ',' << r.per_item_ns << ",\"" << r.note << "\"\n";
  }
  if (ours > 0 && peer > 0) std::printf("softgrain / LAMMPS time ratio (2000 disks): %.2f\n", ours / peer);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
