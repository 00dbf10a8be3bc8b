#include "core/deposition.hpp"

#include "core/config.hpp"
#include "core/micromechanics.hpp"
#include "core/run_output.hpp"
#include "core/snapshot.hpp"
#include "core/state_hash.hpp"
#include "geometry/shape_io.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>

#ifndef SOFTGRAIN_DATA_DIR
#define SOFTGRAIN_DATA_DIR "data"
#endif

namespace sg {
namespace fs = std::filesystem;

std::vector<std::string> default_shape_files() {
  std::vector<std::string> v;
  for (int i = 1; i <= 4; ++i) v.push_back(std::string(SOFTGRAIN_DATA_DIR) + "/shapes/angular_" + std::to_string(i) + ".toml");
  return v;
}

namespace {
// Reads kn, kt, mu, damping_ratio of one table (the caller finishes it).
ContactParams read_contact(ConfigTable& t, const ContactParams& def) {
  ContactParams p;
  p.kn = t.number("kn", def.kn, Range::positive);
  p.kt = t.number("kt", def.kt, Range::non_negative);
  p.mu = t.number("mu", def.mu, Range::non_negative);
  p.damping_ratio = t.number("damping_ratio", def.damping_ratio, Range::non_negative);
  if (p.damping_ratio >= 1) t.fail("damping_ratio", "must be < 1 (underdamped contacts), got " + std::to_string(p.damping_ratio));
  return p;
}
}  // namespace

DepositionConfig read_deposition_config(const std::string& path) {
  ConfigFile file(path);
  ConfigTable root = file.root();
  DepositionConfig c;
  c.source = path;
  {
    ConfigTable t = root.table("run");
    c.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0));
    c.max_time = t.number("max_time", c.max_time, Range::positive);
    c.output_interval = t.number("output_interval", c.output_interval, Range::positive);
    c.snapshot_interval = t.number("snapshot_interval", c.snapshot_interval, Range::non_negative);
    c.check_interval = t.number("check_interval", c.check_interval, Range::positive);
    t.finish();
  }
  {
    ConfigTable t = root.table("box");
    c.box_width = t.number("width", c.box_width, Range::positive);
    c.box_height = t.number("height", c.box_height, Range::positive);
    t.finish();
  }
  {
    ConfigTable t = root.table("grains");
    c.count = static_cast<int>(t.integer("count", c.count, 1));
    const fs::path base = fs::path(path).parent_path();
    for (const std::string& s : t.strings("shapes", {})) {
      const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : base / s;
      if (!fs::exists(p)) t.fail("shapes", "shape file not found: " + p.string());
      c.shapes.push_back(p.string());
    }
    c.diameter = t.number("diameter", c.diameter, Range::positive);
    c.disk_fraction = t.number("disk_fraction", c.disk_fraction, Range::fraction);
    c.spacing = t.number("spacing", c.spacing, Range::positive);
    c.density = t.number("density", c.density, Range::positive);
    c.soft_fraction = t.number("soft_fraction", c.soft_fraction, Range::fraction);
    if (c.disk_fraction + c.soft_fraction > 1)
      t.fail("soft_fraction", "disk_fraction + soft_fraction must be <= 1");
    ConfigTable s = t.table("soft");
    c.soft.E = s.number("E", c.soft.E, Range::positive);
    c.soft.nu = s.number("nu", c.soft.nu);
    if (!(c.soft.nu > -1 && c.soft.nu < 0.5)) s.fail("nu", "must be in (-1, 0.5) (0.5 is incompressible)");
    c.soft.density = s.number("density", c.soft.density, Range::positive);
    c.soft_node_spacing = s.number("node_spacing", c.soft_node_spacing, Range::positive);
    if (c.soft_node_spacing > 0.25 * c.diameter)
      s.fail("node_spacing", "must be <= diameter / 4 (" + std::to_string(0.25 * c.diameter) +
                                 " m) so the grain has enough nodes");
    c.soft_damping = s.number("damping", c.soft_damping, Range::non_negative);
    c.mass_scaling = s.number("mass_scaling", c.mass_scaling, Range::positive);
    if (c.mass_scaling < 1) s.fail("mass_scaling", "must be >= 1");
    s.finish();
    t.finish();
  }
  {
    ConfigTable t = root.table("contact");
    c.node_spacing = t.number("node_spacing", c.node_spacing, Range::positive);
    c.disk_contact_length = t.number("disk_contact_length", c.disk_contact_length, Range::non_negative);
    c.grain = read_contact(t, c.grain);
    // The wall defaults follow the grain values, except friction (seed 001: 0.01).
    ContactParams wall_def = c.grain;
    wall_def.mu = c.wall.mu;
    ConfigTable wt = t.table("wall");
    c.wall = read_contact(wt, wall_def);
    wt.finish();
    t.finish();
  }
  c.gravity = [&] { ConfigTable t = root.table("gravity"); double g = t.number("g", c.gravity, Range::non_negative); t.finish(); return g; }();
  {
    ConfigTable t = root.table("time");
    c.dt_safety = t.number("safety", c.dt_safety, Range::positive);
    if (c.dt_safety > 1) t.fail("safety", "must be <= 1 (a fraction of the stable bound)");
    c.dt = t.number("dt", c.dt, Range::non_negative);
    t.finish();
  }
  {
    ConfigTable t = root.table("equilibrium");
    c.kinetic_ratio = t.number("kinetic_ratio", c.kinetic_ratio, Range::positive);
    c.unbalanced_ratio = t.number("unbalanced_ratio", c.unbalanced_ratio, Range::positive);
    c.min_time = t.number("min_time", c.min_time, Range::non_negative);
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

std::string to_toml(const DepositionConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# softgrain deposit: effective configuration (every key, defaults filled in)\n"
    << "# source: " << c.source << "\n\n"
    << "[run]\nseed = " << c.seed << "\nmax_time = " << c.max_time << "  # s\noutput_interval = "
    << c.output_interval << "  # s\nsnapshot_interval = " << c.snapshot_interval
    << "  # s\ncheck_interval = " << c.check_interval << "  # s\n\n"
    << "[box]\nwidth = " << c.box_width << "  # m\nheight = " << c.box_height << "  # m\n\n"
    << "[grains]\ncount = " << c.count << "\nshapes = [";
  const std::vector<std::string> shapes = c.shapes.empty() ? default_shape_files() : c.shapes;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    o << (i ? ", " : "") << '"' << fs::absolute(shapes[i]).string() << '"';
  o << "]\ndiameter = " << c.diameter << "  # m\ndisk_fraction = " << c.disk_fraction
    << "\nspacing = " << c.spacing << "\ndensity = " << c.density << "  # kg/m^3\nsoft_fraction = "
    << c.soft_fraction << "\n\n[grains.soft]\nE = " << c.soft.E << "  # Pa\nnu = " << c.soft.nu
    << "\ndensity = " << c.soft.density << "  # kg/m^3\nnode_spacing = " << c.soft_node_spacing
    << "  # m\ndamping = " << c.soft_damping << "  # 1/s\nmass_scaling = " << c.mass_scaling << "\n\n"
    << "[contact]\nkn = " << c.grain.kn << "  # Pa/m\nkt = " << c.grain.kt << "  # Pa/m\nmu = "
    << c.grain.mu << "\ndamping_ratio = " << c.grain.damping_ratio << "\nnode_spacing = "
    << c.node_spacing << "  # m\ndisk_contact_length = " << c.disk_contact_length << "  # m\n\n"
    << "[contact.wall]\nkn = " << c.wall.kn << "\nkt = " << c.wall.kt << "\nmu = " << c.wall.mu
    << "\ndamping_ratio = " << c.wall.damping_ratio << "\n\n"
    << "[gravity]\ng = " << c.gravity << "  # m/s^2\n\n"
    << "[time]\nsafety = " << c.dt_safety << "\ndt = " << c.dt << "  # s, 0 = from the stable bound\n\n"
    << "[equilibrium]\nkinetic_ratio = " << c.kinetic_ratio << "\nunbalanced_ratio = "
    << c.unbalanced_ratio << "\nmin_time = " << c.min_time << "  # s\n\n"
    << "[safety]\nmax_depth_fraction = " << c.max_depth_fraction << "\n";
  return o.str();
}

namespace {
// Platform-independent uniform draw in [0, 1) (std distributions are not).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

geom::Contour scaled_outline(const std::string& file, double d) {
  geom::Contour o = geom::read_shape_file(file).outline;
  const double d_eq = std::sqrt(4 * geom::polygon_props(o).area / std::numbers::pi);
  for (geom::Vec2& v : o) v *= d / d_eq;
  return o;
}

void fail_key(const DepositionConfig& c, const std::string& key, const std::string& what) {
  throw InputError(c.source, 0, key, what);
}
}  // namespace

World build_deposition(const DepositionConfig& c) {
  WorldSettings ws;
  ws.gravity = Vec2(0, -c.gravity);
  ws.dt_safety = c.dt_safety;
  ws.dt = c.dt;
  ws.node_spacing = c.node_spacing;
  ws.disk_contact_length = c.disk_contact_length;
  ws.soft_damping = c.soft_damping;
  ws.mass_scaling = c.mass_scaling;
  World w(ws);
  const int grain_mat = w.add_material({"grain", c.density});
  const int wall_mat = w.add_material({"wall", 7850});
  w.set_contact(grain_mat, grain_mat, c.grain);
  w.set_contact(grain_mat, wall_mat, c.wall);
  w.set_contact(wall_mat, wall_mat, c.wall);
  std::vector<int> shapes;
  if (c.disk_fraction + c.soft_fraction < 1)  // no angular grains: no outlines needed
    for (const std::string& f : c.shapes.empty() ? default_shape_files() : c.shapes)
      shapes.push_back(w.add_polygon_shape(fs::path(f).stem().string(), scaled_outline(f, c.diameter)));
  const int disk = w.add_disk_shape(0.5 * c.diameter);
  const int n_soft = static_cast<int>(std::lround(c.soft_fraction * c.count));
  int soft = -1;
  if (n_soft > 0) {
    // The disc outline is a polygon with chords of the node spacing (its
    // vertices are the ring nodes).
    const int sides = std::max(12, static_cast<int>(std::ceil(std::numbers::pi * c.diameter / c.soft_node_spacing)));
    try {
      soft = w.add_soft_shape("rubber", geom::circle_polygon(0.5 * c.diameter, sides), c.soft,
                              mf::SoftSettings{c.soft_node_spacing});
    } catch (const std::exception& e) {
      fail_key(c, "grains.soft.node_spacing", e.what());
    }
  }
  double r_c = 0.5 * c.diameter;
  for (int s : shapes) r_c = std::max(r_c, w.shapes()[s].bound_radius);
  // Grid: pitch from the circumscribed circle so no orientation can overlap.
  const double pitch = c.spacing * 2 * r_c;
  const int cols = static_cast<int>(std::floor(c.box_width / pitch));
  if (cols < 1) fail_key(c, "box.width", "narrower than one grid pitch (" + std::to_string(pitch) + " m)");
  const int rows = (c.count + cols - 1) / cols;
  if (rows * pitch > c.box_height)
    fail_key(c, "box.height", std::to_string(c.count) + " grains need " + std::to_string(rows) +
                                  " rows of " + std::to_string(pitch) + " m = " +
                                  std::to_string(rows * pitch) + " m of wall height");
  w.add_wall({"base", {c.box_width, 0}, {0, 0}, {0, 1}, {0, 0}, wall_mat, {0, 0}});
  w.add_wall({"left", {0, 0}, {0, c.box_height}, {1, 0}, {0, 0}, wall_mat, {0, 0}});
  w.add_wall({"right", {c.box_width, c.box_height}, {c.box_width, 0}, {-1, 0}, {0, 0}, wall_mat, {0, 0}});
  // Exactly round(f N) disks and soft grains, placed at random (Fisher-Yates
  // on the slots; 1 = disk, 2 = soft).
  std::mt19937_64 rng(c.seed);
  std::vector<int> kind(c.count, 0);
  const int n_disk = static_cast<int>(std::lround(c.disk_fraction * c.count));
  for (int i = 0; i < n_disk; ++i) kind[i] = 1;
  for (int i = n_disk; i < std::min(c.count, n_disk + n_soft); ++i) kind[i] = 2;
  for (int i = c.count - 1; i > 0; --i) std::swap(kind[i], kind[static_cast<int>(uniform(rng) * (i + 1))]);
  const double x0 = 0.5 * (c.box_width - cols * pitch) + 0.5 * pitch;
  for (int i = 0; i < c.count; ++i) {
    const Vec2 x(x0 + (i % cols) * pitch, 0.5 * pitch + (i / cols) * pitch);
    const double theta = 2 * std::numbers::pi * uniform(rng);
    if (kind[i] == 2) {
      w.add_soft_body(soft, grain_mat, x, theta);
      continue;
    }
    const int s = kind[i] == 1 ? disk : shapes[static_cast<int>(uniform(rng) * shapes.size())];
    w.add_body(s, grain_mat, x, theta);
  }
  w.initialise();
  w.detect_contacts();
  for (const PairState& p : w.pairs())
    if (!p.points.empty()) {
      if (p.id.b >= 0)
        fail_key(c, "grains.spacing", "grains " + std::to_string(p.id.a) + " and " + std::to_string(p.id.b) + " overlap at the start");
      fail_key(c, "box.width", "grain " + std::to_string(p.id.a) + " overlaps a wall at the start");
    }
  return w;
}

namespace {
struct Monitor {
  double ke_ratio = 0, ufr = 0;
};

// Energy scale of the kinetic criterion: total m g d [J/m] (constant).
double kinetic_scale(const World& w, double d) {
  double m = 0;
  for (double mi : w.bodies().mass) m += mi;
  return m * w.settings().gravity.norm() * d;
}

// kinetic ratio = (KE / N) / (mean m g d) = KE / (total m g d).
Monitor equilibrium_measures(const World& w, double scale) {
  Monitor mo;
  mo.ke_ratio = scale > 0 ? w.energy().kinetic / scale : 0;
  mo.ufr = w.stats().unbalanced_ratio;
  return mo;
}

void check_blow_up(const World& w, const DepositionConfig& c, double& max_depth_run) {
  const Bodies& b = w.bodies();
  max_depth_run = std::max(max_depth_run, w.stats().max_depth);
  std::ostringstream why;
  why.precision(6);
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!std::isfinite(b.x[i].x()) || !std::isfinite(b.x[i].y()) || !std::isfinite(b.theta[i])) {
      why << "body " << i << " has a non-finite position";
      break;
    }
    const Vec2 x = b.x[i];
    if (x.x() < -c.diameter || x.x() > c.box_width + c.diameter || x.y() < -c.diameter) {
      why << "body " << i << " left the box at (" << x.x() << ", " << x.y() << ") m";
      break;
    }
  }
  if (why.str().empty() && w.stats().max_depth > c.max_depth_fraction * c.diameter)
    why << "penetration " << w.stats().max_depth << " m exceeds safety.max_depth_fraction * d = "
        << c.max_depth_fraction * c.diameter << " m";
  if (why.str().empty()) return;
  why << " at step " << w.step_count() << " (t = " << w.time() << " s, dt = " << w.dt()
      << " s, stable bound " << w.stable_dt_bound()
      << " s); lower time.safety, or raise contact.kn relative to the loads";
  throw SimulationError(why.str());
}

