#pragma once
// One measured series simulated by a model (docs/discrepancy.md): the
// model's deposition config with parameter overrides, shaped to the
// series' protocol (box width, grain sizes, rubber fraction, a grain count
// that fills the sample height), deposited under gravity with a given seed
// and loaded in the oedometer at the series' piston speed up to its largest
// stress. The curve e(sigma_v) is then read at the measured stresses.
#include "core/dataset.hpp"
#include "core/deposition.hpp"
#include "core/oedometer.hpp"

#include <toml++/toml.h>

#include <string>
#include <utility>
#include <vector>

namespace sg {

// A model: a deposition config (everything but what the protocol sets) and
// how rubber grains are represented.
struct ModelSpec {
  std::string base_path;        // the deposition config (errors name it)
  toml::table base;             // its document
  std::string rubber = "disk";  // "disk": rigid discs (grains.disk_fraction); "soft": EFG (grains.soft_fraction)
};

// Values that override the base config (dotted keys), numbers and strings.
struct ParamSet {
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> strings;
  std::string rubber;  // non-empty: overrides ModelSpec::rubber (the deformable-rubber extension)
};

// The deposition config of one simulated sample of series s. InputError
// (naming the base config) when an override is rejected.
DepositionConfig series_deposition(const ModelSpec& m, const ParamSet& p, const Series& s, std::int64_t seed);
// The oedometer: the series' piston speed, up to 1.05 x its largest stress,
// with the model's penetration bound. A series with an unloading branch
// gets one cycle ([cycle]): the piston reverses at the largest loading
// stress, unloads to below the smallest unloading stress, then reloads. A
// series with hold rows gets a [hold] at their stress, a little longer than
// their last time.
OedometerConfig series_oedometer(const Series& s, const DepositionConfig& dep);
// Loads a deposited packing (RUN_DIR of a deposit) with the model `dep`
// instead of the one it was deposited with (same bodies; other contact
// parameters): dir/packing gets dep's config.toml and the packing's
// final.h5, the oedometer writes dir/oedometer. Common random packings for
// a calibration: every evaluation compresses the same grains.
void compress_packing(const DepositionConfig& dep, const OedometerConfig& oedo, const std::string& packing_dir,
                      const std::string& dir, int threads = 1);

// Points of one branch of a simulated curve, sigma_v increasing.
struct CurvePoints {
  std::vector<double> sigma_v, void_ratio, sigma_h;  // [Pa], [-], [Pa]
};

// The simulated curve. Loading: the records where sigma_v reaches a new
// maximum (the upper envelope, so dynamic stress drops do not fold it).
// unload: the unloading branch's records where sigma_v reaches a new
// minimum (its lower envelope), stored in increasing sigma_v; empty
// without a cycle. hold: every record of the hold (creep) stage, its time
// counted from the first of them (the records are 2e-4 of strain at the
// piston speed apart); empty without a hold.
struct HoldPoints {
  std::vector<double> time, void_ratio, sigma_h;  // [s], [-], [Pa]
};
struct SimCurve : CurvePoints {
  CurvePoints unload;
  HoldPoints hold;
};
SimCurve read_curve(const std::string& oedometer_dir);  // InputError if unreadable
// Of the loading: interpolated in log10(sigma_v); the first value below the
// first record, NaN above the largest simulated stress.
double curve_at(const SimCurve& c, const std::vector<double>& values, double sigma_v);
// Of the unloading branch (values: of c.unload): interpolated in
// log10(sigma_v); the first unloading value above the branch's start, NaN
// below the smallest stress it reached (or without a branch).
double unload_at(const SimCurve& c, const std::vector<double>& values, double sigma_v);
// Of the hold (values: of c.hold) at time t [s] since it began: linear in
// t; NaN past the hold's last record (or without a hold).
double hold_at(const SimCurve& c, const std::vector<double>& values, double t);

}  // namespace sg
