#include "core/oedometer.hpp"

#include "core/blowup.hpp"
#include "core/checkpoint.hpp"
#include "core/signals.hpp"

#include "core/config.hpp"
#include "core/micromechanics.hpp"
#include "core/packing_permeability.hpp"
#include "core/snapshot.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <limits>
#include <sstream>

namespace sg {
namespace fs = std::filesystem;

BranchModulus branch_modulus(const std::vector<OedometerRecord>& r, OedometerBranch b, double lo, double hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const OedometerRecord& q : r) {
    if (q.branch != b || q.sigma_v < lo || q.sigma_v > hi) continue;
    n += 1, sx += q.strain, sy += q.sigma_v, sxx += q.strain * q.strain, sxy += q.strain * q.sigma_v;
  }
  BranchModulus m;
  m.points = static_cast<int>(n);
  const double den = n * sxx - sx * sx;
  if (n >= 3 && den > 0) m.modulus = (n * sxy - sx * sy) / den;
  return m;
}

std::pair<double, double> index_range(const OedometerConfig& c, double final_sigma) {
  const double hi = c.index_stress_max > 0 ? c.index_stress_max : final_sigma;
  const bool set = c.index_stress_min > 0 || c.index_stress_max > 0;
  return {set ? c.index_stress_min : final_sigma / 100, hi};
}

CompactionIndex compaction_index(const std::vector<OedometerRecord>& r, double lo, double hi) {
  CompactionIndex ci;
  ci.stress_min = lo;
  ci.stress_max = hi;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, lx = 0, lxx = 0, lxy = 0;
  for (const OedometerRecord& q : r) {
    if (!(q.sigma_v >= lo && q.sigma_v <= hi && q.sigma_v > 0)) continue;
    const double x = std::log10(q.sigma_v);
    n += 1;
    sx += x, sy += q.void_ratio, sxx += x * x, sxy += x * q.void_ratio;
    lx += q.sigma_v, lxx += q.sigma_v * q.sigma_v, lxy += q.sigma_v * q.void_ratio;
  }
  ci.points = static_cast<int>(n);
  if (n < 2) return ci;
  const double dlog = n * sxx - sx * sx, dlin = n * lxx - lx * lx;
  if (dlog > 0) ci.slope_log = -(n * sxy - sx * sy) / dlog;
  if (dlin > 0) ci.slope_linear = -(n * lxy - lx * sy) / dlin;
  return ci;
}

World load_packing(const std::string& run_dir, DepositionConfig& packing,
                   const std::function<void(DepositionConfig&)>& adjust) {
  const std::string cfg = run_dir + "/config.toml", snap = run_dir + "/final.h5";
  if (!fs::exists(cfg)) throw InputError(cfg, 0, "--packing", "no config.toml: not a deposition run directory");
  if (!fs::exists(snap)) throw InputError(snap, 0, "--packing", "no final.h5: the deposition did not finish");
  packing = read_deposition_config(cfg);
  if (adjust) adjust(packing);
  World w = build_deposition(packing);
  const SnapshotData s = read_snapshot(snap);
  Bodies& b = w.bodies();
  if (s.kind.size() != b.size()) throw InputError(snap, 0, "bodies", "body count differs from config.toml");
  for (std::size_t i = 0; i < b.size(); ++i)
    if (s.kind[i] != static_cast<std::uint8_t>(b.kind[i]))
      throw InputError(snap, 0, "bodies/kind", "body " + std::to_string(i) + " differs from config.toml");
  for (std::size_t i = 0; i < b.size(); ++i) {
    b.x[i] = s.position[i];
    b.v[i] = s.velocity[i];
    b.theta[i] = s.angle[i];
    b.omega[i] = s.omega[i];
  }
  SoftBodies& soft = w.soft();
  if (s.soft_p.size() != soft.p.size()) throw InputError(snap, 0, "soft/p", "soft nodes differ from config.toml");
  soft.p = s.soft_p;
  soft.v = s.soft_v;
  w.initialise();
  w.detect_contacts();  // contours and boxes of the loaded state
  return w;
}

double top_of_grains(const World& w) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < w.bodies().size(); ++i)
    for (int k = 0; k < w.node_count(static_cast<int>(i)); ++k) top = std::max(top, w.nodes(static_cast<int>(i))[k].y());
  return top;
}

