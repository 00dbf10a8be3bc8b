// Issue 7: the diagnosis finds a hidden mechanism. Each test makes a
// synthetic dataset with the mechanism switched on at a seeded random
// magnitude within its bounds (tests/support/synthetic_dataset.hpp: own
// packings, Gaussian noise on e), writes only the manifest and CSVs, and
// runs `softgrain diagnose` on them with a baseline that lacks the
// mechanism. Pass: the named cause is the hidden one, the held-out RMSE
// falls by >= 50%, and the recovered parameter is within 30% of the hidden
// value. The null test (noise only) must report no discrepancy. A cause is
// named only if its gain also reaches diagnose's min_gain (25%) on a second
// set of packings (the replication guard, session 25); measured there at
// the tests' seeds: wall friction 36.8%, rolling resistance 58.2%, Hertz
// 61.2%, rubber viscosity 76.6%, deformable rubber 96.9%.
#include "support/cli.hpp"
#include "support/synthetic_dataset.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

namespace sg::test {
namespace {

// A hidden magnitude drawn log-uniformly in [lo, hi] (the first draw of
// std::mt19937_64(seed)).
double log_uniform(double lo, double hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return lo * std::pow(hi / lo, std::uniform_real_distribution<double>(0, 1)(rng));
}

// All-disc samples with soft contacts, k_n [Pa/m] (fast, and compressible
// enough that the mechanisms move e by more than the noise): d = 2 cm, 30%
// size spread.
std::string disc_model(double wall_mu, double kn = 2e7, double mu = 0.1) {
  std::ostringstream o;
  o << "[run]\nmax_time = 3.0\n[grains]\nrigid_shape = \"disk\"\n"
       "[contact]\nkn = " << kn << "\nkt = " << kn << "\nmu = " << mu << "\ndisk_contact_length = 0.01\n"
       "[contact.wall]\nmu = " << wall_mu << "\n[safety]\nmax_depth_fraction = 0.3\n";
  return o.str();
}

SeriesProtocol oedometer(double width, double height, double speed) {
  SeriesProtocol p;
  p.width = width, p.height = height, p.piston_speed = speed;
  p.diameter = p.soft_diameter = 0.02;
  p.diameter_spread = 0.3;
  return p;
}

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A number after "key": in report.json.
double json_number(const std::string& text, const std::string& after, const std::string& key) {
  const std::size_t at = text.find(after);
  const std::size_t k = text.find("\"" + key + "\":", at == std::string::npos ? 0 : at);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + k + key.size() + 3, nullptr);
}

std::string named_cause(const std::string& report) {
  std::smatch m;
  return std::regex_search(report, m, std::regex("\"named_cause\": \"([a-z_]*)\"")) ? m[1].str() : "?";
}

// Writes dir/base.toml (the baseline's deposition config) and dir/model.toml
// and runs `softgrain diagnose` on the manifest into dir/out.
CliResult run_diagnosis(const std::string& dir, const std::string& manifest, const std::string& base, const std::string& model) {
  std::ofstream(dir + "/base.toml") << base;
  std::ofstream(dir + "/model.toml") << model;
  const CliResult r = run_cli("diagnose " + manifest + " --model " + dir + "/model.toml -o " + dir + "/out --force");
  std::printf("%s\n", r.out.c_str());
  return r;
}

// The acceptance of a hidden-mechanism test: the named cause is the hidden
// one, its extension lowers the held-out RMSE by >= 50%, and the parameter
// `key` it recovers is within 30% of the hidden value.
void expect_found(const std::string& report, const std::string& mechanism, const std::string& key, double hidden) {
  const double got = json_number(report, "\"extended\"", key);
  const double gain = json_number(report, "\"" + mechanism + "\": {", "gain_held_out");
  const double replicated = json_number(report, "\"" + mechanism + "\": {", "gain_held_out_replicated");
  std::printf("[%s] hidden %s %.4g, recovered %.4g (%+.1f%%), held-out gain %.1f%% (%.1f%% on the second packings)\n",
              mechanism.c_str(), key.c_str(), hidden, got, 100 * (got / hidden - 1), 100 * gain, 100 * replicated);
  EXPECT_EQ(named_cause(report), mechanism);
  EXPECT_GE(gain, 0.5);
  EXPECT_NEAR(got / hidden, 1.0, 0.3);
}

// The loading of a three-aspect-ratio dataset: contact stiffness of the
// discs [Pa/m], measured stress range [Pa] and piston speed [m/s].
// Calibration on H/W = 0.5 and 3; with_hw20: a fourth series, H/W = 2,
// held out with H/W = 1.
struct Design {
  double kn, lo, hi, speed;
  bool with_hw20 = false;
  int evaluations = 20;
  double k0_noise = -1;                         // [-] noise on the measured K0; < 0: no sigma_h in the data
  const char* calibration = "\"hw05\", \"hw30\"";  // the others are held out
  double mu = 0.1;                              // [-] grain-grain friction
  double square = 0.16;                         // [m] side of the H/W 1 box
};
// The null and wall-friction tests' (session 15): stiff contacts,
// 10-100 kPa, K0 measured, calibration on H/W 0.5 and 2. (Sessions 9-14 ran
// the null test with soft contacts, k_n 2e7 over 1-10 kPa and e alone: no
// discrepancy, 332 simulations.)
constexpr Design kStiff{2e8, 10000, 100000, 0.03, true, 20, 0.02, "\"hw05\", \"hw20\""};

// The three-aspect-ratio disc dataset of the null and wall-friction tests;
// hidden: the mechanism (empty: none).
SyntheticSpec aspect_ratio_dataset(const ParamSet& hidden, std::uint64_t seed, const Design& g) {
  SyntheticSpec spec;
  spec.config_toml = disc_model(0.01, g.kn, g.mu);
  spec.hidden = hidden;
  spec.noise = 0.002;  // [-] on e
  spec.k0_noise = g.k0_noise;
  spec.seed = seed;
  spec.specimens = 4;  // the mean of 4 tests per series
  // H/W = 0.5, 1 and 3 (and 2) at 64-150 grains; the calibration split is
  // in diagnose() below.
  spec.series.push_back({"hw05", oedometer(0.32, 0.16, g.speed), log_stresses(g.lo, g.hi, 9)});
  spec.series.push_back({"hw10", oedometer(g.square, g.square, g.speed), log_stresses(g.lo, g.hi, 9)});
  spec.series.push_back({"hw30", oedometer(0.14, 0.42, g.speed), log_stresses(g.lo, g.hi, 9)});
  if (g.with_hw20) spec.series.push_back({"hw20", oedometer(0.14, 0.28, g.speed), log_stresses(g.lo, g.hi, 9)});
  return spec;
}

// kn is free over [kn / 4, 5 kn] of the design's.
CliResult diagnose(const std::string& dir, const std::string& manifest, const std::string& candidates, const Design& g) {
  std::ostringstream model;
  model << "[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kn\" = [" << g.kn / 4 << ", " << 5 * g.kn << "]\n"
        << "[calibration]\nseries = [" << g.calibration << "]\n"
        << "[diagnose]\ncandidates = [" << candidates << "]\n"
        << "samples = 4\nmax_evaluations = " << g.evaluations << "\n";
  return run_diagnosis(dir, manifest, disc_model(0.01, g.kn, g.mu), model.str());
}

// No hidden mechanism, the wall-friction test's design and noise. Measured
// at data seed 11, the test's seed until session 25 (session 17, data
// heights from the specimens' solids): baseline k_n
// 1.81e8 (truth 2e8), held-out RMSE of e 0.0122 (the H/W 1 boxes' mean
// residual is -0.012: four packings against four specimens) and of K0
// 0.084. The wall-friction extension (mu_w 0.039) gains 32.4% on the
// held-out boxes, over diagnose's default min_gain of 25%, but raises the
// BIC by 2.8 on the calibration series, so nothing is named: here the BIC
// is the guard. (Session 15, before the height fix: dBIC -17.8 and gain
// -5%, the held-out gain was the guard; the DEM objective is rough between
// neighbouring parameter values, so neither guard alone suffices.) 352
// simulations, 280 s on 2 cores shared with another diagnosis.
// Over data seeds the guards are not enough (session 24, scratch runs of
// this design with the data seed edited): seeds 17, 19 and 23, no
// discrepancy (gains 6.0%, -13.7%, 0.3%; dBIC -1.9, -5.7, +2.2); seed 13,
// wall friction NAMED on noise alone: gain
// 40.8% (held-out e RMSE 0.0139 -> 0.0071), dBIC -7.2, with mu_w 0.02
// against the baseline's 0.01 and k_n 2.08e8 against 2.24e8. So nearly the
// same model gives other curves: on the same packings a small parameter
// change sets off other rearrangements, and the held-out gain measures that
// roughness. Since session 25 diagnose replicates the held-out comparison
// on a second set of packings (seeds 5-8) for every extension that passes
// the gates: at seed 13 the gain falls to 6.1% there and nothing is named
// (docs/discrepancy.md, "Naming the cause"). So the test's data seed is 13
// since session 25 (11 before): of nine data seeds tried (11, 13, 17, 19,
// 23, 29, 31, 37, 41) it is the one where the extension passes the gain and
// BIC gates on noise, so this test fails without the replication guard.
// Seed 13 with the guard: 80 s alone on 2 cores.
TEST(Diagnose, NoHiddenEffectMeansNoDiscrepancy) {
  const std::string dir = (std::filesystem::temp_directory_path() / "sg_diag_null").string();
  const std::string manifest = write_synthetic_dataset(aspect_ratio_dataset({}, 13, kStiff), dir);
  const CliResult r = diagnose(dir, manifest, "\"wall_friction\"", kStiff);
  ASSERT_EQ(r.code, 0);
  const std::string report = read_text(dir + "/out/report.json");
  std::printf("[null] gain of the wall-friction extension %.1f%%\n", 100 * json_number(report, "\"wall_friction\": {", "gain_held_out"));
  EXPECT_EQ(named_cause(report), "");
  EXPECT_NE(read_text(dir + "/out/report.md").find("no discrepancy found"), std::string::npos);
  // What stopped it is the replication (see above); if the gates alone
  // stop it after a change of the numerics, the test no longer exercises the
  // guard, and says so.
  std::printf("[null] on the second set of packings %.1f%%\n",
              100 * json_number(report, "\"wall_friction\": {", "gain_held_out_replicated"));
  EXPECT_NE(read_text(dir + "/out/report.md").find("the gain did not replicate"), std::string::npos)
      << "the gain and BIC gates no longer pass at data seed 13: pick a data seed where they do";
}

// Hidden wall friction (mu_w drawn in [0.2, 0.5] of the candidate's [0, 0.6])
// in the stiff design: disc contacts of k_n = 2e8 Pa/m loaded over 10-100 kPa
// at 3 cm/s (the sample's weight under 10% of the stress), four boxes of
// H/W 0.5, 1, 2 and 3, 4 specimens per series, noise 0.002 on e and 0.02 on
// K0. The data carry sigma_h: with e alone no design of sessions 11-14 found
// the cause, since a stiffer k_n mimics the e change and the change at
// H/W <= 2 is within the packing scatter (docs/discrepancy.md, "Status"). K0
// is what k_n cannot mimic: at H/W 3 mu_w 0.01 -> 0.43 lowers it at 100 kPa
// from 0.76 +- 0.07 to 0.49 +- 0.05. Calibration on H/W 0.5 and 2; H/W 1 and
// 3 held out.
// Measured (session 17, after the generator's height fix): seed 7, hidden
// mu_w 0.4263: wall friction named, held-out gain 53.7%, recovered 0.5195
// (+21.9%); 560 simulations, 257 s on 2 cores. Seed 7 is the test's seed
// since session 11, fixed before K0 was added. Over seeds the parameter item
// is not robust (scratch runs of the same design):
//   seed 3, hidden 0.3676: named, gain 51.3%, recovered 0.6 (+63%, the bound);
//   seed 5, hidden 0.4019: named, gain 64.2%, recovered 0.4392 (+9.3%).
// (Session 15, before the fix: -12%, +33%, +33%.) With 8 specimens and
// samples = 8: seed 3 -26.7%, seed 5 +48.3%. The cause, measured with plain
// oedometer runs (tests/bench/effect_size/wall_k0.sh): K0 at 100 kPa in the
// H/W 3 box is 0.55, 0.52, 0.50, 0.50, 0.49 at mu_w 0.2 ... 0.6, against a
// standard error of 0.035 for a four-packing mean, so over the draw range
// the data bound mu_w from below rather than fix it (docs/discrepancy.md).
// Rough grains (kRough's mu 0.5, then with the 0.16 m H/W 1 box) keep K0
// responding, but there the gain item fails (27-37% at seeds 7, 3, 5).
// One hidden mechanism (parameter `key` drawn uniformly in [lo, hi] with
// `seed`, which also seeds the data) in the aspect-ratio design `g`,
// diagnosed with the three disc candidates; dir: under the temp directory.
void expect_aspect_ratio_diagnosis_finds(const std::string& mechanism, const std::string& key, double lo, double hi,
                                         std::uint64_t seed, const Design& g, const std::string& dir_name) {
  std::mt19937_64 rng(seed);
  const double hidden = lo + (hi - lo) * std::uniform_real_distribution<double>(0, 1)(rng);
  ParamSet h;
  h.numbers.push_back({key, hidden});
  const std::string dir = (std::filesystem::temp_directory_path() / dir_name).string();
  const std::string manifest = write_synthetic_dataset(aspect_ratio_dataset(h, seed, g), dir);
  const CliResult r = diagnose(dir, manifest, "\"wall_friction\", \"rolling_resistance\", \"hertz_contact\"", g);
  ASSERT_EQ(r.code, 0);
  expect_found(read_text(dir + "/out/report.json"), mechanism, key, hidden);
}

// mu_w in [0.2, 0.5] of the candidate's bounds [0, 0.6].
TEST(Diagnose, FindsHiddenWallFriction) {
  expect_aspect_ratio_diagnosis_finds("wall_friction", "contact.wall.mu", 0.2, 0.5, 7, kStiff, "sg_diag_wall");
}

// Hidden rolling resistance (mu_r drawn in [0.1, 0.4] of the candidate's
// [0, 0.5]) in the wall-friction design with rough discs (mu 0.5): with
// mu 0.1 the response saturates at mu_r 0.1 (session 15: K0 and e the same
// at 0.1, 0.3, 0.5). With mu 0.5, four packings each, K0 at 100 kPa falls
// with mu_r 0, 0.1, 0.25, 0.5: 0.51, 0.42, 0.35, 0.31 at H/W 1 and 0.52,
// 0.40, 0.33, 0.31 at H/W 3 (std 0.03-0.07), while e(10 kPa) - e(100 kPa)
// moves by 0.015 at most.
// The H/W 1 box is 0.24 m wide (about 145 discs), not the wall test's
// 0.16 m (63): with 63 discs K0 at 100 kPa scattered by 0.11 between
// packings (0.33-0.59; 0.02-0.06 in the three larger boxes), so the
// held-out error of the right model stayed at the packing scatter (K0 RMSE
// 0.113, e 0.0122) and the gain was 37.3% (sessions 17-23, when the test
// was disabled). The calibration boxes are the same, so the fits are too.
// Measured (session 24): seed 9 (the test's since session 15), hidden mu_r
// 0.2556: rolling resistance named (share 0.462), recovered 0.2637 (+3.2%),
// held-out gain 66.0% (K0 RMSE 0.186 -> 0.050, e 0.0066 -> 0.0049), dBIC
// -97.8; wall friction gains 30.2%. 528 simulations, 202 s on 2 cores.
// Scratch runs of the same design: the cause is named at every seed, the
// parameter item holds at two of four:
//   seed 3, hidden 0.2676: gain 69.1%, recovered 0.2549 (-4.8%);
//   seed 5, hidden 0.3019: gain 63.5%, recovered 0.4407 (+46%);
//   seed 7, hidden 0.3263: gain 66.6%, recovered 0.2028 (-37.9%).
// Above mu_r 0.3 K0 hardly responds (0.35 at 0.25, 0.31 at 0.5), so there
// the data bound mu_r rather than fix it, as for wall friction above.
// With compare = "void_ratio" (session 22, a scratch run of the 0.16 m
// design, seed 9): wall friction is named (gain 27.7%); the level of e in
// the held-out boxes follows the collapses of their packings.
constexpr Design kRough{2e8, 10000, 100000, 0.03, true, 20, 0.02, "\"hw05\", \"hw20\"", 0.5, 0.24};

TEST(Diagnose, FindsHiddenRollingResistance) {
  expect_aspect_ratio_diagnosis_finds("rolling_resistance", "contact.rolling_mu", 0.1, 0.4, 9, kRough, "sg_diag_rolling");
}

// An unloading branch from the top at every other loading stress, down to
// the first (of 9: the 7th, 5th, 3rd and 1st), decreasing.
std::vector<double> unloading_stresses(const std::vector<double>& load) {
  std::vector<double> u;
  for (std::size_t i = load.size() - 3; i < load.size(); i -= 2) u.push_back(load[i]);
  return u;
}

// The rows of OUT/curves.csv: series, branch, sigma_v, measured e and the
// baseline's e.
struct CurveRow {
  std::string series, branch;
  double sigma_v, measured, baseline;
};
std::vector<CurveRow> read_curves(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<CurveRow> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c[5];
    for (std::string& x : c) std::getline(ss, x, ',');
    rows.push_back({c[0], c[1], std::stod(c[2]), std::stod(c[3]), std::stod(c[4])});
  }
  return rows;
}