std::string timeseries_header() {
  return "time_s,step,kinetic_J,gravity_J,stored_J,elastic_J,damping_J,friction_J,wall_work_J,"
         "energy_residual_J,kinetic_ratio,unbalanced_ratio,contacts,z,max_depth_m,void_ratio_hull" +
         micro_csv_header() + "\n";
}

std::string timeseries_row(const World& w, const Monitor& m, double d) {
  const EnergyBalance& e = w.energy();
  const Coordination z = coordination(w);
  const VoidRatio vr = void_ratio(w, d);
  std::ostringstream o;
  o.precision(9);
  o << w.time() << ',' << w.step_count() << ',' << e.kinetic << ',' << e.gravity << ',' << e.stored
    << ',' << e.elastic << ',' << e.damping << ',' << e.friction << ',' << e.wall_work << ',' << e.residual() << ','
    << m.ke_ratio << ',' << m.ufr << ',' << z.contacts << ',' << z.z << ',' << w.stats().max_depth
    << ',' << vr.hull << micro_csv_row(micromechanics(contact_network(w))) << '\n';
  return o.str();
}

Json energy_json(const World& w, double released) {
  const EnergyBalance& e = w.energy();
  return Json()
      .num("kinetic_J", e.kinetic).num("gravity_J", e.gravity).num("stored_J", e.stored)
      .num("elastic_J", e.elastic)
      .num("damping_J", e.damping).num("friction_J", e.friction).num("wall_work_J", e.wall_work)
      .num("initial_total_J", e.initial).num("residual_J", e.residual())
      .num("gravity_released_J", released)
      .num("relative_residual", released > 0 ? std::abs(e.residual()) / released : 0)
      .str("note", "per metre of thickness; relative_residual = |residual| / gravitational energy released");
}