double solid_area(const World& w) {
  double a = 0;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) a += w.current_area(static_cast<int>(i));
  return a;
}

namespace {

struct Box {
  double width = 0, base = 0;  // [m] inner width, base height
  int left = -1, right = -1, lid = -1;
};

Box find_box(const World& w) {
  Box b;
  for (std::size_t k = 0; k < w.walls().size(); ++k) {
    const Wall& wl = w.walls()[k];
    if (wl.name == "left") b.left = static_cast<int>(k);
    if (wl.name == "right") b.right = static_cast<int>(k);
    if (wl.name == "base") b.base = wl.a.y();
  }
  b.width = w.walls()[b.right].a.x() - w.walls()[b.left].a.x();
  return b;
}

// structure: the hull and window e, relative density and Z too (else NaN).
OedometerRecord measure(const World& w, const Box& box, const OedometerConfig& c, double h0, double d,
                        double rho, bool structure = true) {
  OedometerRecord r;
  r.time = w.time();
  r.piston_y = w.walls()[box.lid].a.y();
  r.height = r.piston_y - box.base;
  r.strain = 1 - r.height / h0;
  r.sigma_v = std::max(0.0, w.walls()[box.lid].force.y()) / box.width;
  // Side walls: the normal force spread over the sample height.
  const double fh = 0.5 * (std::abs(w.walls()[box.left].force.x()) + std::abs(w.walls()[box.right].force.x()));
  r.sigma_h = fh / r.height;
  r.k0 = r.sigma_v > 0 ? r.sigma_h / r.sigma_v : 0;
  const double as = solid_area(w);
  r.void_ratio = (box.width * r.height - as) / as;
  // Relative density on the measure e_min and e_max were taken with (the
  // depositions of a sweep): the box of a small sample counts the wall gaps
  // as voids (box e above hull e by 0.05-0.2 at 30-60 grains).
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  r.void_ratio_hull = r.void_ratio_window = r.relative_density = r.z = nan;
  if (structure || c.e_max > c.e_min) {  // the relative-density stop needs it on every row
    const VoidRatio vr = void_ratio(w, d);
    r.void_ratio_hull = vr.hull;
    r.void_ratio_window = vr.window;
    const double e_rd = c.measure == "window" ? vr.window : vr.hull;
    r.relative_density = c.e_max > c.e_min ? (c.e_max - e_rd) / (c.e_max - c.e_min) : nan;
  }
  if (structure) r.z = coordination(w).z;
  r.max_depth = w.stats().max_depth;
  // Inertial number I = (shear rate) d sqrt(rho / sigma_v), shear rate = v / H.
  r.inertial = r.sigma_v > 0 ? std::abs(w.walls()[box.lid].velocity.y()) / r.height * d * std::sqrt(rho / r.sigma_v) : 0;
  return r;
}

std::string csv_header() {
  return "time_s,piston_y_m,height_m,strain,sigma_v_Pa,sigma_h_Pa,K0,void_ratio,void_ratio_hull,void_ratio_window,relative_density,z,"
         "max_depth_m,inertial_number,kinetic_J,elastic_J,damping_J,friction_J,wall_work_J" +
         micro_csv_header() + ",permeability_x_m2,permeability_y_m2,branch_id,branch\n";
}

// The micromechanics columns (docs/micromechanics.md), then the permeability
// pair (docs/permeability.md; NaN on rows without it).
std::string csv_row(const OedometerRecord& r, const EnergyBalance& e, const std::string& micro) {
  std::ostringstream o;
  o.precision(9);
  o << r.time << ',' << r.piston_y << ',' << r.height << ',' << r.strain << ',' << r.sigma_v << ',' << r.sigma_h
    << ',' << r.k0 << ',' << r.void_ratio << ',' << r.void_ratio_hull << ',' << r.void_ratio_window << ',' << r.relative_density << ',' << r.z << ',' << r.max_depth << ','
    << r.inertial << ',' << e.kinetic << ',' << e.elastic << ',' << e.damping << ',' << e.friction << ','
    << e.wall_work << micro << ',' << r.k_x << ',' << r.k_y << ',' << static_cast<int>(r.branch) << ',' << branch_name(r.branch) << '\n';
  return o.str();
}

// k_x, k_y of the state (permeability.md); a state without a region or
// solid keeps NaN (the oedometer goes on: the permeability is a measurement).
void add_permeability(const World& w, const OedometerConfig& c, OedometerRecord& q) {
  if (!(c.permeability_px_per_d50 > 0)) return;
  try {
    const PackingPermeability p = packing_permeability(pore_scene_of(w), c.permeability_px_per_d50, c.permeability_grain_scale, "oedometer");
    q.k_x = p.flow.x.k, q.k_y = p.flow.y.k;
  } catch (const InputError&) {
  }
}

// The loading path: the branch the piston is on, switched every step from
// the piston stress (the hold and cycle triggers act within a step, not a record).
struct Path {
  OedometerBranch branch = OedometerBranch::load;
  bool hold_pending = false, cycle_pending = false;
  double sum = 0;       // [-] sum over hold steps of sigma_v / target - 1
  std::int64_t n = 0;   // hold steps
  double y0 = 0;        // [m] piston at the start of the hold
  double window = 0;    // [s] of the hold's accuracy (hold.window or the inertial time)
};

double box_void_ratio(const World& w, const Box& box) {
  const double as = solid_area(w);
  return (box.width * (w.walls()[box.lid].a.y() - box.base) - as) / as;
}

void switch_to(Path& p, OedometerBranch b, World& w, const Box& box, const OedometerConfig& c) {
  p.branch = b;
  Wall& lid = w.walls()[box.lid];
  lid.servo.active = b == OedometerBranch::hold;
  if (b == OedometerBranch::hold)
    lid.servo = {true, c.hold_stress, box.width, c.hold_relaxation, c.velocity, c.hold_integral_ratio};
  else
    lid.velocity = {0, b == OedometerBranch::unload ? c.velocity : -c.velocity};
}

void finish_hold(const Path& p, const World& w, const Box& box, HoldResult& h, double h0) {
  h.end = w.time();
  h.mean_error = p.n > 0 ? p.sum / static_cast<double>(p.n) : 0;
  h.e_end = box_void_ratio(w, box);
  h.creep_strain = (p.y0 - w.walls()[box.lid].a.y()) / h0;
}

void follow_path(Path& p, World& w, const Box& box, const OedometerConfig& c, HoldResult& h, double h0) {
  const double sigma = std::max(0.0, w.walls()[box.lid].force.y()) / box.width;
  switch (p.branch) {
    case OedometerBranch::load:
      if (p.hold_pending && sigma >= c.hold_stress) {
        p.hold_pending = false;
        switch_to(p, OedometerBranch::hold, w, box, c);
        h = {true, w.time(), w.time(), 0, 0, servo_accuracy(p.window, w.dt()), box_void_ratio(w, box), 0, 0};
        p.y0 = w.walls()[box.lid].a.y();
      } else if (p.cycle_pending && sigma >= c.unload_at) {
        p.cycle_pending = false;
        switch_to(p, OedometerBranch::unload, w, box, c);
      }
      break;
    case OedometerBranch::hold: {
      const double err = sigma / c.hold_stress - 1;
      p.sum += err, ++p.n;
      h.max_error = std::max(h.max_error, std::abs(err));
      add_step(h.accuracy, err);
      if (w.time() - h.start >= c.hold_duration) {
        finish_hold(p, w, box, h, h0);
        switch_to(p, OedometerBranch::load, w, box, c);
      }
      break;
    }
    case OedometerBranch::unload:
      if (sigma <= c.unload_to) switch_to(p, OedometerBranch::reload, w, box, c);
      break;
    case OedometerBranch::reload:
      if (sigma >= c.unload_at) switch_to(p, OedometerBranch::load, w, box, c);
      break;
  }
}

std::string stop_reason(const OedometerConfig& c, const OedometerRecord& r) {
  if (c.e_max > c.e_min && r.relative_density >= c.relative_density) return "relative_density";
  if (c.max_stress > 0 && r.sigma_v >= c.max_stress) return "max_stress";
  if (r.strain >= c.max_strain) return "max_strain";
  return "";
}

// Blow-up limits of the oedometer (core/blowup.hpp): the deposition's, with
// the piston as the lid of the region and its work as the energy put in.
// weight [N/m]: sum of m g, whose 1e-3 d is the round-off allowance on the energy check.
BlowUpLimits blow_up_limits(const World& w, const Box& box, const OedometerConfig& c, double d, double pe_ref,
                            double weight) {
  const double x0 = w.walls()[box.left].a.x();
  BlowUpLimits l;
  l.max_depth = c.max_depth_fraction * d;
  l.lo = Vec2(x0 - d, box.base - d);
  l.hi = Vec2(x0 + box.width + d, w.walls()[box.lid].a.y() + d);
  l.energy_floor = 1e-3 * weight * d;
  l.pe_ref = pe_ref;
  return l;
}

Json hold_json(const OedometerConfig& c, const HoldResult& h) {
  Json j;
  j.num("stress_Pa", c.hold_stress).num("duration_s", c.hold_duration).boolean("done", h.done);
  if (!h.done) return j;
  j.num("start_s", h.start).num("end_s", h.end).num("mean_error", h.mean_error).num("max_error", h.max_error)
      .num("void_ratio_start", h.e_start).num("void_ratio_end", h.e_end).num("creep_strain", h.creep_strain)
      .str("definition", "every step of the hold: mean of sigma_v / stress - 1 and the largest |sigma_v / stress - 1|; "
                         "creep_strain = piston travel during the hold / initial height")
      .obj("accuracy", accuracy_json(h.accuracy));
  return j;
}

Json cycle_json(const OedometerConfig& c, const OedometerResult& r) {
  Json j;
  j.num("unload_at_Pa", c.unload_at).num("unload_to_Pa", c.unload_to);
  if (!(c.unload_at > 0)) return j;
  auto m = [](const BranchModulus& b) {
    Json k;
    k.num("modulus_Pa", b.modulus).integer("points", b.points);
    return k;
  };
  j.obj("virgin", m(r.virgin)).obj("unload", m(r.unload)).obj("reload", m(r.reload))
      .str("definition", "constrained modulus d sigma_v / d strain, least squares over each branch's records with "
                         "unload_to <= sigma_v <= unload_at; virgin: the loading before the unload");
  return j;
}

Json summary_json(const OedometerConfig& c, const std::string& packing, const OedometerResult& r, const World& w) {
  const OedometerRecord& t1 = r.records.front();
  const OedometerRecord& t2 = r.records.back();
  Json ci;
  ci.num("stress_min_Pa", r.index.stress_min).num("stress_max_Pa", r.index.stress_max)
      .integer("points", r.index.points).num("compaction_index", r.index.slope_log)
      .num("slope_e_per_Pa", r.index.slope_linear)
      .str("definition", "compaction_index = -de/dlog10(sigma_v), least squares over the stated range; "
                         "slope_e_per_Pa = -de/dsigma_v over the same range");
  auto state = [](const OedometerRecord& q) {
    Json j;
    j.num("time_s", q.time).num("sigma_v_Pa", q.sigma_v).num("sigma_h_Pa", q.sigma_h).num("K0", q.k0)
        .num("void_ratio", q.void_ratio).num("void_ratio_hull", q.void_ratio_hull).num("void_ratio_window", q.void_ratio_window).num("relative_density", q.relative_density).num("z", q.z)
        .num("strain", q.strain).num("permeability_x_m2", q.k_x).num("permeability_y_m2", q.k_y)
        .num("hydraulic_conductivity_y_m_per_s", q.k_y * geom::Fluid{}.density * geom::Fluid{}.gravity / geom::Fluid{}.viscosity);
    return j;
  };
  Json s;
  s.str("command", "oedometer").str("softgrain_version", SOFTGRAIN_VERSION).str("config", c.source)
      .str("packing", packing).num("piston_velocity_m_per_s", c.velocity).str("stop_reason", r.stop_reason)
      .integer("steps", r.steps).num("dt_s", w.dt()).num("wall_clock_s", r.wall_seconds)
      .obj("t1", state(t1)).obj("t2", state(t2)).obj("compaction", ci)
      .num("max_inertial_number", r.max_inertial)
      .str("inertial_number", "I = (v_piston / H) d sqrt(rho / sigma_v), largest once sigma_v >= 1% of its final value")
      .num("max_penetration_during_run_m", r.max_depth_run)
      .num("energy_residual_over_piston_work", r.energy_residual)
      .obj("hold", hold_json(c, r.hold)).obj("cycle", cycle_json(c, r))
      .str("void_ratio_method", "box: e = (W H - A_solids) / A_solids, H = piston - base, soft grains at their current area")
      .obj("profile_s", profile_json(w.profile()));
  return s;
}

// --- the run: one session of it, fresh or resumed ------------------------------

// The loop state: what a checkpoint carries besides the World.
struct Progress {
  double h0 = 0;                              // [m] sample height at the start
  double next_out = 0, next_checkpoint = 0;   // [s] simulated
  double e_start = 0, pe_start = NAN;         // [J/m] total and gravity energy after step 1
  double wall_seconds = 0;                    // [s] wall clock of the earlier sessions
  Path path;
  OedometerResult r;                          // records, hold, max_depth_run, stop_reason
  std::string series;                         // timeseries.csv so far
};

constexpr int record_width = 17;  // doubles per OedometerRecord in a checkpoint's table

void put_record(const OedometerRecord& q, std::vector<double>& t) {
  t.insert(t.end(), {q.time, q.piston_y, q.height, q.strain, q.sigma_v, q.sigma_h, q.k0, q.void_ratio,
                     q.relative_density, q.void_ratio_hull, q.void_ratio_window, q.z, q.max_depth, q.inertial, q.k_x,
                     q.k_y, static_cast<double>(q.branch)});
}

OedometerRecord get_record(const double* v) {
  OedometerRecord q;
  q.time = v[0], q.piston_y = v[1], q.height = v[2], q.strain = v[3], q.sigma_v = v[4], q.sigma_h = v[5];
  q.k0 = v[6], q.void_ratio = v[7], q.relative_density = v[8], q.void_ratio_hull = v[9], q.void_ratio_window = v[10];
  q.z = v[11], q.max_depth = v[12], q.inertial = v[13], q.k_x = v[14], q.k_y = v[15];
  q.branch = static_cast<OedometerBranch>(static_cast<int>(v[16]));
  return q;
}

ProtocolState to_state(const Progress& p, const std::string& config) {
  const HoldResult& h = p.r.hold;
  ProtocolState s;
  s.protocol = "oedometer";
  s.config = config;
  s.timeseries = p.series;
  s.values = {{"initial_height", p.h0}, {"next_output_time", p.next_out}, {"next_checkpoint_time", p.next_checkpoint},
              {"energy_step1", p.e_start}, {"gravity_energy_step1", p.pe_start}, {"wall_seconds", p.wall_seconds},
              {"max_depth_run", p.r.max_depth_run}, {"stopped", p.r.stop_reason.empty() ? 0.0 : 1.0},
              {"branch", static_cast<double>(p.path.branch)}, {"hold_pending", p.path.hold_pending ? 1.0 : 0.0},
              {"cycle_pending", p.path.cycle_pending ? 1.0 : 0.0}, {"hold_error_sum", p.path.sum},
              {"hold_steps", static_cast<double>(p.path.n)}, {"hold_piston_start", p.path.y0},
              {"hold_done", h.done ? 1.0 : 0.0}, {"hold_start", h.start}, {"hold_end", h.end},
              {"hold_mean_error", h.mean_error}, {"hold_max_error", h.max_error},
              {"hold_void_ratio_start", h.e_start}, {"hold_void_ratio_end", h.e_end},
              {"hold_creep_strain", h.creep_strain}};
  for (const auto& [k, v] : accuracy_state(h.accuracy)) s.values.emplace_back("hold_accuracy_" + k, v);
  for (const OedometerRecord& q : p.r.records) put_record(q, s.table);
  s.table_width = record_width;
  return s;
}

Progress from_state(const ProtocolState& s, const std::string& file) {
  Progress p;
  try {
    p.h0 = s.value("initial_height");
    p.next_out = s.value("next_output_time");
    p.next_checkpoint = s.value("next_checkpoint_time");
    p.e_start = s.value("energy_step1");
    p.pe_start = s.value("gravity_energy_step1");
    p.wall_seconds = s.value("wall_seconds");
    p.r.max_depth_run = s.value("max_depth_run");
    if (s.value("stopped") != 0) p.r.stop_reason = "stopped";
    const double b = s.value("branch");
    if (!(b >= 0 && b <= 3)) throw std::out_of_range("protocol/branch out of range");
    p.path.branch = static_cast<OedometerBranch>(static_cast<int>(b));
    p.path.hold_pending = s.value("hold_pending") != 0;
    p.path.cycle_pending = s.value("cycle_pending") != 0;
    p.path.sum = s.value("hold_error_sum");
    p.path.n = static_cast<std::int64_t>(s.value("hold_steps"));
    p.path.y0 = s.value("hold_piston_start");
    HoldResult& h = p.r.hold;
    h.done = s.value("hold_done") != 0;
    h.start = s.value("hold_start"), h.end = s.value("hold_end");
    h.mean_error = s.value("hold_mean_error"), h.max_error = s.value("hold_max_error");
    h.e_start = s.value("hold_void_ratio_start"), h.e_end = s.value("hold_void_ratio_end");
    h.creep_strain = s.value("hold_creep_strain");
    h.accuracy = accuracy_from_state([&](const std::string& k) { return s.value("hold_accuracy_" + k); });
  } catch (const std::out_of_range& e) {
    throw InputError(file, 0, "protocol", e.what());
  }
  if (s.table_width != record_width) throw InputError(file, 0, "protocol/table", "not an oedometer record table");
  for (std::size_t k = 0; k + record_width <= s.table.size(); k += record_width)
    p.r.records.push_back(get_record(s.table.data() + k));
  p.series = s.timeseries;
  return p;
}

struct Session {
  World& w;
  const OedometerConfig& c;
  const DepositionConfig& pk;
  const Box& box;
  const RunOptions& o;
  const RunDirectory& dir;
  CheckpointStore store;
  std::string config;   // config.toml's text, stored in every checkpoint
  std::string packing;  // the packing directory the run started from
  double weight = 0;    // [N/m] sum of m g
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

std::string save_checkpoint(const Session& s, Progress p) {
  p.wall_seconds += s.wall();
  return s.store.save(s.w, to_state(p, s.config));
}

[[noreturn]] void stop_blow_up(const Session& s, const Progress& p, const Diagnosis& dg) {
  s.dir.write("timeseries.csv", p.series);  // what led up to it
  throw SimulationError(blow_up_stop_message(dg.message, s.store));
}

[[noreturn]] void stop_interrupted(const Session& s, const Progress& p) {
  const std::string path = save_checkpoint(s, p);
  s.dir.write("timeseries.csv", p.series);
  write_snapshot(s.w, s.dir.file("snapshots/t2.h5"));  // the state so far
  throw RunInterrupted(interrupted_message(s.w, path, "softgrain oedometer --resume " + s.dir.path()));
}

// The row of this step; sets the stop reason when a criterion holds.
void record(const Session& s, Progress& pr) {
  StageTimer rec(s.w.profile(), Stage::record);
  OedometerResult& r = pr.r;
  const double d = s.pk.diameter, rho = s.pk.density;
  const bool full = s.c.structure_rows || r.records.empty();
  OedometerRecord q = measure(s.w, s.box, s.c, pr.h0, d, rho, full);
  q.branch = pr.path.branch;
  if (pr.path.branch != OedometerBranch::hold) r.stop_reason = stop_reason(s.c, q);
  // No row after this one: the next is due at or after max_time.
  const bool last = !r.stop_reason.empty() || pr.next_out >= s.c.max_time;
  const bool structure = full || last;
  if (last && !full) {  // the last row of a lean series: its structure too
    const OedometerRecord f = measure(s.w, s.box, s.c, pr.h0, d, rho);
    q.void_ratio_hull = f.void_ratio_hull, q.void_ratio_window = f.void_ratio_window;
    q.relative_density = f.relative_density, q.z = f.z;
  }
  if (r.records.empty() || last) add_permeability(s.w, s.c, q);
  r.records.push_back(q);
  pr.series += csv_row(q, s.w.energy(), structure ? micro_csv_row(micromechanics(contact_network(s.w))) : micro_csv_blank());
}

void print_progress(const Session& s, const OedometerRecord& q, double& last) {
  const double el = s.wall();
  if (el - last <= 0.5) return;
  last = el;
  std::fprintf(stderr, "\roedometer: t = %.3f s  strain %.4f  sigma_v %.3g Pa  e %.4f  ", q.time, q.strain, q.sigma_v,
               q.void_ratio);
}

// Fits, branch moduli, summary and the last snapshot, from the records.
OedometerResult finish(const Session& s, Progress& pr) {
  const World& w = s.w;
  const OedometerConfig& c = s.c;
  OedometerResult& r = pr.r;
  if (pr.path.branch == OedometerBranch::hold) finish_hold(pr.path, w, s.box, r.hold, pr.h0);  // cut short by max_time
  if (r.stop_reason.empty()) r.stop_reason = "max_time";
  if (r.records.empty()) r.records.push_back(measure(w, s.box, c, pr.h0, s.pk.diameter, s.pk.density));
  const double final_sigma = r.records.back().sigma_v;
  const auto [lo, hi] = index_range(c, final_sigma);
  r.index = compaction_index(r.records, lo, hi);
  if (c.unload_at > 0) {  // the same stress range on every branch of the cycle; virgin: before the unload
    const auto first_unload = std::find_if(r.records.begin(), r.records.end(), [](const OedometerRecord& q) {
      return q.branch == OedometerBranch::unload;
    });
    r.virgin = branch_modulus({r.records.begin(), first_unload}, OedometerBranch::load, c.unload_to, c.unload_at);
    r.unload = branch_modulus(r.records, OedometerBranch::unload, c.unload_to, c.unload_at);
    r.reload = branch_modulus(r.records, OedometerBranch::reload, c.unload_to, c.unload_at);
  }
  for (const OedometerRecord& q : r.records)
    if (q.sigma_v >= 0.01 * final_sigma) r.max_inertial = std::max(r.max_inertial, q.inertial);
  const double work = w.energy().wall_work;
  r.energy_residual = std::abs(work) > 0 ? std::abs(w.energy().total() - pr.e_start) / std::abs(work) : 0;
  r.steps = w.step_count();
  write_snapshot(w, s.dir.file("snapshots/t2.h5"));
  r.wall_seconds = pr.wall_seconds + s.wall();
  s.dir.write("timeseries.csv", pr.series);
  s.dir.write("summary.json", summary_json(c, s.packing, r, w).dump() + "\n");
  return r;
}

// The step loop from wherever the World stands to a stop criterion or max_time.
OedometerResult run_loop(Session& s, Progress pr) {
  World& w = s.w;
  const OedometerConfig& c = s.c;
  const bool tty = s.o.progress && isatty(fileno(stderr));
  double last_progress = -1;
  while (w.time() < c.max_time && pr.r.stop_reason.empty()) {
    try {
      w.step();
    } catch (const std::domain_error& e) {  // an inverted soft grain
      stop_blow_up(s, pr, diagnose_inverted(w, e.what()));
    }
    if (w.step_count() == 1) pr.e_start = w.energy().total(), pr.pe_start = w.energy().gravity;
    if (const Diagnosis dg = diagnose(w, blow_up_limits(w, s.box, c, s.pk.diameter, pr.pe_start, s.weight)))
      stop_blow_up(s, pr, dg);
    pr.r.max_depth_run = std::max(pr.r.max_depth_run, w.stats().max_depth);
    follow_path(pr.path, w, s.box, c, pr.r.hold, pr.h0);
    if (w.time() >= pr.next_out) {
      pr.next_out += c.output_interval;
      record(s, pr);
      if (tty) print_progress(s, pr.r.records.back(), last_progress);
      if (!pr.r.stop_reason.empty()) break;
    }
    if (c.checkpoint_interval > 0 && w.time() >= pr.next_checkpoint) {
      pr.next_checkpoint += c.checkpoint_interval;  // first: a resume from it must not save it again
      save_checkpoint(s, pr);
    }
    // A stop request ends the run here unless it is about to end anyway.
    const bool hook = s.o.stop_after_steps > 0 && w.step_count() >= s.o.stop_after_steps;
    if ((stop_requested() || hook) && w.time() < c.max_time) stop_interrupted(s, pr);
  }
  if (tty) std::fprintf(stderr, "\n");
  save_checkpoint(s, pr);  // a longer stop.max_time can continue from here
  return finish(s, pr);
}

// [s] the hold's accuracy window (core/servo_accuracy.hpp): hold.window or
// the inertial time at the hold stress; 0 without a hold.
double hold_window(const OedometerConfig& c, const DepositionConfig& pk) {
  if (!(c.hold_stress > 0)) return 0;
  return c.hold_window > 0 ? c.hold_window : inertial_time(pk.diameter, pk.density, c.hold_stress);
}

double weight_of(const World& w) {
  double g = 0;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) g += w.bodies().mass[i] * 9.81;
  return g;
}

// The packing with the piston just above it: every session builds this.
World packed_with_piston(const std::string& packing_dir, const OedometerConfig& c, DepositionConfig& pk, Box& box) {
  World w = load_packing(packing_dir, pk);
  box = find_box(w);
  const double y_lid = top_of_grains(w) + c.gap;
  box.lid = w.add_wall({"piston", {0, y_lid}, {box.width, y_lid}, {0, -1}, {0, -c.velocity}, 1, {0, 0}});
  w.initialise();  // a fresh start from the packing: no spring history (not in final.h5)
  return w;
}

constexpr const char* packing_line = "# packing: ";


// The packing the run started from, as config.toml names it.
std::string packing_of(const std::string& config, const std::string& file) {
  const std::size_t k = config.find(std::string("\n") + packing_line);
  if (k == std::string::npos) throw InputError(file, 0, "", "names no packing: not an oedometer run directory");
  const std::size_t a = k + 1 + std::strlen(packing_line);
  return config.substr(a, config.find('\n', a) - a);
}

}  // namespace