// An unloading branch is compared, not dropped (docs/dataset.md): each
// series of the stiff design (no hidden mechanism: the truth is the
// baseline's model) is loaded to 100 kPa and unloaded to 10 kPa at four of
// its loading stresses, and the diagnosis must predict the unloading rows
// from its own unload-reload cycle. At a given stress the unloading e lies
// below the loading e by the plastic compaction (the rearrangement that
// unloading does not undo). Pass: that hysteresis is resolved in the data
// (mean gap > 5x the noise on e), and the baseline predicts the rebound,
// the change of e along the unloading from the turning point (the 100 kPa
// row), with at most half the RMS error it would have if it read the
// unloading rows off its own loading curve. Not simulating the branch (a
// missing stress costs 0.5) fails it too. The rebound, not e itself: with
// compare = "change" the held-out series carries its loading level error
// (here +0.015, from its noisy first point) into the unloading rows, which
// is not the branch's error. (A first version with 2 specimens compared e
// itself against a third of the hysteresis, and failed for that reason:
// held-out unloading RMSE 0.0145, loading 0.0207, hysteresis 0.0157.)
// The baseline alone is checked, so no candidate is listed (until session
// 23 wall friction was tested too, which doubled the simulations and
// changed nothing checked here).
TEST(Diagnose, PredictsTheUnloadingBranch) {
  const std::string dir = (std::filesystem::temp_directory_path() / "sg_diag_unload").string();
  const Design g = kStiff;
  SyntheticSpec spec;
  spec.config_toml = disc_model(0.01, g.kn, g.mu);
  spec.noise = 0.002;
  spec.k0_noise = g.k0_noise;
  spec.seed = 13;
  spec.specimens = 4;
  const std::vector<double> load = log_stresses(g.lo, g.hi, 9);
  spec.series.push_back({"hw05", oedometer(0.32, 0.16, g.speed), load, unloading_stresses(load)});
  spec.series.push_back({"hw10", oedometer(0.16, 0.16, g.speed), load, unloading_stresses(load)});
  const std::string manifest = write_synthetic_dataset(spec, dir);
  std::ostringstream model;
  model << "[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kn\" = [" << g.kn / 4 << ", " << 5 * g.kn
        << "]\n[calibration]\nseries = [\"hw05\"]\n"
        << "[diagnose]\ncandidates = []\nsamples = 4\nmax_evaluations = 8\n";
  const CliResult r = run_diagnosis(dir, manifest, disc_model(0.01, g.kn, g.mu), model.str());
  ASSERT_EQ(r.code, 0);
  const std::string report = read_text(dir + "/out/report.json");
  EXPECT_EQ(json_number(report, "\"baseline\"", "points_unloading_calibration"), 4);
  EXPECT_EQ(json_number(report, "\"baseline\"", "points_unloading_held_out"), 4);
  // Each unloading row against the loading rows of the same series at its
  // stress and at the turning point (100 kPa).
  const std::vector<CurveRow> rows = read_curves(dir + "/out/curves.csv");
  auto loading = [&](const CurveRow& u, double sigma) {
    const auto l = std::find_if(rows.begin(), rows.end(), [&](const CurveRow& q) {
      return q.series == u.series && q.branch == "load" && std::abs(q.sigma_v / sigma - 1) < 1e-6;
    });
    EXPECT_NE(l, rows.end()) << u.series << " " << sigma;
    return l == rows.end() ? CurveRow{} : *l;
  };
  double gap = 0, sim = 0, off_loading = 0;
  int n = 0;
  for (const CurveRow& u : rows) {
    if (u.branch != "unload") continue;
    const CurveRow l = loading(u, u.sigma_v), turn = loading(u, g.hi);
    const double measured = u.measured - turn.measured;  // the rebound
    gap += l.measured - u.measured;
    sim += std::pow(u.baseline - turn.baseline - measured, 2);
    off_loading += std::pow(l.baseline - turn.baseline - measured, 2);
    ++n;
  }
  ASSERT_EQ(n, 8);
  gap /= n, sim = std::sqrt(sim / n), off_loading = std::sqrt(off_loading / n);
  std::printf("[unload] measured hysteresis %.4f; RMS error of the baseline's rebound %.4f, of its loading curve read "
              "as the rebound %.4f\n", gap, sim, off_loading);
  EXPECT_GT(gap, 5 * spec.noise);
  EXPECT_LT(sim, 0.5 * off_loading);
}

