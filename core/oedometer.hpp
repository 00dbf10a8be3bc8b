#pragma once
// Oedometer compaction of a deposited packing (seed 001 section 4): a piston
// lid comes down at constant velocity on the grains of a deposition run, the
// side walls stay fixed (zero lateral strain, wall friction from the
// packing's config), and the run records piston stress, side-wall stress,
// K0, void ratio, coordination and penetration until a target relative
// density, stress or strain.
#include "core/deposition.hpp"
#include "core/servo_accuracy.hpp"

#include <limits>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sg {

struct OedometerConfig {
  std::string source = "<built-in>";
  // [piston]
  double velocity = 0.05;          // [m/s] piston speed (seed 001: 5 cm/s)
  double gap = 0.002;              // [m] start clearance above the highest contour node
  // [stop]: the first that holds ends the run
  double e_min = 0, e_max = 0;     // [-] void ratios of the densest/loosest packings (a sweep);
                                   //     both 0: no relative-density criterion
  double relative_density = 0.8;   // [-] stop when (e_max - e) / (e_max - e_min) >= this
  std::string measure = "hull";    // e of the relative density: "hull" (seed 001) or "window",
                                   // the measure e_min/e_max were taken with
  double max_stress = 0;           // [Pa] stop when sigma_v >= this (0: off)
  double max_strain = 0.25;        // [-] stop when the piston travel / initial height >= this
  double max_time = 20;            // [s] simulated-time limit
  // [record]
  double output_interval = 0.002;  // [s] between timeseries rows
  double checkpoint_interval = 0.25;  // [s] simulated, between checkpoints (RUN_DIR/checkpoints,
                                      //     `--resume`); 0: at the end and on a stop only
  // Pore-network permeability (docs/permeability.md) of the first row's and
  // the last row's state, at this resolution [px per d50]; 0: off.
  double permeability_px_per_d50 = 50;
  double permeability_grain_scale = 0.8;  // [-] grains shrunk for the flow (2D sections close at contacts)
  // false: rows other than the first and the last leave the structure columns
  // (hull and window e, Z and the micromechanics) NaN, the relative density
  // too unless a stop needs it. Not a TOML key: a diagnosis sets it, as it
  // reads only e, sigma_v and sigma_h (the Hertz test's 64-disc simulations
  // took 36% less wall time without them).
  bool structure_rows = true;
  // [index]: the compaction-index fit range of sigma_v [Pa]; 0: from 1/100 of the final
  // stress to the final stress (two decades ending at the end of the run)
  double index_stress_min = 0, index_stress_max = 0;
  // [safety]
  double max_depth_fraction = 0.05;  // [-] stop (exit 3) if a penetration exceeds this * d
  // [hold]: creep. Once sigma_v reaches `stress` the piston goes into stress control
  // (core/servo.hpp, speed cap = piston.velocity) and holds it for `duration`, then
  // loading resumes; the stop criteria other than max_time wait for the end of the hold.
  double hold_stress = 0;          // [Pa] 0: no hold
  double hold_duration = 1;        // [s]
  double hold_relaxation = 0.5;    // [-] alpha of the servo gain law, (0, 2)
  double hold_integral_ratio = 0;  // [-] N of the servo's integral part (servo.hpp); 0: proportional
                                   //     only (a creeping sample needs little speed: the lag is small)
  double hold_window = 0;          // [s] window of the servo's accuracy (servo_accuracy.hpp); 0: the
                                   //     inertial time d sqrt(rho / hold.stress)
  // [cycle]: once sigma_v reaches unload_at the piston reverses (same speed) until
  // sigma_v <= unload_to, then reloads; past unload_at again it is virgin loading.
  double unload_at = 0;            // [Pa] 0: no cycle
  double unload_to = 0;            // [Pa] < unload_at
};

// Branch of the loading path (timeseries.csv: branch_id, branch).
enum class OedometerBranch { load = 0, hold = 1, unload = 2, reload = 3 };
const char* branch_name(OedometerBranch b);

OedometerConfig read_oedometer_config(const std::string& path);  // InputError
class ConfigFile;
OedometerConfig read_oedometer_config(ConfigFile& file);        // records its keys in file
std::string to_toml(const OedometerConfig& c);

