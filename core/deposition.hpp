#pragma once
// Gravity deposition (seed 001 section 3): N grains on a uniform grid with
// random orientations settle in a rectangular box until a stated equilibrium
// criterion holds. The same builder serves the command line, tests and
// benchmarks.
#include "contact/contact_params.hpp"
#include "core/config.hpp"
#include "core/measurements.hpp"
#include "core/run_output.hpp"
#include "core/world.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sg {

struct DepositionConfig {
  std::string source = "<built-in>";  // config file the values came from
  // [run]
  std::uint64_t seed = 1;
  double max_time = 6.0;            // [s] simulated-time limit
  double output_interval = 0.01;    // [s] between timeseries rows
  double snapshot_interval = 0.0;   // [s] between snapshots; 0: first and last only
  double check_interval = 0.02;     // [s] between equilibrium checks
  double checkpoint_interval = 0.25; // [s] simulated, between checkpoints; 0: at the end (and on a stop) only
  bool vtk = false;                 // also write RUN_DIR/vtk/ (ParaView) beside every snapshot
  // [box]
  double box_width = 0.8;           // [m]
  double box_height = 1.6;          // [m] side wall height
  // [grains]
  int count = 300;
  std::vector<std::string> shapes;  // shape files (resolved); empty: data/shapes/angular_1..4
  double diameter = 0.04;           // [m] equivalent diameter every outline is scaled to
  double disk_fraction = 0.0;       // [-] rigid disks by number (same diameter)
  double disk_size_ratio = 1.0;     // [-] >= 1: disk diameters in 8 classes evenly spaced on
                                    //     [2d/(1+r), 2rd/(1+r)] (mean d, largest/smallest = r),
                                    //     one class per disk at random, placed at random across
                                    //     its grid cell; 1: all of diameter d on the cell centres
  double spacing = 1.05;            // [-] grid pitch / circumscribed diameter
  double density = 2650;            // [kg/m^3]
  double soft_fraction = 0.0;       // [-] soft EFG discs by number (same diameter)
  std::string rigid_shape = "polygon"; // the other grains: "polygon" (shapes) or "disk" (rigid discs,
                                    //   the all-disc DEM of seed 000)
  double diameter_spread = 0.0;     // [-] s in [0, 0.5): diameters in size_classes equal-width classes
                                    //   over d (1 - s) .. d (1 + s), drawn uniformly by number
  // [grains.soft]: the rubber of seed 001
  mf::SoftMaterial soft{5e6, 0.495, 1150, {0.0, 0.1}};  // E [Pa], nu [-], density [kg/m^3],
                                    // Maxwell branch g1 [-] (0: off), tau [s]
  double soft_node_spacing = 0.004; // [m] EFG node spacing h
  double soft_damping = 0.0;        // [1/s] mass-proportional damping of the deformation
  double mass_scaling = 1.0;        // [-] >= 1, soft-node inertia factor (quasi-static runs)
  std::string mass_scaling_kind = "uniform";  // "uniform": every node's inertia; "selective":
                                    //   the deformation modes only (rigid motion keeps the true mass)
  // [contact] grain-grain and [contact.wall] grain-wall
  ContactParams grain{1e9, 1e9, 0.5, 0.7};
  ContactParams wall{1e9, 1e9, 0.01, 0.7};
  // [contact.disk]: every pair with a rigid disk except disk-wall (rubber as
  // rigid discs with a soft contact, seed 000); empty: the grain values.
  std::optional<ContactParams> disk;
  // Model options (docs/model_options.md). Rolling resistance acts on every
  // pair of a rigid disk with a rigid partner (disk, polygon, wall).
  double rolling_mu = 0;            // [-] in [0, 1]; 0: off
  double rolling_damping = 0;       // [-] rolling dashpot / critical, < 1
  std::string contact_law = "linear";  // "linear" | "hertz" (analytic disk contacts)
  double hertz_depth = 1e-3;        // [m] depth where the Hertz secant stiffness is k_n
  double node_spacing = 0.0025;     // [m]
  double disk_contact_length = 0;   // [m]; 0: node spacing
  // [gravity], [time]
  double gravity = 9.81;            // [m/s^2]
  double dt_safety = 0.8;           // [-]
  double dt = 0;                    // [s]; 0: from the stable bound
  // [equilibrium]: both hold at one check, after min_time
  double kinetic_ratio = 1e-6;      // [-] mean KE per grain / (mean m g d)
  double unbalanced_ratio = 0.01;   // [-] mean |F_net| / mean |m g|
  double min_time = 0.2;            // [s]
  // [safety]
  double max_depth_fraction = 0.05; // [-] stop if a penetration exceeds this * d
  double energy_gain = 0.5;         // [-] stop if the energy balance gains this x the energy put in
};

DepositionConfig read_deposition_config(const std::string& path);  // InputError
DepositionConfig read_deposition_config(ConfigFile& file);          // relative paths from file.path(); records its keys in file
std::string to_toml(const DepositionConfig& c);                    // effective config
std::vector<std::string> default_shape_files();

// Mean equivalent-disc area of a grain [m^2] over the size classes
// (diameter_spread, disk_size_ratio) by number: the grain count a sample
// of given solid area needs.
double mean_grain_area(const DepositionConfig& c);

// Builds the box and grains; InputError for a box that is too small or
// grains that overlap at the start (key names the config entry to change).
World build_deposition(const DepositionConfig& c);

struct DepositionResult {
  bool equilibrium = false;
  double time = 0;            // [s] simulated
  std::int64_t steps = 0;
  double wall_seconds = 0;    // [s]
  double kinetic_ratio = 0, unbalanced_ratio = 0;
  VoidRatio void_ratio;
  Coordination coordination;
  double max_depth = 0;       // [m] at the end
  double max_depth_run = 0;   // [m] largest during the run
  double energy_residual = 0; // [-] |residual| / gravitational energy released
  std::uint64_t hash = 0;
  int outside = 0;            // grains outside the box at the end
  // Linear stability ratio of the step (core/step_stability.hpp): at the end,
  // and the largest at a timeseries row, with its time [s].
  double stability_ratio = 0, max_stability_ratio = 0, max_stability_time = 0;
};

struct RunOptions {
  std::string out_dir;
  bool force = false;
  bool progress = true;  // a progress line on stderr when it is a terminal
  bool resume = false;   // continue out_dir from its newest good checkpoint (the config is its config.toml)
  std::int64_t stop_after_steps = 0;  // > 0: stop as on SIGTERM once this step is done (tests)
};

// Runs and writes the run directory (config.toml, timeseries.csv,
// summary.json, snapshots/, checkpoints/). Throws InputError,
// SimulationError (blow-up, with its diagnosis) or RunInterrupted (a stop
// signal: a checkpoint was written). With o.resume, c is not used.
DepositionResult run_deposition(const DepositionConfig& c, const RunOptions& o);
// Continues the run in o.out_dir exactly as if it had not stopped.
DepositionResult resume_deposition(const RunOptions& o);

// Seconds per stage of the step, for summary.json.
Json profile_json(const Profile& p);

// A run that went wrong (blow-up): what happened, where, what to change.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sg
