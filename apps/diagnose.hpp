#pragma once
// `softgrain diagnose` (docs/discrepancy.md): calibrate a baseline model on
// the calibration series, show its misfit on every series, rank the
// candidate mechanisms by how well their residual signature explains that
// misfit, extend the model with the top candidates and recalibrate, and
// name the cause by held-out error and an information criterion, or say
// that no extension is significantly better.
#include "apps/diagnose_model.hpp"
#include "core/dataset.hpp"

#include <map>
#include <string>
#include <vector>

namespace sg::app {

// One model evaluated on some series: e (and K0 = sigma_h / sigma_v where
// the series has sigma_h) predicted at each loading observation (mean over
// the packings that reached its stress).
struct Evaluation {
  std::vector<double> values;                           // parameter values (free, then the mechanism's)
  std::map<std::string, std::vector<double>> predicted; // per series, per loading row; NaN: not reached
  std::map<std::string, std::vector<double>> k0;        // per series with sigma_h, per loading row; NaN: not reached
  std::map<std::string, std::vector<double>> unload;    // per series with an unloading branch, per unloading row
  std::map<std::string, std::vector<double>> unload_k0; // the same, of K0, where the series has sigma_h
  std::map<std::string, std::vector<double>> hold;      // per series with hold rows, e per hold row (K0 is not compared there)
  std::map<std::string, SimCurve> curve;                // per series, the first packing's curve (plots)
  int failed = 0;                                       // simulations that stopped with an error
  bool anchored = false;                                // curves shifted through the first measured point (row 0 is not a residual)
};

struct Fit {
  std::string label;                 // "baseline" or the mechanism name
  std::vector<FreeParam> params;
  ParamSet fixed;
  std::vector<double> values;        // calibrated
  Evaluation all;                    // at the calibrated values, every series
  double sse_cal = 0, rmse_cal = 0, rmse_held = 0, bic = 0;   // of e (the BIC: of every observable)
  int n_cal = 0, n_held = 0, evaluations = 0;
  // Of K0, on the series with sigma_h (n = 0: none).
  double sse_cal_k0 = 0, rmse_cal_k0 = 0, rmse_held_k0 = 0;
  int n_cal_k0 = 0, n_held_k0 = 0;
  // Of e on the unloading rows alone (they are also in the sums above).
  double rmse_cal_unload = 0, rmse_held_unload = 0;
  int n_cal_unload = 0, n_held_unload = 0;
  // Of e on the hold (creep) rows alone (also in the sums above).
  double rmse_cal_hold = 0, rmse_held_hold = 0;
  int n_cal_hold = 0, n_held_hold = 0;
};

// The held-out errors of a calibrated model on a second set of packings
// (seeds samples + 1 .. 2 x samples; the fits use 1 .. samples).
struct Replica {
  bool run = false;
  double rmse_held = 0, rmse_held_k0 = 0;  // of e, and of K0 (0: no K0 held out)
  int failed = 0;                          // simulations that stopped with an error
};

struct CandidateScore {
  std::string name, cause, note;     // note: why it was not tested, or empty
  double score = 0;                  // share of the baseline's residual sum of squares its signature explains
  bool tested = false;
  Fit fit;
  double gain = 0;                   // held-out error reduction, 1 - error_ext / error_base (held_out_gain)
  double delta_bic = 0;              // BIC(extension) - BIC(baseline) on the calibration series
  // The held-out comparison repeated on the second set of packings, where
  // the extension passes the gain and BIC gates ([diagnose] replicate): a
  // gain that comes from the roughness of the DEM objective (a small
  // parameter change setting off other rearrangements of the same
  // packings) does not replicate; a mechanism's does.
  Replica replica;
  double gain_replicated = 0;        // held_out_gain on the replicas (replica.run)
};

struct Diagnosis {
  std::string dataset, model;
  bool synthetic = false;
  std::vector<std::string> calibration, held_out;
  Fit baseline;
  Replica baseline_replica;                // run where some candidate's is
  std::vector<CandidateScore> candidates;  // ranked by score
  std::string named;                       // mechanism named as the cause; empty: no discrepancy found
  std::string verdict;                     // one sentence
  std::vector<std::string> warnings;       // about the inputs; on stderr and in the report
  int simulations = 0;
  double wall_seconds = 0;
};

// Everything that can be wrong with the inputs, before anything runs:
// the split, the protocols, and every series' config with the baseline's
// free parameters set (InputError).
void check_diagnosis_inputs(const Dataset& data, const DiagnoseModel& model);

// What is valid but likely not meant (a deformable_rubber candidate whose
// rubber takes the default EFG numerics): printed on stderr as
// "warning: ..." lines, and returned for the report.
std::vector<std::string> input_warnings(const DiagnoseModel& model);

Diagnosis run_diagnosis(const Dataset& data, const DiagnoseModel& model, const std::string& out_dir, bool quiet);

// report.md, report.json, curves.csv (measured and predicted per row), fit.png, residuals.png (and
// fit_k0.png where the data have sigma_h) in out_dir.
void write_diagnosis_report(const Diagnosis& d, const Dataset& data, const std::string& out_dir);

// Residuals (model - measured) of one branch's rows of a series, of e or
// (k0) of K0 = sigma_h / sigma_v; NaN where the model did not reach the
// row. Of K0: empty where the series has no sigma_h, and on hold rows.
std::vector<double> branch_residuals(const Evaluation& e, const Series& s, Branch b, bool k0);
// Those of the loading rows.
std::vector<double> residuals(const Evaluation& e, const Series& s);
std::vector<double> k0_residuals(const Evaluation& e, const Series& s);

// The held-out error of an extension against its baseline: the RMS of the
// held-out residuals of e and K0, each in units of its noise scale, the
// smaller of the two fits' calibration RMSEs of that observable. With e
// alone it is the ratio of the held-out RMSEs of e.
double held_out_gain(const Fit& base, const Fit& ext);
// The same with the held-out errors of the two fits' replicas.
double replicated_gain(const Fit& base, const Replica& rb, const Fit& ext, const Replica& rx);
// The rows of one branch, and an evaluation's predictions on them, of e or
// (k0) of K0 (none on hold rows: an empty map).
std::vector<const Observation*> branch_rows(const Series& s, Branch b);
std::vector<const Observation*> loading_rows(const Series& s);
const std::map<std::string, std::vector<double>>& predictions(const Evaluation& e, Branch b, bool k0);
// The branches a report lists, in order.
constexpr Branch kBranches[] = {Branch::load, Branch::unload, Branch::hold};

}  // namespace sg::app
