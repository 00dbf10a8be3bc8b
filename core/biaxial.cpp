#include "core/biaxial.hpp"

#include "core/blowup.hpp"
#include "core/config.hpp"
#include "core/micromechanics.hpp"
#include "core/oedometer.hpp"
#include "core/servo.hpp"
#include "core/signals.hpp"
#include "core/snapshot.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace sg {

BiaxialConfig read_biaxial_config(const std::string& path) {
  ConfigFile file(path);
  return read_biaxial_config(file);
}

BiaxialConfig read_biaxial_config(ConfigFile& file) {
  ConfigTable root = file.root();
  BiaxialConfig c;
  c.source = file.path();
  {
    ConfigTable t = root.table("consolidation");
    c.confining = t.number("confining", c.confining, Range::positive);
    c.gap = t.number("gap", c.gap, Range::non_negative);
    c.gravity = t.number("gravity", c.gravity, Range::non_negative);
    c.tolerance = t.number("tolerance", c.tolerance, Range::positive);
    if (c.tolerance >= 0.5) t.fail("tolerance", "must be < 0.5 (a relative stress error)");
    c.settle_time = t.number("settle_time", c.settle_time, Range::non_negative);
    c.consolidation_time = t.number("max_time", c.consolidation_time, Range::positive);
    t.finish();
  }
  {
    ConfigTable t = root.table("shear");
    c.strain_rate = t.number("strain_rate", c.strain_rate, Range::positive);
    c.max_strain = t.number("max_strain", c.max_strain, Range::positive);
    if (c.max_strain >= 0.6) t.fail("max_strain", "must be in (0, 0.6)");
    c.steady_from = t.number("steady_from", c.steady_from, Range::non_negative);
    if (c.steady_from >= c.max_strain) t.fail("steady_from", "must be < shear.max_strain");
    t.finish();
  }
  {
    ConfigTable t = root.table("servo");
    c.relaxation = t.number("relaxation", c.relaxation, Range::positive);
    if (c.relaxation >= 2) t.fail("relaxation", "must be in (0, 2): the gain law is unstable beyond (servo.hpp)");
    c.max_speed = t.number("max_speed", c.max_speed, Range::positive);
    c.integral_ratio = t.number("integral_ratio", c.integral_ratio, Range::non_negative);
    c.window = t.number("window", c.window, Range::non_negative);
    t.finish();
  }
  {
    ConfigTable t = root.table("contact");
    c.friction = t.number("friction", c.friction);
    c.wall_friction = t.number("wall_friction", c.wall_friction);
    t.finish();
  }
  {
    ConfigTable t = root.table("record");
    c.output_interval = t.number("output_interval", c.output_interval, Range::positive);
    t.finish();
  }
  {
    ConfigTable t = root.table("safety");
    c.max_depth_fraction = t.number("max_depth_fraction", c.max_depth_fraction, Range::positive);
    t.finish();
  }
  root.finish();
  return c;
}

std::string to_toml(const BiaxialConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# softgrain biaxial: effective configuration\n# source: " << c.source << "\n\n"
    << "[consolidation]\nconfining = " << c.confining << "  # Pa\ngap = " << c.gap << "  # m\ngravity = " << c.gravity
    << "  # m/s^2\ntolerance = " << c.tolerance << "\nsettle_time = " << c.settle_time << "  # s\nmax_time = "
    << c.consolidation_time << "  # s\n\n[shear]\nstrain_rate = " << c.strain_rate << "  # 1/s\nmax_strain = "
    << c.max_strain << "\nsteady_from = " << c.steady_from << "\n\n[servo]\nrelaxation = " << c.relaxation
    << "\nmax_speed = " << c.max_speed << "  # m/s\nintegral_ratio = " << c.integral_ratio << "\n\n[contact]\nfriction = " << c.friction
    << "  # negative: the packing's\nwall_friction = " << c.wall_friction << "\n\n[record]\noutput_interval = "
    << c.output_interval << "  # s\n\n[safety]\nmax_depth_fraction = " << c.max_depth_fraction << "\n";
  return o.str();
}

void steady_state(BiaxialResult& r, double from, double to) {
  double n = 0, s = 0, ss = 0;
  for (const BiaxialRecord& q : r.records) {
    if (q.stage != 1 || q.axial_strain < from || q.axial_strain > to) continue;
    n += 1, s += q.sin_phi, ss += q.sin_phi * q.sin_phi;
  }
  r.steady_points = static_cast<int>(n);
  if (n < 1) return;
  r.sin_phi_steady = s / n;
  r.sin_phi_steady_std = n > 1 ? std::sqrt(std::max(0.0, (ss - s * s / n) / (n - 1))) : 0;
  r.phi_steady = std::asin(std::clamp(r.sin_phi_steady, -1.0, 1.0));
}