// Hidden Hertz contacts. The truth: f_n = k_n L d sqrt(d / 1 mm) with k_n
// (the secant stiffness at 1 mm) drawn in [1e7, 6e7] Pa/m; the baseline is
// the linear law with k_n free. The three series differ in stress range
// only (H/W = 1); the baseline is calibrated on the two lower ones and must
// extrapolate to the held-out 2-20 kPa, where a linear spring fitted below
// is too soft or too stiff. The Hertz candidate frees k_n under the Hertz
// law in place of the linear one (apps/diagnose_model.cpp): only
// k_n / sqrt(d_ref) is identifiable.
//
// compare = "void_ratio" (session 23): the model must match e itself,
// first rows included, which compare = "change" anchors away; each
// series' compression from its deposited state to its first stress then
// counts, and the two laws differ there as well as in the curve's shape.
// Measured (580
// simulations with all three candidates tested, 2 min alone on 2 cores):
//   seed 5 (the test's, since session 9), hidden 3.34e7: Hertz named, gain
//     56.6%, dBIC -21.2, k_n 2.701e7 (-19.1%); wall friction -4.1%, rolling 0;
//   seed 3, hidden 2.72e7: named, gain 69.8%, dBIC -12.0, k_n -9.4%;
//   seed 7, hidden 3.86e7: named, dBIC -21.8, k_n -20.7%, but gain 44.9%,
//     under the test's 50%.
// Rolling resistance ranks last at all three seeds (signature share
// 0.003-0.009) and gains nothing, so the test tries the top two only.
// Before, with compare = "change" (disabled in sessions 17-22), it failed
// at every seed tried: seed 5 no discrepancy (Hertz gain 31%), seed 3 -1%
// (the calibration SSE flat over k_n 8e6-2.2e7), seed 7 38.5%. The
// roughness of the DEM objective is as large as the Hertz signal in the
// curves' shape (tests/bench/effect_size/hertz_linear.sh: the best linear
// fit misses 2-20 kPa by 0.020 RMS, two standard errors of an
// eight-packing mean, and at k_n 4.5e7 it fits them within 0.004).
SyntheticSpec stress_range_dataset(const ParamSet& hidden, std::uint64_t seed) {
  SyntheticSpec spec;
  spec.config_toml = disc_model(0.01);
  spec.hidden = hidden;
  spec.noise = 0.002;  // [-] on e
  spec.seed = seed;
  spec.specimens = 4;
  spec.series.push_back({"lo", oedometer(0.16, 0.16, 0.01), log_stresses(500, 5000, 9)});
  spec.series.push_back({"mid", oedometer(0.16, 0.16, 0.01), log_stresses(1000, 10000, 9)});
  spec.series.push_back({"hi", oedometer(0.16, 0.16, 0.01), log_stresses(2000, 20000, 9)});
  return spec;
}