OedometerResult run_oedometer(const OedometerConfig& c, const std::string& packing_dir, const RunOptions& o) {
  if (o.resume) return resume_oedometer(o);
  const auto t0 = std::chrono::steady_clock::now();
  DepositionConfig pk;
  Box box;
  World w = packed_with_piston(packing_dir, c, pk, box);
  RunDirectory dir(o.out_dir, o.force);
  // The packing travels with the run: --resume needs nothing outside RUN_DIR.
  fs::create_directories(dir.file("packing"));
  for (const char* f : {"config.toml", "final.h5"})
    fs::copy_file(packing_dir + "/" + f, dir.file(std::string("packing/") + f), fs::copy_options::overwrite_existing);
  const std::string config = to_toml(c) + "\n" + packing_line + fs::absolute(packing_dir).lexically_normal().string() + "\n";
  dir.write("config.toml", config);
  write_snapshot(w, dir.file("snapshots/t1.h5"));
  Session s{w, c, pk, box, o, dir, fresh_checkpoints(dir), config, packing_dir, weight_of(w), t0};
  Progress pr;
  pr.h0 = w.walls()[box.lid].a.y() - box.base;
  pr.series = csv_header();
  pr.next_checkpoint = c.checkpoint_interval;
  pr.path.hold_pending = c.hold_stress > 0;
  pr.path.cycle_pending = c.unload_at > 0;
  pr.path.window = hold_window(c, pk);
  return run_loop(s, pr);
}

