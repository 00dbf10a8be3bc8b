// The step of a mixed soft-rigid packing (issue 8): 200 grains of d = 4 cm,
// 30% EFG rubber discs, deposited once for 0.3 s simulated from the grid into
// /tmp/softgrain_bench_mixed_200 (a few minutes; falling grains and the first
// layers in contact). From its final checkpoint the same steps run with the
// soft rings' query grids rebuilt every step (margin 0, the cost before the
// grids were kept) and with the default margin, twice each, alternating; the
// faster of each pair is reported. The runs are identical (state hash in the
// note); only the cost differs.
#include "bench_mixed.hpp"

#include "core/checkpoint.hpp"
#include "core/deposition.hpp"
#include "core/state_hash.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace sg::bench {
namespace {

const char* kDir = "/tmp/softgrain_bench_mixed_200";

DepositionConfig mixed_config() {
  DepositionConfig c = read_deposition_config(SOFTGRAIN_SOURCE_DIR "/data/examples/deposit_200_srm30.toml");
  c.max_time = 0.3;  // [s] the first layers settle; most grains still fall
  return c;
}

struct Timed {
  double seconds = 0;
  Profile profile;
  double builds_per_step = 0;
  std::uint64_t hash = 0;
};

Timed step_from_checkpoint(const DepositionConfig& c, double margin, int steps) {
  World w = build_deposition(c);
  std::vector<std::string> rejected;
  CheckpointStore(std::string(kDir) + "/checkpoints").restore_latest(w, rejected);
  w.set_soft_query_margin(margin);
  w.step();  // builds the grids and the candidate list
  w.profile() = {};
  const long long b0 = w.soft_query_builds();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) w.step();
  Timed t;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.profile = w.profile();
  t.builds_per_step = static_cast<double>(w.soft_query_builds() - b0) / steps;
  t.hash = state_hash(w);
  return t;
}

Row row_of(const char* name, Timed t, int steps, const std::string& what) {
  const double total = t.profile.total();
  char note[256];
  std::snprintf(note, sizeof note, "%s; %.3f grid builds/step; update_contours %.0f%%, narrow_phase %.0f%%, internal_forces %.0f%%; hash %016llx",
                what.c_str(), t.builds_per_step, 100 * t.profile[Stage::update_contours] / total,
                100 * t.profile[Stage::narrow_phase] / total, 100 * t.profile[Stage::internal_forces] / total,
                static_cast<unsigned long long>(t.hash));
  return {name, 200, steps, t.seconds, note};
}

}  // namespace

std::vector<Row> mixed_step_rows(int steps) {
  const DepositionConfig c = mixed_config();
  if (!std::filesystem::exists(std::string(kDir) + "/final.h5")) {
    std::printf("depositing the mixed 200-grain packing into %s (once)\n", kDir);
    run_deposition(c, {kDir, true, false});
  }
  const double kept_margin = WorldSettings{}.soft_query_margin;
  Timed every = step_from_checkpoint(c, 0.0, steps), kept = step_from_checkpoint(c, kept_margin, steps);
  const Timed every2 = step_from_checkpoint(c, 0.0, steps), kept2 = step_from_checkpoint(c, kept_margin, steps);
  if (every2.seconds < every.seconds) every = every2;
  if (kept2.seconds < kept.seconds) kept = kept2;
  return {row_of("mixed_step_200_srm30_rebuilt", every, steps, "soft query grids rebuilt every step"),
          row_of("mixed_step_200_srm30", kept, steps, "soft query grids kept within the margin")};
}

}  // namespace sg::bench