TEST(Diagnose, FindsHiddenHertzContacts) {
  const double hidden = log_uniform(1e7, 6e7, 5);
  ParamSet h;
  h.strings.push_back({"contact.law", "hertz"});
  h.numbers.push_back({"contact.hertz_depth", 1e-3});
  h.numbers.push_back({"contact.kn", hidden});
  const std::string dir = (std::filesystem::temp_directory_path() / "sg_diag_hertz").string();
  const std::string manifest = write_synthetic_dataset(stress_range_dataset(h, 5), dir);
  const CliResult r = run_diagnosis(dir, manifest, disc_model(0.01),
                                    "[model]\nconfig = \"base.toml\"\n[free]\n\"contact.kn\" = [5e6, 1e8]\n"
                                    "[calibration]\nseries = [\"lo\", \"mid\"]\n"
                                    "[diagnose]\ncandidates = [\"wall_friction\", \"rolling_resistance\", \"hertz_contact\"]\n"
                                    "samples = 4\nmax_evaluations = 20\ntest_top = 2\ncompare = \"void_ratio\"\n");
  ASSERT_EQ(r.code, 0);
  expect_found(read_text(dir + "/out/report.json"), "hertz_contact", "contact.kn", hidden);
}

// Hidden rubber viscosity, seen in creep (docs/discrepancy.md, "Rubber
// viscosity"). The loading curve barely feels a Maxwell branch (session 19:
// at most 0.010 on e(10) - e(100 kPa) against a packing scatter of 0.02), but
// at a constant stress an elastic sample holds its void ratio and a viscous
// one creeps. The data: oedometer creep tests of a 70% rubber mixture (24
// discs, d = 2 cm, 10% size spread, in a 0.112 m box; the rubber EFG discs
// of E = 1 MPa, nu 0.495, node spacing 5 mm; rigid-rigid k_n 2e8 Pa/m),
// loaded at 5 cm/s to 40 kPa (calibration) or 80 kPa (held out) and held
// there, e read at 8 times from 0.02 to 0.3 s of the hold; the truth's
// rubber has a Maxwell branch of share 0.5 and relaxation time tau drawn
// log-uniformly in [0.03, 0.12] s of the candidate's [1e-3, 1] s (a branch
// of share 0.5 creeps under a constant stress with the retardation time
// 2 tau, 0.06-0.24 s, inside the hold); 2 specimens per series, noise
// 0.0005 on e (a tenth of the creep at 0.3 s). The baseline: elastic EFG
// rubber, E free in [0.4, 2.5] MPa, one packing per series. With compare =
// "change" the hold rows are compared as the creep since the first of them:
// the piston's switch from speed to stress control sets off a settling in
// the first hundredths of a second (0.0008-0.0018 of e after a 3 cm/s
// loading, up to 0.01 after 10 cm/s) that differs between packings.
// Why 70% rubber and >= 40 kPa: at 50% rubber and 25 kPa (20 discs) the
// creep comes in rearrangement steps of up to 0.008, in the elastic model
// too, and the recovered tau was 7 times the truth's; at 70% the creep
// curves of three packings agree within a few 1e-4 (scratch runs).
// Measured (session 20): seed 3, hidden tau 0.0651 s: named (signature
// share 0.92; wall friction has no creep signature and is not tested),
// recovered 0.0750 (+15.2%), held-out gain 74.3%, dBIC -31.2;
// 27 simulations (9 min beside a second run on 2 cores; alone about 4 min,
// 320 CPU s). Scratch runs of the same design: seed 5, hidden 0.0763: named,
// +22.0%, gain 53.8%; seed 7, hidden 0.0854: named, +4.2%, gain 50.1%. The
// gain is the item with the least margin: the creep's growth with stress
// differs between packings more than its time course. At 3 cm/s and a
// 0.4 s hold (14 evaluations, seed 3, hidden 0.0737): +3.8%, gain 85%, but
// 420 CPU s; at 10 cm/s the settling swamps the creep (+616%).
// The truth of the EFG-rubber tests: 2 specimens per series of the
// oedometer in efg_box, rubber as EFG bodies, `hidden` on.
SyntheticSpec efg_dataset(const std::string& config, const ParamSet& hidden, double noise, std::uint64_t seed) {
  SyntheticSpec spec;
  spec.config_toml = config;
  spec.rubber = "soft";
  spec.hidden = hidden;
  spec.noise = noise;
  spec.seed = seed;
  spec.specimens = 2;
  return spec;
}