OedometerResult resume_oedometer(const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!fs::is_directory(o.out_dir, ec)) throw InputError(o.out_dir, 0, "", "no such run directory to resume");
  const std::string cfg = o.out_dir + "/config.toml";
  if (!fs::is_regular_file(cfg, ec)) throw InputError(o.out_dir, 0, "", "no config.toml: not an oedometer run directory");
  const OedometerConfig c = read_oedometer_config(cfg);
  const std::string config = read_file_bytes(cfg);
  const std::string packing = packing_of(config, cfg);
  DepositionConfig pk;
  Box box;
  World w = packed_with_piston(o.out_dir + "/packing", c, pk, box);
  RunDirectory dir(o.out_dir, true);
  CheckpointStore store(dir.file("checkpoints"));
  std::vector<std::string> rejected;
  const auto [path, state] = store.restore_latest(w, rejected);
  for (const std::string& why : rejected)
    std::fprintf(stderr, "warning: checkpoint rejected: %s; using an older one\n", why.c_str());
  if (state.protocol != "oedometer")
    throw InputError(path, 0, "protocol", "a " + state.protocol + " checkpoint, not an oedometer one");
  if (config_fixed_part(state.config) != config_fixed_part(config))
    throw InputError(cfg, 0, "", "differs from the configuration of checkpoint " + path +
                                     " (only stop.max_time may change for an exact continuation)");
  Progress pr = from_state(state, path);
  pr.path.window = hold_window(c, pk);
  if (!pr.r.stop_reason.empty())
    throw InputError(o.out_dir, 0, "", "the run already met its stop criterion: nothing to resume");
  if (w.time() >= c.max_time)
    throw InputError(cfg, 0, "stop.max_time", "the run already reached t = " + std::to_string(w.time()) +
                                                  " s; raise stop.max_time in config.toml to extend it");
  Session s{w, c, pk, box, o, dir, std::move(store), config, packing, weight_of(w), t0};
  return run_loop(s, pr);
}

}  // namespace sg
