#include "core/deposition.hpp"

#include "core/blowup.hpp"
#include "core/checkpoint.hpp"
#include "core/config.hpp"
#include "core/grains_config.hpp"
#include "core/micromechanics.hpp"
#include "core/run_output.hpp"
#include "core/signals.hpp"
#include "core/snapshot.hpp"
#include "core/state_hash.hpp"
#include "core/step_stability.hpp"
#include "core/vtk_output.hpp"
#include "geometry/shape_io.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <optional>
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
  return read_deposition_config(file);
}

DepositionConfig read_deposition_config(ConfigFile& file) {
  const std::string& path = file.path();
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
    c.checkpoint_interval = t.number("checkpoint_interval", c.checkpoint_interval, Range::non_negative);
    c.vtk = t.boolean("vtk", c.vtk);
    t.finish();
  }
  {
    ConfigTable t = root.table("box");
    c.box_width = t.number("width", c.box_width, Range::positive);
    c.box_height = t.number("height", c.box_height, Range::positive);
    t.finish();
  }
  if (file.doc()["grains"].is_array()) {
    read_grain_classes(root, c, fs::path(path).parent_path());
  } else {
    ConfigTable t = root.table("grains");
    read_grains_table(t, c, fs::path(path).parent_path());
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
    ConfigTable dt = t.table("disk");
    const ContactParams disk = read_contact(dt, c.grain);
    if (!disk.same_linear(c.grain)) c.disk = disk;
    dt.finish();
    c.rolling_mu = t.number("rolling_mu", c.rolling_mu, Range::fraction);
    c.rolling_damping = t.number("rolling_damping", c.rolling_damping, Range::non_negative);
    if (c.rolling_damping >= 1) t.fail("rolling_damping", "must be < 1 (underdamped), got " + std::to_string(c.rolling_damping));
    c.contact_law = t.string("law", c.contact_law);
    if (c.contact_law != "linear" && c.contact_law != "hertz")
      t.fail("law", "must be \"linear\" or \"hertz\", got \"" + c.contact_law + "\"");
    c.hertz_depth = t.number("hertz_depth", c.hertz_depth, Range::positive);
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
    c.energy_gain = t.number("energy_gain", c.energy_gain, Range::positive);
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
    << "  # s\ncheck_interval = " << c.check_interval << "  # s\ncheckpoint_interval = "
    << c.checkpoint_interval << "  # s\nvtk = " << (c.vtk ? "true" : "false")
    << "  # also write vtk/*.vtp and vtk/series.pvd (ParaView)\n\n"
    << "[box]\nwidth = " << c.box_width << "  # m\nheight = " << c.box_height << "  # m\n\n"
    << "[grains]\ncount = " << c.count << "\nshapes = [";
  const std::vector<std::string> shapes = c.shapes.empty() ? default_shape_files() : c.shapes;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    o << (i ? ", " : "") << '"' << fs::absolute(shapes[i]).string() << '"';
  o << "]\ndiameter = " << c.diameter << "  # m\ndisk_fraction = " << c.disk_fraction << "\ndisk_size_ratio = " << c.disk_size_ratio
    << "\nspacing = " << c.spacing << "\ndensity = " << c.density << "  # kg/m^3\nsoft_fraction = "
    << c.soft_fraction << "\nrigid_shape = \"" << c.rigid_shape << "\"\ndiameter_spread = " << c.diameter_spread
    << "\n\n[grains.soft]\nE = " << c.soft.E << "  # Pa\nnu = " << c.soft.nu
    << "\ndensity = " << c.soft.density << "  # kg/m^3\nnode_spacing = " << c.soft_node_spacing
    << "  # m\ndamping = " << c.soft_damping << "  # 1/s\nmass_scaling = " << c.mass_scaling << "\nmass_scaling_kind = \"" << c.mass_scaling_kind
    << "\"\nmaxwell_ratio = " << c.soft.maxwell.ratio
    << "\nmaxwell_time = " << c.soft.maxwell.time << "  # s\n\n"
    << "[contact]\nkn = " << c.grain.kn << "  # Pa/m\nkt = " << c.grain.kt << "  # Pa/m\nmu = "
    << c.grain.mu << "\ndamping_ratio = " << c.grain.damping_ratio << "\nnode_spacing = "
    << c.node_spacing << "  # m\ndisk_contact_length = " << c.disk_contact_length << "  # m\n"
    << "rolling_mu = " << c.rolling_mu << "\nrolling_damping = " << c.rolling_damping << "\nlaw = \""
    << c.contact_law << "\"\nhertz_depth = " << c.hertz_depth << "  # m\n\n"
    << "[contact.wall]\nkn = " << c.wall.kn << "\nkt = " << c.wall.kt << "\nmu = " << c.wall.mu
    << "\ndamping_ratio = " << c.wall.damping_ratio << "\n\n";
  const ContactParams disk = c.disk.value_or(c.grain);
  o << "[contact.disk]\nkn = " << disk.kn << "\nkt = " << disk.kt << "\nmu = " << disk.mu
    << "\ndamping_ratio = " << disk.damping_ratio << "\n\n"
    << "[gravity]\ng = " << c.gravity << "  # m/s^2\n\n"
    << "[time]\nsafety = " << c.dt_safety << "\ndt = " << c.dt << "  # s, 0 = from the stable bound\n\n"
    << "[equilibrium]\nkinetic_ratio = " << c.kinetic_ratio << "\nunbalanced_ratio = "
    << c.unbalanced_ratio << "\nmin_time = " << c.min_time << "  # s\n\n"
    << "[safety]\nmax_depth_fraction = " << c.max_depth_fraction << "\nenergy_gain = " << c.energy_gain << "\n";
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

[[noreturn]] void fail_key(const DepositionConfig& c, const std::string& key, const std::string& what) {
  throw InputError(c.source, 0, key, what);
}

// Size classes of grains.diameter_spread: equal-width classes by number.
constexpr int kSizeClasses = 5;
double class_diameter(const DepositionConfig& c, int k, int classes) {
  return c.diameter * (1 + c.diameter_spread * (2 * (k + 0.5) / classes - 1));  // [m]
}

// An EFG rubber disc of diameter d [m]: its outline is a polygon with chords
// of the node spacing (its vertices are the ring nodes).
int add_soft_disc(World& w, const DepositionConfig& c, double d) {
  const int sides = std::max(12, static_cast<int>(std::ceil(std::numbers::pi * d / c.soft_node_spacing)));
  try {
    return w.add_soft_shape("rubber", geom::circle_polygon(0.5 * d, sides), c.soft, mf::SoftSettings{c.soft_node_spacing});
  } catch (const std::exception& e) {
    fail_key(c, "grains.soft.node_spacing", e.what());
  }
}
}  // namespace