// Their sample: about 24 grains (d = 2 cm, 10% size spread) in a 0.112 m
// box (or width x height [m]), loaded at 5 cm/s.
SeriesProtocol efg_box(double soft_fraction, double width = 0.112, double height = 0.085) {
  SeriesProtocol p = oedometer(width, height, 0.05);
  p.diameter_spread = 0.1;
  p.soft_fraction = soft_fraction;
  return p;
}

std::string soft_model() {
  return "[run]\nmax_time = 3.0\n[grains]\nrigid_shape = \"disk\"\n[grains.soft]\nE = 1e6\nnode_spacing = 0.005\n"
         "damping = 200\nmaxwell_ratio = 0\nmaxwell_time = 0.1\n"
         "[contact]\nkn = 2e8\nkt = 2e8\nmu = 0.1\ndisk_contact_length = 0.01\n[contact.wall]\nmu = 0.01\n"
         "[safety]\nmax_depth_fraction = 0.3\n";
}

TEST(Diagnose, FindsHiddenRubberViscosityInCreep) {
  const double tau = log_uniform(0.03, 0.12, 3);
  ParamSet hidden;
  hidden.numbers = {{"grains.soft.maxwell_ratio", 0.5}, {"grains.soft.maxwell_time", tau}};
  SyntheticSpec spec = efg_dataset(soft_model(), hidden, 0.0005, 3);
  const SeriesProtocol p = efg_box(0.7);
  const std::vector<double> times = {0.02, 0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3};
  spec.series.push_back({"creep40", p, {40e3}, {}, times});
  spec.series.push_back({"creep80", p, {80e3}, {}, times});
  const std::string dir = (std::filesystem::temp_directory_path() / "sg_diag_visco").string();
  const std::string manifest = write_synthetic_dataset(spec, dir);
  // Elastic rubber, E free; one packing per series (the creep curves of
  // different packings agree within a few 1e-4).
  const std::string model = "[model]\nconfig = \"base.toml\"\nrubber = \"soft\"\n[free]\n\"grains.soft.E\" = [4e5, 2.5e6]\n"
                            "[calibration]\nseries = [\"creep40\"]\n[diagnose]\ncandidates = [\"rubber_viscosity\", \"wall_friction\"]\n"
                            "samples = 1\nmax_evaluations = 10\ntest_top = 2\n";
  const CliResult r = run_diagnosis(dir, manifest, soft_model(), model);
  ASSERT_EQ(r.code, 0);
  expect_found(read_text(dir + "/out/report.json"), "rubber_viscosity", "grains.soft.maxwell_time", tau);
}