namespace {

// The four walls by index; the sample is the rectangle between them.
struct Sample {
  int base = -1, left = -1, right = -1, top = -1;
  double width(const World& w) const { return w.walls()[right].a.x() - w.walls()[left].a.x(); }
  double height(const World& w) const { return w.walls()[top].a.y() - w.walls()[base].a.y(); }
};

int wall_named(const World& w, const std::string& name, const std::string& dir) {
  for (std::size_t k = 0; k < w.walls().size(); ++k)
    if (w.walls()[k].name == name) return static_cast<int>(k);
  throw InputError(dir + "/config.toml", 0, "--packing", "the packing has no wall named " + name);
}

// The deposition box with long walls: each wall overhangs the sample by half
// its size on both ends, so the walls stay closed at the corners while the
// sample's sides move (a side wall past the end of the base would open a gap).
Sample make_sample(World& w, const std::string& dir, double gap) {
  Sample s;
  s.base = wall_named(w, "base", dir);
  s.left = wall_named(w, "left", dir);
  s.right = wall_named(w, "right", dir);
  const double xl = w.walls()[s.left].a.x(), xr = w.walls()[s.right].a.x();
  const double yb = w.walls()[s.base].a.y(), yt = top_of_grains(w) + gap;
  const double ox = 0.5 * (xr - xl), oy = 0.5 * (yt - yb);
  std::vector<Wall>& wl = w.walls();
  wl[s.base].a = {xr + ox, yb}, wl[s.base].b = {xl - ox, yb};
  wl[s.left].a = {xl, yb - oy}, wl[s.left].b = {xl, yt + oy};
  wl[s.right].a = {xr, yt + oy}, wl[s.right].b = {xr, yb - oy};
  s.top = w.add_wall({"top", {xl - ox, yt}, {xr + ox, yt}, {0, -1}, {0, 0}, wl[s.base].material, {0, 0}});
  return s;
}

// Servo lengths follow the sample: the force of a horizontal wall spreads
// over the width, of a side wall over the height.
void update_servo_lengths(World& w, const Sample& s) {
  const double W = s.width(w), H = s.height(w);
  for (int k : {s.base, s.top}) w.walls()[k].servo.length = W;
  for (int k : {s.left, s.right}) w.walls()[k].servo.length = H;
}

void servo_on(World& w, int k, const BiaxialConfig& c) {
  WallServo& sv = w.walls()[k].servo;
  sv.active = true;
  sv.stress = c.confining;
  sv.relaxation = c.relaxation;
  sv.max_speed = c.max_speed;
  sv.integral_ratio = c.integral_ratio;
}

double stress_on(const World& w, int k, double length) {
  return -w.walls()[k].force.dot(w.walls()[k].normal) / length;
}

BiaxialRecord measure(const World& w, const Sample& s, int stage, double h0, double w0, double d, double rho) {
  BiaxialRecord r;
  r.stage = stage;
  r.time = w.time();
  r.width = s.width(w);
  r.height = s.height(w);
  if (stage == 1) {
    r.axial_strain = 1 - r.height / h0;
    r.volumetric_strain = 1 - r.width * r.height / (w0 * h0);
  }
  r.sigma_top = stress_on(w, s.top, r.width);
  r.sigma_base = stress_on(w, s.base, r.width);
  r.sigma_left = stress_on(w, s.left, r.height);
  r.sigma_right = stress_on(w, s.right, r.height);
  r.sigma_1 = 0.5 * (r.sigma_top + r.sigma_base);
  r.sigma_3 = 0.5 * (r.sigma_left + r.sigma_right);
  r.p = 0.5 * (r.sigma_1 + r.sigma_3);
  r.q = 0.5 * (r.sigma_1 - r.sigma_3);
  r.sin_phi = r.p > 0 ? r.q / r.p : 0;
  const double as = solid_area(w);
  r.void_ratio = (r.width * r.height - as) / as;
  r.max_depth = w.stats().max_depth;
  // I = (axial strain rate) d sqrt(rho / p), the rate of the platens (imposed in the shear;
  // the side walls' speed is the sample's response and jumps when a force chain buckles).
  const std::vector<Wall>& wl = w.walls();
  const double rate = std::abs(wl[s.top].velocity.y() - wl[s.base].velocity.y()) / r.height;
  r.inertial = r.p > 0 ? rate * d * std::sqrt(rho / r.p) : 0;
  return r;
}

void count_contacts(BiaxialRecord& r, const Micromechanics& m) {
  const CoordinationStats& c = m.coordination;
  r.z = c.z;
  r.contacts = c.contacts;
  r.nc_rr = c.nc_rr, r.nc_rs = c.nc_rs, r.nc_ss = c.nc_ss;
  r.single = c.single, r.multiple = c.multiple;
}

std::string csv_header() {
  return "time_s,stage,axial_strain,volumetric_strain,width_m,height_m,sigma_top_Pa,sigma_base_Pa,sigma_left_Pa,"
         "sigma_right_Pa,sigma_1_Pa,sigma_3_Pa,p_Pa,q_Pa,q_over_p,stress_ratio,phi_mobilised_deg,void_ratio,z,"
         "contacts,nc_rr,nc_rs,nc_ss,single_contacts,multiple_contact_pairs,inertial_number,max_depth_m" +
         micro_csv_header() + "\n";
}

std::string csv_row(const BiaxialRecord& r, const std::string& micro) {
  std::ostringstream o;
  o.precision(9);
  const double ratio = r.sigma_3 > 0 ? r.sigma_1 / r.sigma_3 : 0;
  o << r.time << ',' << r.stage << ',' << r.axial_strain << ',' << r.volumetric_strain << ',' << r.width << ','
    << r.height << ',' << r.sigma_top << ',' << r.sigma_base << ',' << r.sigma_left << ',' << r.sigma_right << ','
    << r.sigma_1 << ',' << r.sigma_3 << ',' << r.p << ',' << r.q << ',' << r.sin_phi << ',' << ratio << ','
    << std::asin(std::clamp(r.sin_phi, -1.0, 1.0)) * 180 / std::numbers::pi << ',' << r.void_ratio << ',' << r.z
    << ',' << r.contacts << ',' << r.nc_rr << ',' << r.nc_rs << ',' << r.nc_ss << ',' << r.single << ','
    << r.multiple << ',' << r.inertial << ',' << r.max_depth << micro << '\n';
  return o.str();
}

// The run loop's shared state: the world, the open run directory, the record.
struct Run {
  const BiaxialConfig& c;
  World& w;
  Sample s;
  const RunDirectory& dir;
  BiaxialResult& r;
  double d = 0, rho = 0;
  std::string series = csv_header();
  double next_out = 0;
  bool tty = false;
  std::chrono::steady_clock::time_point t0;
  double last_progress = -1;
};

void stop_if_blown_up(Run& run) {
  const World& w = run.w;
  BlowUpLimits l;
  l.max_depth = run.c.max_depth_fraction * run.d;
  l.lo = Vec2(w.walls()[run.s.left].a.x() - run.d, w.walls()[run.s.base].a.y() - run.d);
  l.hi = Vec2(w.walls()[run.s.right].a.x() + run.d, w.walls()[run.s.top].a.y() + run.d);
  const Diagnosis dg = diagnose(w, l);  // no energy check: servo work is not in the balance exactly
  if (!dg) return;
  run.dir.write("timeseries.csv", run.series);
  throw SimulationError(dg.message + "; timeseries.csv written (the biaxial keeps no checkpoint: rerun it)");
}

// One step with its checks; appends a timeseries row at the output interval.
void advance(Run& run, int stage) {
  World& w = run.w;
  update_servo_lengths(w, run.s);
  try {
    w.step();
  } catch (const std::domain_error& e) {  // an inverted soft grain
    run.dir.write("timeseries.csv", run.series);
    throw SimulationError(diagnose_inverted(w, e.what()).message);
  }
  stop_if_blown_up(run);
  if (stop_requested()) {
    run.dir.write("timeseries.csv", run.series);
    write_snapshot(w, run.dir.file("snapshots/t2.h5"));
    throw RunInterrupted("interrupted at step " + std::to_string(w.step_count()) + " (t = " +
                         std::to_string(w.time()) + " s); timeseries.csv and snapshots/t2.h5 hold the run so far "
                         "(the biaxial keeps no checkpoint: rerun it to finish)");
  }
  run.r.max_depth_run = std::max(run.r.max_depth_run, w.stats().max_depth);
  if (w.time() < run.next_out) return;
  run.next_out += run.c.output_interval;
  StageTimer rec(w.profile(), Stage::record);
  BiaxialRecord q = measure(w, run.s, stage, run.r.h0, run.r.w0, run.d, run.rho);
  const Micromechanics m = micromechanics(contact_network(w));
  count_contacts(q, m);
  run.r.records.push_back(q);
  run.series += csv_row(q, micro_csv_row(m));
  if (run.tty) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - run.t0).count();
    if (el - run.last_progress > 0.5) {
      run.last_progress = el;
      std::fprintf(stderr, "\rbiaxial: %s t = %.3f s  eps_a %.4f  sigma_1 %.3g  sigma_3 %.3g Pa  ",
                   stage == 0 ? "consolidation" : "shear", q.time, q.axial_strain, q.sigma_1, q.sigma_3);
    }
  }
}

