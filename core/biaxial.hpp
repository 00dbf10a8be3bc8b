#pragma once
// Biaxial (plane-strain) compression of a deposited packing, the protocol of
// seed 004: four walls (the deposition's base and sides, a top platen
// added), isotropic consolidation to a confining stress with every wall in
// stress control (core/servo.hpp), then axial compression at a constant
// nominal strain rate (top and base close at rate x H0 / 2 each) while the
// side walls hold the confining stress. Records stresses, strains, the
// mobilised friction angle and the contact types; summary.json has the
// steady-state and peak friction angles. docs/biaxial.md.
#include "core/deposition.hpp"
#include "core/servo_accuracy.hpp"

#include <string>
#include <vector>

namespace sg {

struct BiaxialConfig {
  std::string source = "<built-in>";
  // [consolidation]
  double confining = 100e3;        // [Pa] isotropic stress, then the lateral stress (seed 004: 100 kPa)
  double gap = 0.002;              // [m] top platen start clearance above the highest contour node
  double gravity = 0;              // [m/s^2] during the test (seed 004: none)
  double tolerance = 0.01;         // [-] consolidated: |sigma - confining| / confining below this on
  double settle_time = 0.05;       // [s]     every wall, at every step, for this long
  double consolidation_time = 5;   // [s] simulated-time limit of the consolidation (error past it)
  // [shear]
  double strain_rate = 0.02;       // [1/s] nominal axial strain rate (platen closing speed / H0)
  double max_strain = 0.2;         // [-] stop at this axial strain
  double steady_from = 0.1;        // [-] steady state: mean over axial strain in [steady_from, max_strain]
  // [servo]
  double relaxation = 0.5;         // [-] alpha of the gain law (servo.hpp), (0, 2)
  double max_speed = 0.01;         // [m/s] servo speed cap (consolidation and side walls in shear)
  double integral_ratio = 10;      // [-] N of the servo's integral part (servo.hpp); 0: proportional only
  double window = 0;               // [s] window of the side walls' accuracy in the shear
                                   //     (servo_accuracy.hpp); 0: the inertial time d sqrt(rho / confining)
  // [contact]: overrides of the packing's (negative: keep the packing's)
  double friction = -1;            // [-] grain-grain Coulomb coefficient
  double wall_friction = -1;       // [-] grain-wall Coulomb coefficient
  // [record]
  double output_interval = 0.005;  // [s] between timeseries rows
  // [safety]
  double max_depth_fraction = 0.05;  // [-] stop (exit 3) if a penetration exceeds this * d
};

BiaxialConfig read_biaxial_config(const std::string& path);  // InputError
class ConfigFile;
BiaxialConfig read_biaxial_config(ConfigFile& file);        // records its keys in file
std::string to_toml(const BiaxialConfig& c);

// One row of the record [SI units]; stresses compression-positive.
struct BiaxialRecord {
  int stage = 0;                                  // 0 consolidation, 1 shear
  double time = 0;                                // [s]
  double axial_strain = 0, volumetric_strain = 0; // [-] 1 - H/H0, 1 - W H / (W0 H0) (0 in consolidation)
  double width = 0, height = 0;                   // [m] between the walls
  double sigma_top = 0, sigma_base = 0, sigma_left = 0, sigma_right = 0;  // [Pa] wall force / length
  double sigma_1 = 0, sigma_3 = 0;                // [Pa] axial (top, base mean), lateral (sides mean)
  double p = 0, q = 0;                            // [Pa] (s1 + s3) / 2, (s1 - s3) / 2
  double sin_phi = 0;                             // [-] q / p = (s1 - s3) / (s1 + s3)
  double void_ratio = 0;                          // [-] (W H - A_solids) / A_solids
  double z = 0, inertial = 0, max_depth = 0;      // [-], [-], [m]
  int contacts = 0, nc_rr = 0, nc_rs = 0, nc_ss = 0, single = 0, multiple = 0;  // grain-grain
};

struct BiaxialResult {
  std::vector<BiaxialRecord> records;
  std::string stop_reason;
  double consolidation_end = 0;     // [s] time the consolidation criterion held
  double h0 = 0, w0 = 0, e0 = 0;    // [m], [m], [-] at the start of the shear
  // Shear: steady state over axial strain in [steady_from, max_strain], peak over the shear.
  int steady_points = 0;
  double sin_phi_steady = 0, sin_phi_steady_std = 0, phi_steady = 0;  // [-], [-], [rad]
  double phi_peak = 0, peak_strain = 0;                              // [rad], [-]
  double volumetric_strain_end = 0;                                  // [-]
  // Lateral servo during the shear, every step: mean of sigma_3 / confining - 1
  // and the largest |sigma_side / confining - 1| of either side wall.
  double lateral_mean_error = 0, lateral_max_error = 0;
  ServoAccuracy left_accuracy, right_accuracy;  // each side wall, windowed (servo_accuracy.hpp)
  double capped_fraction = 0;       // [-] share of shear steps with a side wall at the speed cap
  double max_inertial = 0;          // [-] largest during the shear
  double max_depth_run = 0;         // [m]
  double wall_seconds = 0;
  std::int64_t steps = 0;
};

// Mean of sin(phi) over the shear records with axial strain in [from, to]
// (count, mean, sample std); phi = asin(mean).
void steady_state(BiaxialResult& r, double from, double to);

// Runs and writes OUT (config.toml, timeseries.csv, summary.json,
// snapshots/t1.h5, consolidated.h5, t2.h5). Throws InputError or SimulationError.
BiaxialResult run_biaxial(const BiaxialConfig& c, const std::string& packing_dir, const RunOptions& o);

}  // namespace sg