// Hidden deformable rubber (docs/discrepancy.md, "Deformable rubber"). The
// data: oedometer tests of 24 rubber grains (d = 2 cm, 10% size spread, in a
// 0.112 m box, H/W 0.8), EFG Neo-Hookean discs (nu 0.495, node spacing 5 mm)
// of E drawn log-uniformly in [1.5, 4] MPa of the candidate's [1, 50] MPa;
// all contacts stiff (k_n 1e10 Pa/m, mu 0.5), so that the sample compresses
// by deforming its rubber; 5 cm/s; calibration rows 40-250 kPa, held-out
// rows 250-800 kPa of a second series; 2 specimens per series, noise 0.002
// on e. The baseline: the rubber as rigid discs with their own linear
// contact, contact.disk.kn free in [5e7, 2e9] Pa/m, 2 packings per series.
// A disc contact gives way in proportion to its force, a nearly
// incompressible rubber grain less and less as it fills the pores (e levels
// off near 0 at 800 kPa-1 MPa), so the disc model fitted to 250 kPa
// over-predicts the compression above it, and at 450-800 kPa its packings
// reach the penetration bound (those rows are charged 0.5).
// compare = "void_ratio": E sets the void ratio the rubber squeezes down to
// at a stress (plain runs, three packings, 320 kPa: e 0.089 +- 0.010 at E
// 2 MPa, 0.146 +- 0.018 at 4 MPa), while with compare = "change" it is mostly
// a shift along log sigma that the anchor removes (a factor 2 in E changes
// e(20) - e(320 kPa) by 0.03, against a packing scatter of 0.015-0.02).
// Why rubber alone: with rigid discs in the sample (70% and 40% rubber, mu
// 0.1) a specimen's curve jumped by 0.05 in a rearrangement; calibrated at
// 70% and held out at 40%, the disc baseline predicted 40% better than the
// EFG extension (held-out RMSE 0.011 against 0.024).
// Measured (session 21, three seeds side by side on 2 cores, 10-11 min
// each; seed 3 alone with held-out rows to 400 kPa: 235 s):
//   seed 3: hidden E 2.595 MPa, recovered 2.391 (-7.8%), gain 98.1%, dBIC -18.3
//   seed 5: hidden 2.903, recovered 3.573 (+23.1%), gain 94.0%, dBIC -15.6
//   seed 7: hidden 3.144, recovered 3.751 (+19.3%), gain 96.9%, dBIC -19.9
// On the held-out rows the disc model reached (2, 4 and 3 of 5), its RMSE
// is 0.046 / 0.020 / 0.049 against the extension's 0.0081 / 0.0142 / 0.0035
// on the same rows (gains 82 / 30 / 93%): at seed 5 the pass rests on the
// row at 800 kPa, which the disc model cannot reach. Recovered E
// errs high at seeds 5 and 7: the data's specimens and the model's packings
// differ in level by about 0.01 of e, which is 15% of E here.
// extra_contact: more [contact] lines (TOML), e.g. a rolling resistance.
std::string rubber_model(const std::string& extra_contact = "") {
  return "[run]\nmax_time = 3.0\n[grains]\nrigid_shape = \"disk\"\n[grains.soft]\nE = 2e6\nnode_spacing = 0.005\n"
         "damping = 200\n"
         "[contact]\nkn = 1e10\nkt = 1e10\nmu = 0.5\n" + extra_contact +
         "disk_contact_length = 0.01\n[contact.disk]\nkn = 2e8\nkt = 2e8\n"
         "[contact.wall]\nmu = 0.01\n[safety]\nmax_depth_fraction = 0.3\n";
}