// Isotropic consolidation: every wall in servo until all four stresses are
// within the tolerance at every step for settle_time.
void consolidate(Run& run) {
  World& w = run.w;
  for (int k : {run.s.base, run.s.left, run.s.right, run.s.top}) servo_on(w, k, run.c);
  double held_since = -1;
  while (true) {
    advance(run, 0);
    const double W = run.s.width(w), H = run.s.height(w);
    bool ok = true;
    for (auto [k, len] : {std::pair{run.s.base, W}, {run.s.top, W}, {run.s.left, H}, {run.s.right, H}})
      ok = ok && std::abs(stress_on(w, k, len) / run.c.confining - 1) < run.c.tolerance;
    if (!ok) held_since = -1;
    else if (held_since < 0) held_since = w.time();
    if (ok && w.time() - held_since >= run.c.settle_time) break;
    if (w.time() > run.c.consolidation_time) {
      run.dir.write("timeseries.csv", run.series);
      throw SimulationError("consolidation did not hold every wall within " + std::to_string(run.c.tolerance) +
                            " of " + std::to_string(run.c.confining) + " Pa for " + std::to_string(run.c.settle_time) +
                            " s by consolidation.max_time = " + std::to_string(run.c.consolidation_time) +
                            " s; timeseries.csv written (raise consolidation.max_time, servo.max_speed or "
                            "consolidation.tolerance)");
    }
  }
  run.r.consolidation_end = w.time();
}

