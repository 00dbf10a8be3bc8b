#pragma once
// The baseline model of a diagnosis (docs/discrepancy.md) and the candidate
// mechanisms it may lack. Every candidate is a model option of the
// simulator (docs/model_options.md), switched on and given one free
// parameter with physical bounds; none is a correction curve.
#include "core/series_simulation.hpp"

#include <string>
#include <vector>

namespace sg::app {

// A calibrated parameter: dotted key of the deposition config and bounds.
struct FreeParam {
  std::string key;
  double lo = 0, hi = 1;
  bool log = false;  // searched in log space (hi / lo >= 10)
  double value(double u) const;   // u in [0, 1] -> value
  double unit(double v) const;    // value -> u
};

// The signature a mechanism leaves in the residuals of a model without it.
enum class Signature {
  wall_height,   // grows with the local compressibility x H/W (stress lost to the walls)
  offset,        // a uniform shift of e (packing looseness: a shape proxy)
  curvature,     // curvature in log10(sigma_v) within each series (contact nonlinearity)
  rate,          // grows with log(piston speed) x rubber fraction (viscous rubber)
  rubber_stress  // grows with rubber fraction x log10(sigma_v / sigma_first) (rubber deformation)
};

struct Mechanism {
  std::string name;      // e.g. "wall_friction"
  std::string cause;     // the sentence in the report
  Signature signature;
  FreeParam param;       // its parameter
  ParamSet fixed;        // what switches it on (e.g. contact.law = "hertz", rubber = "soft")
  bool needs_rubber = false;  // needs rubber grains in the dataset
};

// d_ref of the Hertz candidate [m]: its parameter is k_n, the secant
// stiffness at this depth (f_n = k_n L d sqrt(d / d_ref)).
constexpr double kHertzDepth = 1e-3;

// The five mechanisms of docs/model_options.md. A mechanism whose parameter
// is also a free parameter of the baseline (Hertz: contact.kn) takes that
// parameter's place in the extension instead of adding one.
std::vector<Mechanism> candidate_mechanisms();

struct DiagnoseModel {
  std::string source;
  ModelSpec spec;
  std::vector<FreeParam> free;            // calibrated in the baseline
  std::vector<std::string> calibration;   // series names; the others are held out
  std::vector<std::string> candidates;    // names of candidate_mechanisms() to consider
  int samples = 1;                        // packings (seeds 1..samples) per series, the same in every evaluation
  int max_evaluations = 40;               // per calibration
  int test_top = 2;                       // candidates tested by extension, best-ranked first
  int jobs = 0;                           // simulations at once; 0: one per core
  double min_gain = 0.25;                 // held-out RMSE reduction an extension must reach
  double min_delta_bic = 6;               // and its BIC drop on the calibration (strong evidence)
  bool replicate = true;                  // and min_gain again on a second set of packings (Replica)
  bool anchored = true;                   // compare e - e(first measured stress): the change of void ratio, not
                                          //   its level (specimen-to-specimen e0 scatter of small samples)
};

// InputError (file:line: key) for every mistake.
DiagnoseModel read_diagnose_model(const std::string& path);

}  // namespace sg::app