TEST(Diagnose, FindsHiddenDeformableRubber) {
  const double E = log_uniform(1.5e6, 4e6, 3);
  ParamSet hidden;
  hidden.numbers = {{"grains.soft.E", E}};
  SyntheticSpec spec = efg_dataset(rubber_model(), hidden, 0.002, 3);
  const SeriesProtocol p = efg_box(1.0);
  spec.series.push_back({"lo", p, log_stresses(40e3, 250e3, 6)});
  spec.series.push_back({"hi", p, log_stresses(250e3, 800e3, 5)});
  const std::string dir = (std::filesystem::temp_directory_path() / "sg_diag_defo").string();
  const std::string manifest = write_synthetic_dataset(spec, dir);
  const std::string model = "[model]\nconfig = \"base.toml\"\n[free]\n\"contact.disk.kn\" = [5e7, 2e9]\n"
                            "[calibration]\nseries = [\"lo\"]\n[diagnose]\ncandidates = [\"deformable_rubber\", \"wall_friction\"]\n"
                            "samples = 2\nmax_evaluations = 10\ntest_top = 2\ncompare = \"void_ratio\"\n";
  const CliResult r = run_diagnosis(dir, manifest, rubber_model(), model);
  ASSERT_EQ(r.code, 0);
  expect_found(read_text(dir + "/out/report.json"), "deformable_rubber", "grains.soft.E", E);
}

