#pragma once
// Two e-sigma_v curves side by side: issue 4's quasi-static check (halving
// the piston speed changes the curve by less than 2% in e where the inertial
// number is below 1e-3). Used by the oedometer tests and by the full-scale
// benchmark row `softgrain_bench --only fullscale_quasistatic`.
#include "core/oedometer.hpp"

#include <string>
#include <vector>

namespace sg {

// The box void ratio of the loading branch where its sigma_v, smoothed by a
// moving average over +-half records, first reaches sigma [Pa]; linear
// between the two records around the crossing. NaN if it never does.
// Why smoothed: sigma_v dips by tens of percent for a record when contacts
// break, so a raw first crossing would jump between neighbouring records.
double void_ratio_at(const std::vector<OedometerRecord>& r, double sigma, int half);

struct CurveDifference {
  double lo = 0, hi = 0;  // [Pa] compared range
  int compared = 0;       // stresses where both curves have a value
  double worst = 0;       // [-] largest |e_a - e_b| / e_b
  double at = 0;          // [Pa] where it is
};

// The curves compared at sigma = lo, 1.02 lo, 1.02^2 lo, ... <= hi.
CurveDifference compare_curves(const std::vector<OedometerRecord>& a, const std::vector<OedometerRecord>& b,
                               double lo, double hi, int half);

// The stress [Pa] above which the inertial number I = (v / H) d sqrt(rho /
// sigma_v) of a piston at speed v [m/s] on a sample of height H [m] (take the
// smallest, the end's: I is then an upper bound), grains of diameter d [m]
// and density rho [kg/m^3] is below `limit`: rho (v d / (H limit))^2.
double quasi_static_stress(double speed, double height, double diameter, double density, double limit);

// The records of an oedometer run's timeseries.csv (the columns it needs, by
// name: time_s, height_m, sigma_v_Pa, sigma_h_Pa, void_ratio, max_depth_m,
// inertial_number, branch_id; the rest of a record stays 0). InputError
// (file, line, column) if a column is missing or a cell is not a number.
std::vector<OedometerRecord> read_oedometer_series(const std::string& path);

}  // namespace sg