// One row of the record [SI units].
struct OedometerRecord {
  double time = 0, piston_y = 0, height = 0, strain = 0;  // [s], [m], [m], [-]
  double sigma_v = 0, sigma_h = 0, k0 = 0;                 // [Pa], [Pa], [-]
  double void_ratio = 0, relative_density = 0;             // [-] (box method), [-] (NaN without e_min/e_max)
  double void_ratio_hull = 0, void_ratio_window = 0;      // [-] the deposition's measures (measurements.hpp)
  double z = 0, max_depth = 0, inertial = 0;               // [-], [m], [-]
  // [m^2] pore-network permeability along x and y (the first and the last row; NaN elsewhere)
  double k_x = std::numeric_limits<double>::quiet_NaN(), k_y = std::numeric_limits<double>::quiet_NaN();
  OedometerBranch branch = OedometerBranch::load;
};

struct CompactionIndex {
  double stress_min = 0, stress_max = 0;  // [Pa] fit range used
  int points = 0;                         // records in the range
  double slope_log = 0;                   // [-] -de / dlog10(sigma_v) (compaction index, > 0)
  double slope_linear = 0;                // [1/Pa] -de / dsigma_v
};

// The hold (creep) stage, from every step of it: the servo's accuracy as the
// time average of sigma_v / target - 1 and the largest |sigma_v / target - 1|,
// and on the windowed stress (servo_accuracy.hpp: the criterion of the hold).
struct HoldResult {
  bool done = false;
  double start = 0, end = 0;              // [s]
  double mean_error = 0, max_error = 0;   // [-]
  ServoAccuracy accuracy;                 // windowed error, steps outside 1%, longest excursion (state)
  double e_start = 0, e_end = 0;          // [-] box void ratio at the start and end
  double creep_strain = 0;                // [-] piston travel in the hold / initial height
};

// Constrained modulus of one branch: least-squares slope of sigma_v against
// the strain over its records with lo <= sigma_v <= hi [Pa]; 0 with < 3 records.
struct BranchModulus {
  int points = 0;
  double modulus = 0;  // [Pa] d sigma_v / d strain
};
BranchModulus branch_modulus(const std::vector<OedometerRecord>& r, OedometerBranch b, double lo, double hi);

struct OedometerResult {
  std::vector<OedometerRecord> records;
  HoldResult hold;
  BranchModulus virgin, unload, reload;  // over [unload_to, unload_at] when a cycle ran
  CompactionIndex index;
  std::string stop_reason;
  double max_inertial = 0;     // [-] largest inertial number once sigma_v >= 1% of the final
  double max_depth_run = 0;    // [m]
  double energy_residual = 0;  // [-] |residual| / (work done by the piston)
  double wall_seconds = 0;
  std::int64_t steps = 0;
};

// Least-squares slopes of e against log10(sigma_v) and sigma_v over the
// records with sigma_min <= sigma_v <= sigma_max.
CompactionIndex compaction_index(const std::vector<OedometerRecord>& r, double sigma_min, double sigma_max);

// The fit range [Pa] of the config's [index] for a run that ended at
// final_sigma: stress_max 0 is the final stress; both 0 are [final / 100, final].
std::pair<double, double> index_range(const OedometerConfig& c, double final_sigma);

// The packing: RUN_DIR/config.toml (the deposition's effective config,
// rebuilt into a World with the same bodies) and RUN_DIR/final.h5 (their
// state). InputError if either is missing or they do not match.
// `adjust` may change the packing's config before the World is built (the
// biaxial test turns gravity off and sets the friction under test).
World load_packing(const std::string& run_dir, DepositionConfig& packing,
                   const std::function<void(DepositionConfig&)>& adjust = nullptr);
// Highest contour node [m] and summed grain area (soft grains: current) [m^2].
double top_of_grains(const World& w);
double solid_area(const World& w);

// Runs and writes OUT (config.toml, timeseries.csv, summary.json,
// snapshots/t1.h5 and t2.h5, checkpoints/, and packing/: the packing's
// config.toml and final.h5, so that the run directory alone can be resumed).
// Throws InputError, SimulationError (blow-up) or RunInterrupted (a stop
// signal or o.stop_after_steps: a checkpoint was written).
OedometerResult run_oedometer(const OedometerConfig& c, const std::string& packing_dir, const RunOptions& o);
// Continues o.out_dir exactly from its newest good checkpoint (its
// config.toml; only stop.max_time may have been raised).
OedometerResult resume_oedometer(const RunOptions& o);

}  // namespace sg
