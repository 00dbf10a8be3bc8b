#include "core/oedometer.hpp"

#include "core/blowup.hpp"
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
#include <filesystem>
#include <limits>
#include <sstream>

namespace sg {
namespace fs = std::filesystem;

OedometerConfig read_oedometer_config(const std::string& path) {
  ConfigFile file(path);
  return read_oedometer_config(file);
}

OedometerConfig read_oedometer_config(ConfigFile& file) {
  const std::string& path = file.path();
  ConfigTable root = file.root();
  OedometerConfig c;
  c.source = path;
  {
    ConfigTable t = root.table("piston");
    c.velocity = t.number("velocity", c.velocity, Range::positive);
    c.gap = t.number("gap", c.gap, Range::non_negative);
    t.finish();
  }
  {
    ConfigTable t = root.table("stop");
    c.e_min = t.number("e_min", c.e_min, Range::non_negative);
    c.e_max = t.number("e_max", c.e_max, Range::non_negative);
    if ((c.e_min > 0 || c.e_max > 0) && !(c.e_max > c.e_min))
      t.fail("e_max", "must be > e_min (both from a sweep), or leave both out");
    c.relative_density = t.number("relative_density", c.relative_density, Range::fraction);
    c.measure = t.string("measure", c.measure);
    if (c.measure != "hull" && c.measure != "window") t.fail("measure", "must be \"hull\" or \"window\"");
    c.max_stress = t.number("max_stress", c.max_stress, Range::non_negative);
    c.max_strain = t.number("max_strain", c.max_strain, Range::fraction);
    if (c.max_strain <= 0 || c.max_strain >= 0.9) t.fail("max_strain", "must be in (0, 0.9)");
    c.max_time = t.number("max_time", c.max_time, Range::positive);
    t.finish();
  }
  {
    ConfigTable t = root.table("record");
    c.output_interval = t.number("output_interval", c.output_interval, Range::positive);
    c.permeability_px_per_d50 = t.number("permeability_px_per_d50", c.permeability_px_per_d50, Range::non_negative);
    if (c.permeability_px_per_d50 > 0 && (c.permeability_px_per_d50 < 8 || c.permeability_px_per_d50 > 2000))
      t.fail("permeability_px_per_d50", "must be 0 (off) or between 8 and 2000 px per d50");
    c.permeability_grain_scale = t.number("permeability_grain_scale", c.permeability_grain_scale, Range::positive);
    if (c.permeability_grain_scale > 1) t.fail("permeability_grain_scale", "must be in (0, 1]");
    t.finish();
  }
  {
    ConfigTable t = root.table("index");
    c.index_stress_min = t.number("stress_min", c.index_stress_min, Range::non_negative);
    c.index_stress_max = t.number("stress_max", c.index_stress_max, Range::non_negative);
    if (c.index_stress_max > 0 && !(c.index_stress_max > c.index_stress_min))
      t.fail("stress_max", "must be > stress_min");
    t.finish();
  }
  {
    ConfigTable t = root.table("safety");
    c.max_depth_fraction = t.number("max_depth_fraction", c.max_depth_fraction, Range::positive);
    t.finish();
  }
  {
    ConfigTable t = root.table("hold");
    c.hold_stress = t.number("stress", c.hold_stress, Range::non_negative);
    c.hold_duration = t.number("duration", c.hold_duration, Range::positive);
    c.hold_relaxation = t.number("relaxation", c.hold_relaxation, Range::positive);
    if (c.hold_relaxation >= 2) t.fail("relaxation", "must be in (0, 2): the gain law is unstable beyond (servo.hpp)");
    c.hold_integral_ratio = t.number("integral_ratio", c.hold_integral_ratio, Range::non_negative);
    c.hold_window = t.number("window", c.hold_window, Range::non_negative);
    if (c.max_stress > 0 && c.hold_stress > c.max_stress) t.fail("stress", "must be <= stop.max_stress");
    t.finish();
  }
  {
    ConfigTable t = root.table("cycle");
    c.unload_at = t.number("unload_at", c.unload_at, Range::non_negative);
    c.unload_to = t.number("unload_to", c.unload_to, Range::non_negative);
    if (c.unload_at > 0 && !(c.unload_to < c.unload_at)) t.fail("unload_to", "must be < cycle.unload_at");
    if (c.unload_at > 0 && c.max_stress > 0 && c.unload_at >= c.max_stress)
      t.fail("unload_at", "must be < stop.max_stress (the run would stop before the cycle)");
    t.finish();
  }
  root.finish();
  return c;
}

const char* branch_name(OedometerBranch b) {
  switch (b) {
    case OedometerBranch::load: return "load";
    case OedometerBranch::hold: return "hold";
    case OedometerBranch::unload: return "unload";
    case OedometerBranch::reload: return "reload";
  }
  return "?";
}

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

std::string to_toml(const OedometerConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# softgrain oedometer: effective configuration\n# source: " << c.source << "\n\n"
    << "[piston]\nvelocity = " << c.velocity << "  # m/s\ngap = " << c.gap << "  # m\n\n"
    << "[stop]\ne_min = " << c.e_min << "\ne_max = " << c.e_max << "\nrelative_density = " << c.relative_density << "\nmeasure = \"" << c.measure << '"'
    << "\nmax_stress = " << c.max_stress << "  # Pa\nmax_strain = " << c.max_strain << "\nmax_time = " << c.max_time
    << "  # s\n\n[record]\noutput_interval = " << c.output_interval << "  # s\npermeability_px_per_d50 = "
    << c.permeability_px_per_d50 << "\npermeability_grain_scale = " << c.permeability_grain_scale << "\n\n"
    << "[index]\nstress_min = " << c.index_stress_min << "  # Pa\nstress_max = " << c.index_stress_max
    << "  # Pa\n\n[safety]\nmax_depth_fraction = " << c.max_depth_fraction << "\n\n[hold]\nstress = " << c.hold_stress
    << "  # Pa, 0: off\nduration = " << c.hold_duration << "  # s\nrelaxation = " << c.hold_relaxation << "\nintegral_ratio = " << c.hold_integral_ratio
    << "\nwindow = " << c.hold_window << "  # s, 0: inertial time"
    << "\n\n[cycle]\nunload_at = " << c.unload_at << "  # Pa, 0: off\nunload_to = " << c.unload_to << "  # Pa\n";
  return o.str();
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

OedometerRecord measure(const World& w, const Box& box, const OedometerConfig& c, double h0, double d,
                        double rho) {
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
  const VoidRatio vr = void_ratio(w, d);
  r.void_ratio_hull = vr.hull;
  r.void_ratio_window = vr.window;
  const double e_rd = c.measure == "window" ? vr.window : vr.hull;
  r.relative_density = c.e_max > c.e_min ? (c.e_max - e_rd) / (c.e_max - c.e_min)
                                          : std::numeric_limits<double>::quiet_NaN();
  r.z = coordination(w).z;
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

void stop_if_blown_up(const Diagnosis& dg, const RunDirectory& dir, const std::string& series) {
  if (!dg) return;
  dir.write("timeseries.csv", series);  // what led up to it
  throw SimulationError(dg.message + "; timeseries.csv written (the oedometer keeps no checkpoint: rerun it)");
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

}  // namespace

OedometerResult run_oedometer(const OedometerConfig& c, const std::string& packing_dir, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  DepositionConfig pk;
  World w = load_packing(packing_dir, pk);
  Box box = find_box(w);
  const double d = pk.diameter;
  const double y_lid = top_of_grains(w) + c.gap;
  box.lid = w.add_wall({"piston", {0, y_lid}, {box.width, y_lid}, {0, -1}, {0, -c.velocity}, 1, {0, 0}});
  w.initialise();  // a fresh start from the packing: no spring history (not in final.h5)
  RunDirectory dir(o.out_dir, o.force);
  dir.write("config.toml", to_toml(c));
  write_snapshot(w, dir.file("snapshots/t1.h5"));
  const double h0 = y_lid - box.base;
  OedometerResult r;
  std::string series = csv_header();
  double next_out = 0, e_start = 0;
  const bool tty = o.progress && isatty(fileno(stderr));
  double last_progress = -1;
  double pe_start = NAN, weight = 0;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) weight += w.bodies().mass[i] * 9.81;
  Path path;
  path.hold_pending = c.hold_stress > 0;
  path.cycle_pending = c.unload_at > 0;
  if (c.hold_stress > 0) path.window = c.hold_window > 0 ? c.hold_window : inertial_time(d, pk.density, c.hold_stress);
  while (w.time() < c.max_time) {
    try {
      w.step();
    } catch (const std::domain_error& e) {  // an inverted soft grain
      stop_if_blown_up(diagnose_inverted(w, e.what()), dir, series);
    }
    if (w.step_count() == 1) e_start = w.energy().total(), pe_start = w.energy().gravity;
    stop_if_blown_up(diagnose(w, blow_up_limits(w, box, c, d, pe_start, weight)), dir, series);
    if (stop_requested()) {  // SIGINT/SIGTERM: the record so far, then exit 5 (apps/main.cpp)
      dir.write("timeseries.csv", series);
      write_snapshot(w, dir.file("snapshots/t2.h5"));
      throw RunInterrupted("interrupted at step " + std::to_string(w.step_count()) + " (t = " +
                           std::to_string(w.time()) + " s); timeseries.csv and snapshots/t2.h5 hold the run so far "
                           "(the oedometer keeps no checkpoint: rerun it to finish)");
    }
    r.max_depth_run = std::max(r.max_depth_run, w.stats().max_depth);
    follow_path(path, w, box, c, r.hold, h0);
    if (w.time() < next_out) continue;
    next_out += c.output_interval;
    StageTimer rec(w.profile(), Stage::record);
    OedometerRecord q = measure(w, box, c, h0, d, pk.density);
    q.branch = path.branch;
    if (path.branch != OedometerBranch::hold) r.stop_reason = stop_reason(c, q);
    // No row after this one: the next is due at or after max_time.
    const bool last = !r.stop_reason.empty() || next_out >= c.max_time;
    if (r.records.empty() || last) add_permeability(w, c, q);
    r.records.push_back(q);
    series += csv_row(q, w.energy(), micro_csv_row(micromechanics(contact_network(w))));
    if (tty) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (el - last_progress > 0.5) {
        last_progress = el;
        std::fprintf(stderr, "\roedometer: t = %.3f s  strain %.4f  sigma_v %.3g Pa  e %.4f  ", q.time, q.strain,
                     q.sigma_v, q.void_ratio);
      }
    }
    if (!r.stop_reason.empty()) break;
  }
  if (tty) std::fprintf(stderr, "\n");
  if (path.branch == OedometerBranch::hold) finish_hold(path, w, box, r.hold, h0);  // cut short by max_time
  if (r.stop_reason.empty()) r.stop_reason = "max_time";
  if (r.records.empty()) r.records.push_back(measure(w, box, c, h0, d, pk.density));
  const double final_sigma = r.records.back().sigma_v;
  const double lo = c.index_stress_max > 0 ? c.index_stress_min : final_sigma / 100;
  const double hi = c.index_stress_max > 0 ? c.index_stress_max : final_sigma;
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
  r.energy_residual = std::abs(work) > 0 ? std::abs(w.energy().total() - e_start) / std::abs(work) : 0;
  r.steps = w.step_count();
  write_snapshot(w, dir.file("snapshots/t2.h5"));
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dir.write("timeseries.csv", series);
  dir.write("summary.json", summary_json(c, packing_dir, r, w).dump() + "\n");
  return r;
}

}  // namespace sg