// Axial compression: top and base at constant speed, the sides in servo.
void shear(Run& run) {
  World& w = run.w;
  BiaxialResult& r = run.r;
  r.h0 = run.s.height(w);
  r.w0 = run.s.width(w);
  r.e0 = (r.w0 * r.h0 - solid_area(w)) / solid_area(w);
  const double v = 0.5 * run.c.strain_rate * r.h0;  // [m/s] each platen
  for (int k : {run.s.base, run.s.top}) {
    w.walls()[k].servo.active = false;
    w.walls()[k].velocity = v * w.walls()[k].normal;
  }
  run.next_out = w.time();  // the first shear row at the start
  double sum = 0;
  std::int64_t steps = 0, capped = 0;
  const double window = run.c.window > 0 ? run.c.window : inertial_time(run.d, run.rho, run.c.confining);
  r.left_accuracy = r.right_accuracy = servo_accuracy(window, w.dt());
  while (1 - run.s.height(w) / r.h0 < run.c.max_strain) {
    advance(run, 1);
    const double H = run.s.height(w);
    const double sl = stress_on(w, run.s.left, H) / run.c.confining - 1;
    const double sr = stress_on(w, run.s.right, H) / run.c.confining - 1;
    sum += 0.5 * (sl + sr);
    r.lateral_max_error = std::max({r.lateral_max_error, std::abs(sl), std::abs(sr)});
    add_step(r.left_accuracy, sl);
    add_step(r.right_accuracy, sr);
    capped += w.walls()[run.s.left].servo.capped || w.walls()[run.s.right].servo.capped;
    ++steps;
  }
  r.lateral_mean_error = steps > 0 ? sum / steps : 0;
  r.capped_fraction = steps > 0 ? static_cast<double>(capped) / steps : 0;
  r.stop_reason = "max_strain";
}

void summarise(BiaxialResult& r, const BiaxialConfig& c) {
  steady_state(r, c.steady_from, c.max_strain);
  for (const BiaxialRecord& q : r.records) {
    if (q.stage != 1) continue;
    r.max_inertial = std::max(r.max_inertial, q.inertial);
    const double phi = std::asin(std::clamp(q.sin_phi, -1.0, 1.0));
    if (phi > r.phi_peak) r.phi_peak = phi, r.peak_strain = q.axial_strain;
    r.volumetric_strain_end = q.volumetric_strain;
  }
}