double mean_grain_area(const DepositionConfig& c) {
  const int classes = c.diameter_spread > 0 ? kSizeClasses : 1;
  double a = 0;  // grains of the spread classes (every grain without a disk_size_ratio)
  for (int k = 0; k < classes; ++k) a += std::numbers::pi / 4 * std::pow(class_diameter(c, k, classes), 2) / classes;
  if (c.disk_size_ratio <= 1) return a;
  const double d_lo = 2 * c.diameter / (1 + c.disk_size_ratio), d_hi = c.disk_size_ratio * d_lo;
  double ad = 0;  // the disks of disk_size_ratio: 8 classes over [d_lo, d_hi]
  for (int k = 0; k < 8; ++k) ad += std::numbers::pi / 4 * std::pow(d_lo + (d_hi - d_lo) * k / 7, 2) / 8;
  return c.disk_fraction * ad + (1 - c.disk_fraction) * a;
}

World build_deposition(const DepositionConfig& c) {
  WorldSettings ws;
  ws.gravity = Vec2(0, -c.gravity);
  ws.dt_safety = c.dt_safety;
  ws.dt = c.dt;
  ws.node_spacing = c.node_spacing;
  ws.disk_contact_length = c.disk_contact_length;
  ws.soft_damping = c.soft_damping;
  ws.mass_scaling = c.mass_scaling;
  ws.selective_mass_scaling = c.mass_scaling_kind == "selective";
  if (c.contact_law == "hertz") ws.hertz_depth = c.hertz_depth;
  ws.hertz_bound_depth = c.max_depth_fraction * c.diameter;  // the blow-up check's depth
  World w(ws);
  ContactParams grain = c.grain, wall = c.wall, disk_cp = c.disk.value_or(c.grain);
  for (ContactParams* p : {&grain, &wall, &disk_cp}) p->rolling_mu = c.rolling_mu, p->rolling_damping = c.rolling_damping;
  const int grain_mat = w.add_material({"grain", c.density});
  const int wall_mat = w.add_material({"wall", 7850});
  // Disks get a material of their own only when their contact differs, so
  // the material column of runs without [contact.disk] stays as it was.
  const int disk_mat = c.disk ? w.add_material({"disk", c.density}) : grain_mat;
  w.set_contact(grain_mat, grain_mat, grain);
  w.set_contact(grain_mat, wall_mat, wall);
  w.set_contact(wall_mat, wall_mat, wall);
  if (c.disk) {
    w.set_contact(disk_mat, disk_mat, disk_cp);
    w.set_contact(disk_mat, grain_mat, disk_cp);  // disk-polygon and disk-soft: the rubber's contact
    w.set_contact(disk_mat, wall_mat, wall);   // the walls keep contact.wall (wall friction)
  }
  const int classes = c.diameter_spread > 0 ? kSizeClasses : 1;
  // Shapes per size class: polygons[k][file], disk[k], soft[k].
  std::vector<std::vector<int>> polygons(classes);
  std::vector<int> disk(classes), soft(classes, -1);
  const bool any_polygon = c.rigid_shape == "polygon" && c.disk_fraction + c.soft_fraction < 1;
  // grains.disk_size_ratio: the disks (only) in 8 classes evenly spaced over
  // [d_lo, d_hi] with mean d (seed 004 uses a PSD).
  std::vector<int> ratio_disks;
  const int ratio_classes = c.disk_size_ratio > 1 ? 8 : 0;
  const double d_lo = 2 * c.diameter / (1 + c.disk_size_ratio), d_hi = c.disk_size_ratio * d_lo;
  for (int k = 0; k < ratio_classes; ++k)
    ratio_disks.push_back(w.add_disk_shape(0.5 * (d_lo + (d_hi - d_lo) * k / (ratio_classes - 1))));
  const int n_soft = static_cast<int>(std::lround(c.soft_fraction * c.count));
  for (int k = 0; k < classes; ++k) {
    const double dk = class_diameter(c, k, classes);
    if (any_polygon)  // no angular grains: no outlines needed
      for (const std::string& f : c.shapes.empty() ? default_shape_files() : c.shapes)
        polygons[k].push_back(w.add_polygon_shape(fs::path(f).stem().string(), scaled_outline(f, dk)));
    disk[k] = w.add_disk_shape(0.5 * dk);
    if (n_soft > 0) soft[k] = add_soft_disc(w, c, dk);
  }
  double r_c = 0.5 * std::max(class_diameter(c, classes - 1, classes), ratio_classes > 0 ? d_hi : 0.0);
  for (const std::vector<int>& ps : polygons)
    for (int s : ps) r_c = std::max(r_c, w.shapes()[s].bound_radius);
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
    Vec2 x(x0 + (i % cols) * pitch, 0.5 * pitch + (i / cols) * pitch);
    const double theta = 2 * std::numbers::pi * uniform(rng);
    const bool polygon = kind[i] == 0 && any_polygon;
    const int file = polygon ? static_cast<int>(uniform(rng) * polygons[0].size()) : 0;
    if (kind[i] == 1 && ratio_classes > 0) {
      // A disk of a drawn class, placed at random across its grid cell: disks dropped on
      // the cell centres stack into perfect columns (each lands on the top of the one below).
      const int s = ratio_disks[static_cast<int>(uniform(rng) * ratio_classes)];
      const double room = pitch - 2 * w.shapes()[s].disk_radius;
      w.add_body(s, disk_mat, {x.x() + (uniform(rng) - 0.5) * room, x.y()}, theta);
      continue;
    }
    const int k = classes > 1 ? static_cast<int>(uniform(rng) * classes) : 0;  // drawn only with a spread
    // Discs stacked on a grid stay in columns (an unstable equilibrium that
    // nothing perturbs): all-disc packings get a random offset in the cell.
    if (c.rigid_shape == "disk") x.x() += (uniform(rng) - 0.5) * (pitch - class_diameter(c, k, classes));
    if (kind[i] == 2)
      w.add_soft_body(soft[k], grain_mat, x, theta);
    else  // the disks of disk_fraction (rubber proxies) get the disk contact; rigid_shape discs are grains
      w.add_body(polygon ? polygons[k][file] : disk[k], kind[i] == 1 ? disk_mat : grain_mat, x, theta);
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

std::string timeseries_header() {
  return "time_s,step,kinetic_J,gravity_J,stored_J,elastic_J,damping_J,friction_J,wall_work_J,"
         "energy_residual_J,kinetic_ratio,unbalanced_ratio,contacts,z,max_depth_m,void_ratio_hull" +
         micro_csv_header() + ",stability_ratio\n";
}

std::string timeseries_row(const World& w, const Monitor& m, double d, double stability) {
  const EnergyBalance& e = w.energy();
  const Coordination z = coordination(w);
  const VoidRatio vr = void_ratio(w, d);
  std::ostringstream o;
  o.precision(9);
  o << w.time() << ',' << w.step_count() << ',' << e.kinetic << ',' << e.gravity << ',' << e.stored
    << ',' << e.elastic << ',' << e.damping << ',' << e.friction << ',' << e.wall_work << ',' << e.residual() << ','
    << m.ke_ratio << ',' << m.ufr << ',' << z.contacts << ',' << z.z << ',' << w.stats().max_depth
    << ',' << vr.hull << micro_csv_row(micromechanics(contact_network(w))) << ',' << stability << '\n';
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

namespace {
// Out of line: GCC 12 warns (-Wrestrict, a false positive) about
// InputError's message building when it is inlined at a throw.
[[noreturn]] [[gnu::noinline]] void input_error(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(file, 0, key, what);
}

// The loop state of a deposition: what a checkpoint carries besides the World.
struct Progress {
  double next_out = 0, next_check = 0, next_snap = 0, next_checkpoint = 0;  // [s] simulated
  double g_start = 0;        // [J/m] potential energy at step 1 (energies refer to step 0)
  double max_depth_run = 0;  // [m]
  int snaps = 0;             // snapshots written
  bool equilibrium = false;
  double max_stability = 0, max_stability_time = 0;  // [-], [s] largest step_stability ratio recorded
  double wall_seconds = 0;   // [s] wall clock of the earlier sessions
  std::string series;        // timeseries.csv so far
};

ProtocolState to_state(const Progress& p, const std::string& config) {
  ProtocolState s;
  s.protocol = "deposit";
  s.config = config;
  s.timeseries = p.series;
  s.values = {{"next_output_time", p.next_out}, {"next_check_time", p.next_check},
              {"next_snapshot_time", p.next_snap}, {"next_checkpoint_time", p.next_checkpoint},
              {"gravity_energy_step1", p.g_start}, {"max_depth_run", p.max_depth_run},
              {"snapshots", p.snaps}, {"equilibrium", p.equilibrium ? 1.0 : 0.0},
              {"wall_seconds", p.wall_seconds}, {"max_stability_ratio", p.max_stability},
              {"max_stability_time", p.max_stability_time}};
  return s;
}

Progress from_state(const ProtocolState& s, const std::string& file) {
  Progress p;
  try {
    p.next_out = s.value("next_output_time");
    p.next_check = s.value("next_check_time");
    p.next_snap = s.value("next_snapshot_time");
    p.next_checkpoint = s.value("next_checkpoint_time");
    p.g_start = s.value("gravity_energy_step1");
    p.max_depth_run = s.value("max_depth_run");
    const double snaps = s.value("snapshots");
    if (!(snaps >= 0 && snaps < 1e8)) throw std::out_of_range("protocol/snapshots out of range");
    p.snaps = static_cast<int>(snaps);
    p.equilibrium = s.value("equilibrium") != 0;
    p.wall_seconds = s.value("wall_seconds");
    const bool stability = std::any_of(s.values.begin(), s.values.end(),
                                       [](const auto& v) { return v.first == "max_stability_ratio"; });
    if (stability) {  // absent in checkpoints written before it existed
      p.max_stability = s.value("max_stability_ratio");
      p.max_stability_time = s.value("max_stability_time");
    }
  } catch (const std::out_of_range& e) {
    input_error(file, "protocol", e.what());
  }
  p.series = s.timeseries;
  return p;
}

// One session of a run: a fresh start or a resumed one.
struct Session {
  World& w;
  const DepositionConfig& c;
  const RunOptions& o;
  const RunDirectory& dir;
  CheckpointStore store;
  std::string config;  // the effective configuration text, stored in every checkpoint
  std::chrono::steady_clock::time_point t0;
  std::optional<VtkSeries> vtk;  // run.vtk: RUN_DIR/vtk/ beside every snapshot
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

std::string save_checkpoint(const Session& s, Progress p) {
  p.wall_seconds += s.wall();
  return s.store.save(s.w, to_state(p, s.config));
}

BlowUpLimits blow_up_limits(const Session& s, double ke_scale, double g_start) {
  const double d = s.c.diameter;
  BlowUpLimits l;
  l.max_depth = s.c.max_depth_fraction * d;
  l.lo = Vec2(-d, -d);
  l.hi = Vec2(s.c.box_width + d, INFINITY);
  l.energy_gain = s.c.energy_gain;
  l.energy_floor = 1e-3 * ke_scale;  // round-off while almost nothing has fallen yet
  l.pe_ref = s.w.step_count() >= 1 ? g_start : NAN;
  return l;
}

[[noreturn]] void stop_blow_up(const Session& s, const Progress& p, const Diagnosis& d) {
  s.dir.write("timeseries.csv", p.series);  // what led up to it
  throw SimulationError(blow_up_stop_message(d.message, s.store));
}

[[noreturn]] void stop_interrupted(const Session& s, const Progress& p) {
  const std::string path = save_checkpoint(s, p);
  s.dir.write("timeseries.csv", p.series);
  throw RunInterrupted(interrupted_message(s.w, path, "softgrain deposit --resume " + s.dir.path()));
}

void write_summary(const Session& s, const DepositionResult& r, double released) {
  const World& w = s.w;
  const DepositionConfig& c = s.c;
  const double d = c.diameter;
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
  Json st;
  st.num("final", r.stability_ratio).num("max", r.max_stability_ratio).num("max_time_s", r.max_stability_time)
      .str("definition", "largest eigenvalue of M^-1/2 (dt/2 C + dt^2/4 K) M^-1/2 of the rigid grains' contacts, "
                         "at every timeseries row (core/step_stability.hpp)")
      .str("meaning", "<= 1: the step is linearly stable for the contact network of that moment; > 1: some grains "
                      "oscillate with period 2 dt (lower time.safety)");
  Json sum;
  sum.str("command", "deposit").str("softgrain_version", SOFTGRAIN_VERSION).str("config", c.source)
      .integer("seed", static_cast<std::int64_t>(c.seed)).integer("grains", c.count)
      .num("dt_s", w.dt()).num("dt_stable_bound_s", w.stable_dt_bound()).num("dt_safety", c.dt_safety)
      .integer("steps", r.steps).num("simulated_time_s", r.time).num("wall_clock_s", r.wall_seconds)
      .num("steps_per_second", r.steps / r.wall_seconds)
      .obj("equilibrium", eq).obj("step_stability", st).obj("void_ratio", vr).obj("coordination", z)
      .num("max_penetration_m", r.max_depth).num("max_penetration_over_d", r.max_depth / d)
      .num("max_penetration_during_run_m", r.max_depth_run)
      .integer("grains_outside_box", r.outside).obj("energy", energy_json(w, released))
      .obj("profile_s", profile_json(w.profile())).str("state_hash", hash);
  s.dir.write("summary.json", sum.dump() + "\n");
}

// A snapshot of the run, and its ParaView twin with run.vtk.
void snapshot(Session& s, Progress& p) {
  const std::string path = s.dir.file("snapshots/" + snapshot_name(p.snaps++));
  write_snapshot(s.w, path);
  if (s.vtk) s.vtk->add(path);
}

// One timeseries row, with the step's linear stability ratio (core/step_stability.hpp).
double record_row(const World& w, const Monitor& m, double d, Progress& pr) {
  const double st = step_stability(w).ratio;
  if (st > pr.max_stability) pr.max_stability = st, pr.max_stability_time = w.time();
  pr.series += timeseries_row(w, m, d, st);
  return st;
}

DepositionResult finish(Session& s, Progress& pr, const Monitor& m) {
  World& w = s.w;
  const DepositionConfig& c = s.c;
  const RunDirectory& dir = s.dir;
  const double d = c.diameter;
  DepositionResult r;
  r.equilibrium = pr.equilibrium;
  r.stability_ratio = record_row(w, m, d, pr);
  r.max_stability_ratio = pr.max_stability;
  r.max_stability_time = pr.max_stability_time;
  snapshot(s, pr);
  write_snapshot(w, dir.file("final.h5"));
  save_checkpoint(s, pr);  // a longer run.max_time can continue from here
  r.time = w.time();
  r.steps = w.step_count();
  r.kinetic_ratio = m.ke_ratio;
  r.unbalanced_ratio = m.ufr;
  r.void_ratio = void_ratio(w, d);
  r.coordination = coordination(w);
  r.max_depth = w.stats().max_depth;
  r.max_depth_run = pr.max_depth_run;
  const double released = pr.g_start - w.energy().gravity;
  r.energy_residual = released > 0 ? std::abs(w.energy().residual()) / released : 0;
  r.hash = state_hash(w);
  for (std::size_t i = 0; i < w.bodies().size(); ++i) {
    const Vec2 x = w.bodies().x[i];
    r.outside += x.x() < 0 || x.x() > c.box_width || x.y() < 0 || x.y() > c.box_height;
  }
  r.wall_seconds = pr.wall_seconds + s.wall();
  dir.write("timeseries.csv", pr.series);
  write_summary(s, r, released);
  return r;
}

void print_progress(const Session& s, const Monitor& m, double& last) {
  const double el = s.wall();
  if (el - last <= 0.5) return;
  last = el;
  std::fprintf(stderr, "\rdeposit: t = %.3f / %.2f s  step %lld  KE ratio %.2e  unbalanced %.3f  ", s.w.time(),
               s.c.max_time, static_cast<long long>(s.w.step_count()), m.ke_ratio, m.ufr);
}

// The step loop from wherever the World stands to equilibrium or max_time.
DepositionResult run_loop(Session& s, Progress pr) {
  World& w = s.w;
  const DepositionConfig& c = s.c;
  const double d = c.diameter;
  const bool tty = s.o.progress && isatty(fileno(stderr));
  const double ke_scale = kinetic_scale(w, d);
  double last_progress = -1;
  Monitor m = equilibrium_measures(w, ke_scale);
  while (!pr.equilibrium && w.time() < c.max_time) {
    try {
      w.step();
    } catch (const std::domain_error& e) {  // an inverted soft grain
      stop_blow_up(s, pr, diagnose_inverted(w, e.what()));
    }
    if (w.step_count() == 1) pr.g_start = w.energy().gravity;  // energies refer to step 0
    pr.max_depth_run = std::max(pr.max_depth_run, w.stats().max_depth);
    if (const Diagnosis dg = diagnose(w, blow_up_limits(s, ke_scale, pr.g_start))) stop_blow_up(s, pr, dg);
    StageTimer rec(w.profile(), Stage::record);
    m = equilibrium_measures(w, ke_scale);
    if (w.time() >= pr.next_out) {
      record_row(w, m, d, pr);
      pr.next_out += c.output_interval;
    }
    if (c.snapshot_interval > 0 && w.time() >= pr.next_snap) {
      snapshot(s, pr);
      pr.next_snap += c.snapshot_interval;
    }
    if (w.time() >= pr.next_check) {
      pr.next_check += c.check_interval;
      if (m.ke_ratio < c.kinetic_ratio && m.ufr < c.unbalanced_ratio) {
        pr.equilibrium = true;
        break;
      }
    }
    if (c.checkpoint_interval > 0 && w.time() >= pr.next_checkpoint) {
      pr.next_checkpoint += c.checkpoint_interval;  // first: a resume from it must not save it again
      save_checkpoint(s, pr);
    }
    // A stop request ends the run here unless it is about to end anyway.
    const bool hook = s.o.stop_after_steps > 0 && w.step_count() >= s.o.stop_after_steps;
    if ((stop_requested() || hook) && w.time() < c.max_time) stop_interrupted(s, pr);
    if (tty) print_progress(s, m, last_progress);
  }
  if (tty) std::fprintf(stderr, "\n");
  return finish(s, pr, m);
}
}  // namespace

DepositionResult run_deposition(const DepositionConfig& c, const RunOptions& o) {
  if (o.resume) return resume_deposition(o);
  const auto t0 = std::chrono::steady_clock::now();
  World w = build_deposition(c);  // all input errors before anything is written
  RunDirectory dir(o.out_dir, o.force);
  const std::string config = to_toml(c);
  dir.write("config.toml", config);
  Session s{w, c, o, dir, fresh_checkpoints(dir), config, t0, std::nullopt};
  Progress pr;
  pr.series = timeseries_header();
  pr.next_check = c.min_time;
  pr.next_snap = c.snapshot_interval;
  pr.next_checkpoint = c.checkpoint_interval;
  if (c.vtk) s.vtk.emplace(dir.file("vtk"), soft_models(w));
  snapshot(s, pr);
  return run_loop(s, pr);
}

DepositionResult resume_deposition(const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!fs::is_directory(o.out_dir, ec)) input_error(o.out_dir, "", "no such run directory to resume");
  const std::string cfg = o.out_dir + "/config.toml";
  if (!fs::is_regular_file(cfg, ec)) input_error(o.out_dir, "", "no config.toml: not a deposit run directory");
  const DepositionConfig c = read_deposition_config(cfg);
  World w = build_deposition(c);
  RunDirectory dir(o.out_dir, true);
  CheckpointStore store(dir.file("checkpoints"));
  std::vector<std::string> rejected;
  const auto [path, state] = store.restore_latest(w, rejected);
  for (const std::string& why : rejected)
    std::fprintf(stderr, "warning: checkpoint rejected: %s; using an older one\n", why.c_str());
  const std::string config = read_file_bytes(cfg);
  if (state.protocol != "deposit") input_error(path, "protocol", "a " + state.protocol + " checkpoint, not a deposit one");
  if (config_fixed_part(state.config) != config_fixed_part(config))
    input_error(cfg, "", "differs from the configuration of checkpoint " + path +
                                     " (only run.max_time may change for an exact continuation)");
  const Progress pr = from_state(state, path);
  if (pr.equilibrium)
    input_error(o.out_dir, "", "the run already reached equilibrium at t = " + std::to_string(w.time()) + " s: nothing to resume");
  if (w.time() >= c.max_time)
    input_error(cfg, "run.max_time", "the run already reached t = " + std::to_string(w.time()) +
                                                 " s; raise run.max_time in config.toml to extend it");
  Session s{w, c, o, dir, std::move(store), config, t0, std::nullopt};
  // run.vtk after a resume: the series holds the resumed part; `softgrain
  // export-vtk RUN_DIR --force` rebuilds it from every snapshot.
  if (c.vtk) s.vtk.emplace(dir.file("vtk"), soft_models(w));
  return run_loop(s, pr);
}

}  // namespace sg