std::string snapshot_name(int k) {
  char b[32];
  std::snprintf(b, sizeof b, "snap_%05d.h5", k);
  return b;
}
}  // namespace

Json profile_json(const Profile& p) {
  Json j;
  for (int s = 0; s < static_cast<int>(Stage::count); ++s)
    j.num(std::string(stage_names[s]) + "_s", p.seconds[s]);
  return j;
}

DepositionResult run_deposition(const DepositionConfig& c, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  World w = build_deposition(c);  // all input errors before anything is written
  RunDirectory dir(o.out_dir, o.force);
  dir.write("config.toml", to_toml(c));
  const double d = c.diameter;
  const bool tty = o.progress && isatty(fileno(stderr));
  std::string series = timeseries_header();
  int snaps = 0;
  write_snapshot(w, dir.file("snapshots/" + snapshot_name(snaps++)));
  const double ke_scale = kinetic_scale(w, d);
  double next_out = 0, next_check = c.min_time, next_snap = c.snapshot_interval, g_start = 0;
  double max_depth_run = 0, last_progress = -1;
  DepositionResult r;
  Monitor m;
  while (w.time() < c.max_time) {
    try {
      w.step();
    } catch (const std::domain_error& e) {  // an inverted soft grain
      dir.write("timeseries.csv", series);  // what led up to it
      throw SimulationError(std::string(e.what()) + " (t = " + std::to_string(w.time()) + " s, dt = " +
                            std::to_string(w.dt()) + " s); refine grains.soft.node_spacing, add " +
                            "grains.soft.damping, or lower time.safety; timeseries.csv is kept");
    }
    if (w.step_count() == 1) g_start = w.energy().gravity;  // energies refer to step 0
    check_blow_up(w, c, max_depth_run);
    StageTimer rec(w.profile(), Stage::record);
    m = equilibrium_measures(w, ke_scale);
    if (w.time() >= next_out) {
      series += timeseries_row(w, m, d);
      next_out += c.output_interval;
    }
    if (c.snapshot_interval > 0 && w.time() >= next_snap) {
      write_snapshot(w, dir.file("snapshots/" + snapshot_name(snaps++)));
      next_snap += c.snapshot_interval;
    }
    if (w.time() >= next_check) {
      next_check += c.check_interval;
      if (m.ke_ratio < c.kinetic_ratio && m.ufr < c.unbalanced_ratio) {
        r.equilibrium = true;
        break;
      }
    }
    if (tty) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (el - last_progress > 0.5) {
        last_progress = el;
        std::fprintf(stderr, "\rdeposit: t = %.3f / %.2f s  step %lld  KE ratio %.2e  unbalanced %.3f  ",
                     w.time(), c.max_time, static_cast<long long>(w.step_count()), m.ke_ratio, m.ufr);
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  series += timeseries_row(w, m, d);
  write_snapshot(w, dir.file("snapshots/" + snapshot_name(snaps++)));
  write_snapshot(w, dir.file("final.h5"));
  r.time = w.time();
  r.steps = w.step_count();
  r.kinetic_ratio = m.ke_ratio;
  r.unbalanced_ratio = m.ufr;
  r.void_ratio = void_ratio(w, d);
  r.coordination = coordination(w);
  r.max_depth = w.stats().max_depth;
  r.max_depth_run = max_depth_run;
  const double released = g_start - w.energy().gravity;
  r.energy_residual = released > 0 ? std::abs(w.energy().residual()) / released : 0;
  r.hash = state_hash(w);
  for (std::size_t i = 0; i < w.bodies().size(); ++i) {
    const Vec2 x = w.bodies().x[i];
    r.outside += x.x() < 0 || x.x() > c.box_width || x.y() < 0 || x.y() > c.box_height;
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dir.write("timeseries.csv", series);
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.hash));
  Json eq;
  eq.str("criterion", "mean kinetic energy per grain / (mean m g d) < kinetic_ratio and "
                      "mean |F_net| / mean |m g| < unbalanced_ratio, checked every check_interval after min_time")
      .num("kinetic_ratio_limit", c.kinetic_ratio).num("unbalanced_ratio_limit", c.unbalanced_ratio)
      .boolean("reached", r.equilibrium).num("kinetic_ratio", r.kinetic_ratio)
      .num("unbalanced_ratio", r.unbalanced_ratio);
  Json vr;
  vr.num("hull", r.void_ratio.hull).num("window", r.void_ratio.window)
      .num("hull_area_m2", r.void_ratio.hull_area).num("solid_area_m2", r.void_ratio.solid_area)
      .array("window_lo_m", {r.void_ratio.window_lo.x(), r.void_ratio.window_lo.y()})
      .array("window_hi_m", {r.void_ratio.window_hi.x(), r.void_ratio.window_hi.y()})
      .str("hull_method", "convex hull of all contour nodes, e = (A_hull - A_solids) / A_solids (seed 001)")
      .str("window_method", "box between walls and base shrunk by d, up to d below the mean surface");
  Json z;
  z.num("z", r.coordination.z).integer("contacts", r.coordination.contacts)
      .integer("rattlers", r.coordination.rattlers).str("definition", "Z = 2 Nc / Np, Nc = body pairs in contact");
  Json s;
  s.str("command", "deposit").str("softgrain_version", SOFTGRAIN_VERSION).str("config", c.source)
      .integer("seed", static_cast<std::int64_t>(c.seed)).integer("grains", c.count)
      .num("dt_s", w.dt()).num("dt_stable_bound_s", w.stable_dt_bound()).num("dt_safety", c.dt_safety)
      .integer("steps", r.steps).num("simulated_time_s", r.time).num("wall_clock_s", r.wall_seconds)
      .num("steps_per_second", r.steps / r.wall_seconds)
      .obj("equilibrium", eq).obj("void_ratio", vr).obj("coordination", z)
      .num("max_penetration_m", r.max_depth).num("max_penetration_over_d", r.max_depth / d)
      .num("max_penetration_during_run_m", r.max_depth_run)
      .integer("grains_outside_box", r.outside).obj("energy", energy_json(w, released))
      .obj("profile_s", profile_json(w.profile())).str("state_hash", hash);
  dir.write("summary.json", s.dump() + "\n");
  return r;
}

}  // namespace sg