Json summary_json(const BiaxialConfig& c, const std::string& packing, const DepositionConfig& pk,
                  const BiaxialResult& r, const World& w) {
  const double deg = 180 / std::numbers::pi;
  const BiaxialRecord& t2 = r.records.back();
  Json ss, peak, servo, contacts, start;
  ss.num("phi_deg", r.phi_steady * deg).num("sin_phi", r.sin_phi_steady).num("sin_phi_std", r.sin_phi_steady_std)
      .integer("points", r.steady_points).num("strain_from", c.steady_from).num("strain_to", c.max_strain)
      .str("definition", "sin(phi) = (s1 - s3) / (s1 + s3) per record, mean over the records with axial strain in "
                         "[strain_from, strain_to]; phi = asin(mean)");
  peak.num("phi_deg", r.phi_peak * deg).num("axial_strain", r.peak_strain)
      .str("definition", "largest phi of the shear records (unsmoothed)");
  servo.num("relaxation", c.relaxation).num("max_speed_m_per_s", c.max_speed).num("integral_ratio", c.integral_ratio)
      .num("lateral_mean_error", r.lateral_mean_error).num("lateral_max_error", r.lateral_max_error)
      .num("capped_fraction", r.capped_fraction)
      .str("definition", "every shear step: mean of sigma_3 / confining - 1 (time average), largest "
                         "|sigma_side / confining - 1| of either side wall, share of steps at the speed cap")
      .obj("left_accuracy", accuracy_json(r.left_accuracy))
      .obj("right_accuracy", accuracy_json(r.right_accuracy));
  contacts.integer("contacts", t2.contacts).integer("rr", t2.nc_rr).integer("rs", t2.nc_rs).integer("ss", t2.nc_ss)
      .integer("single", t2.single).integer("multiple", t2.multiple).num("z", t2.z);
  start.num("height_m", r.h0).num("width_m", r.w0).num("void_ratio", r.e0).num("time_s", r.consolidation_end);
  Json s;
  s.str("command", "biaxial").str("softgrain_version", SOFTGRAIN_VERSION).str("config", c.source)
      .str("packing", packing).num("confining_Pa", c.confining).num("strain_rate_per_s", c.strain_rate)
      .num("friction", pk.grain.mu).num("wall_friction", pk.wall.mu).num("gravity_m_per_s2", c.gravity)
      .str("stop_reason", r.stop_reason).integer("steps", r.steps).num("dt_s", w.dt())
      .num("wall_clock_s", r.wall_seconds).obj("consolidated", start).obj("steady_state", ss).obj("peak", peak)
      .num("volumetric_strain_end", r.volumetric_strain_end).num("max_inertial_number", r.max_inertial)
      .str("inertial_number", "I = (|v_top - v_base| / H) d sqrt(rho / p), largest in the shear")
      .num("max_penetration_during_run_m", r.max_depth_run).obj("servo", servo).obj("contacts_end", contacts)
      .obj("profile_s", profile_json(w.profile()));
  return s;
}

}  // namespace

BiaxialResult run_biaxial(const BiaxialConfig& c, const std::string& packing_dir, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  DepositionConfig pk;
  World w = load_packing(packing_dir, pk, [&c](DepositionConfig& p) {
    p.gravity = c.gravity;
    if (c.friction >= 0) p.grain.mu = c.friction;
    if (c.wall_friction >= 0) p.wall.mu = c.wall_friction;
  });
  const Sample s = make_sample(w, packing_dir, c.gap);
  w.initialise();  // a fresh start from the packing with the top platen: no spring history
  RunDirectory dir(o.out_dir, o.force);
  dir.write("config.toml", to_toml(c));
  write_snapshot(w, dir.file("snapshots/t1.h5"));
  BiaxialResult r;
  Run run{c, w, s, dir, r, pk.diameter, pk.density, csv_header(), 0, false, t0, -1};
  run.tty = o.progress && isatty(fileno(stderr));
  run.t0 = t0;
  consolidate(run);
  write_snapshot(w, dir.file("snapshots/consolidated.h5"));
  shear(run);
  if (run.tty) std::fprintf(stderr, "\n");
  summarise(r, c);
  r.steps = w.step_count();
  write_snapshot(w, dir.file("snapshots/t2.h5"));
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dir.write("timeseries.csv", run.series);
  dir.write("summary.json", summary_json(c, packing_dir, pk, r, w).dump() + "\n");
  return r;
}

}  // namespace sg