// The seed 000 story (docs/discrepancy.md, "The seed 000 story"): synthetic
// "measured" oedometer tests at 0, 20, 40 and 60% rubber by number, made
// with rubber as EFG Neo-Hookean discs (E 2.5 MPa, nu 0.495) among rigid
// grains (`rigid`: "polygon", the seed-001 shapes, or "disk"), all contacts
// stiff (k_n 1e10 Pa/m, mu 0.5); about 32 grains (d = 2 cm, 10% spread) in a
// 0.13 m box, 5 cm/s, rows at 40-800 kPa, 2 specimens per series, noise
// 0.002 on e. The baseline is seed 000's model: rigid discs with rolling
// resistance, the rubber as rigid discs with their own linear contact;
// contact.disk.kn and contact.rolling_mu free, calibrated on 0% and 20%, 40%
// and 60% held out. The candidates are the two causes seed 000 guessed
// (nonlinear contact stiffness, flexible soft grains) and wall friction.
// Documentation runs, not part of make test (about 10 min each on 2 cores):
// --gtest_also_run_disabled_tests. The baseline config carries the data's
// EFG numerics (node spacing 5 mm, damping 200) for the deformable-rubber
// extension, and E = 2 MPa, the guess its simplex starts from. Measured
// (session 22, four runs side by side, 13-14 min each):
//   polygons, seed 3: deformable rubber named, gain 81.6%, dBIC -13.6,
//     E 2.00 MPa (-20%: the guess, not moved by the 0-20% series); 78.8%
//     on the second packings (session 25);
//   discs, seed 3: named, gain 29.3% (fails the gain item; 39.9% on the
//   second packings, session 25), E 2.00 MPa;
//   polygons, seed 5: no discrepancy (extension gain 67.9%, dBIC +10.2);
//   discs, seed 5: no discrepancy (gain 9.2%, dBIC +3.9).
// Without the [grains.soft] table (default 4 mm, undamped rubber) polygons
// seed 3 gave 35% and E 3.41 MPa.
// Without the E guess in it (packings then deposited at the default 5 MPa),
// polygons seed 3: named, gain 76.0%, E 1.63 MPa (-35%, the scan's best
// quarter point).
void seed000_story(const std::string& rigid, std::uint64_t seed, const std::string& dir_name) {
  const double E = 2.5e6;
  ParamSet hidden;
  hidden.numbers = {{"grains.soft.E", E}};
  const std::string truth =
      "[run]\nmax_time = 3.0\n[grains]\nrigid_shape = \"" + rigid + "\"\n"
      "[grains.soft]\nE = 2e6\nnode_spacing = 0.005\ndamping = 200\n"
      "[contact]\nkn = 1e10\nkt = 1e10\nmu = 0.5\ndisk_contact_length = 0.01\n[contact.wall]\nmu = 0.01\n"
      "[safety]\nmax_depth_fraction = 0.3\n";
  SyntheticSpec spec = efg_dataset(truth, hidden, 0.002, seed);
  for (int pct : {0, 20, 40, 60})
    spec.series.push_back({"r" + std::string(pct ? "" : "0") + std::to_string(pct), efg_box(pct / 100.0, 0.13, 0.1),
                           log_stresses(40e3, 800e3, 6)});
  const std::string dir = (std::filesystem::temp_directory_path() / dir_name).string();
  const std::string manifest = write_synthetic_dataset(spec, dir);
  // The deformable-rubber test's baseline, with rolling resistance.
  const std::string base = rubber_model("rolling_mu = 0.1\n");
  const std::string model =
      "[model]\nconfig = \"base.toml\"\n[free]\n\"contact.disk.kn\" = [5e7, 2e9]\n\"contact.rolling_mu\" = [0.0, 0.5]\n"
      "[calibration]\nseries = [\"r00\", \"r20\"]\n"
      "[diagnose]\ncandidates = [\"deformable_rubber\", \"hertz_contact\", \"wall_friction\"]\n"
      "samples = 2\nmax_evaluations = 16\ntest_top = 3\ncompare = \"void_ratio\"\n";
  const CliResult r = run_diagnosis(dir, manifest, base, model);
  ASSERT_EQ(r.code, 0);
  expect_found(read_text(dir + "/out/report.json"), "deformable_rubber", "grains.soft.E", E);
}

TEST(Diagnose, DISABLED_Seed000Story) { seed000_story("polygon", 3, "sg_diag_seed000"); }

// The same with rigid discs in the data, so that the baseline's rigid phase
// is the truth's and only the rubber is misrepresented.
TEST(Diagnose, DISABLED_Seed000StoryWithDiscGravel) { seed000_story("disk", 3, "sg_diag_seed000_discs"); }

}  // namespace
}  // namespace sg::test
