#pragma once
// A sweep (seed 001 sections 3-4): one deposition config, a full-factorial
// grid of overrides of its keys, a list of seeds, and optionally an
// oedometer on some of the packings. Reading it checks every generated run
// config up front, so a typo in the grid stops before anything runs.
#include "core/deposition.hpp"
#include "core/oedometer.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sg {

struct SweepAxis {
  std::string key;                  // dotted key of the deposition config, e.g. "contact.mu"
  std::vector<std::string> labels;  // the values as written (for names and CSV)
  std::vector<double> numbers;      // the values as numbers (NaN for a non-number)
  toml::array values;               // the values themselves
  long line = 0;                    // line of the axis in the sweep file
};

struct SweepConfig {
  std::string source = "<built-in>";
  std::string base;                      // deposition config (resolved); empty: built-in default
  std::vector<std::int64_t> seeds{1, 2, 3};
  int grains = 0;                        // scale option: grain count; box scaled by sqrt(N / N_base); 0: as base
  int jobs = 0;                          // runs at once; 0: one per core
  int threads = 1;                       // OpenMP threads per run
  std::vector<SweepAxis> grid;
  std::string limits_over;               // e_min/e_max over this axis per combination of the others
  std::string limits_measure = "hull";   // their void ratio: "hull" (seed 001) or "window" (small samples)
  bool oedometer = false;                // [oedometer] present
  OedometerConfig oedo;                  // its config (file or built-in defaults)
  bool oedo_sets_limits = false;         // the oedometer config gives e_min/e_max itself
  std::vector<std::pair<int, double>> oedo_at;  // (axis, value): oedometer only on these packings
};

SweepConfig read_sweep_config(const std::string& path);  // InputError

// One deposition of the grid.
struct SweepRun {
  std::string name;        // directory under OUT/runs/
  int point = 0;           // grid point (index into the factorial grid)
  std::vector<int> index;  // value index per axis
  std::int64_t seed = 1;
  DepositionConfig config; // base + overrides + seed + scale
};

// Every run of the grid, points in row-major order of the axes, seeds
// innermost. InputError at the axis line when the deposition rejects an
// override (unknown key, out of range).
std::vector<SweepRun> expand_sweep(const SweepConfig& s);

// Effective sweep config as TOML (written to OUT/sweep.toml).
std::string to_toml(const SweepConfig& s);

}  // namespace sg
