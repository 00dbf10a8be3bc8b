#include "core/config_reference.hpp"

#include "core/biaxial.hpp"
#include "core/config.hpp"
#include "core/deposition.hpp"
#include "core/oedometer.hpp"

#include <map>
#include <sstream>

namespace sg {
namespace {
struct KeyDoc {
  const char* unit;
  const char* meaning;
};

// Unit and meaning of every key, by command. Defaults and ranges are NOT
// here: they are recorded from the readers.
const std::map<std::string, KeyDoc>& docs() {
  static const std::map<std::string, KeyDoc> d = {
      {"deposit:run.seed", {"-", "random seed (orientations, shape choice, disk and soft placement)"}},
      {"deposit:run.max_time", {"s", "simulated-time limit"}},
      {"deposit:run.output_interval", {"s", "between rows of timeseries.csv"}},
      {"deposit:run.snapshot_interval", {"s", "between snapshots; 0: first and last only"}},
      {"deposit:run.check_interval", {"s", "between equilibrium checks"}},
      {"deposit:run.vtk", {"-", "also write vtk/*.vtp and vtk/series.pvd for ParaView (docs/vtk_output.md)"}},
      {"deposit:box.width", {"m", "inner width of the container"}},
      {"deposit:box.height", {"m", "side-wall height (the initial grid must fit below it)"}},
      {"deposit:grains.count", {"-", "number of grains"}},
      {"deposit:grains.shapes", {"-", "shape files relative to the config file; [] = data/shapes/angular_1..4"}},
      {"deposit:grains.diameter", {"m", "equivalent diameter every outline is scaled to"}},
      {"deposit:grains.disk_fraction", {"-", "rigid disks by number"}},
      {"deposit:grains.disk_size_ratio", {"-", "largest / smallest disk diameter, in [1, 4]; 8 classes evenly spaced, mean = diameter; 1: one size"}},
      {"deposit:grains.spacing", {"-", "grid pitch / circumscribed diameter (grains that overlap: error)"}},
      {"deposit:grains.density", {"kg/m^3", "grain density (2D: mass per metre = density x area)"}},
      {"deposit:grains.soft_fraction", {"-", "soft EFG rubber discs by number; disk + soft fractions <= 1"}},
      {"deposit:grains.rigid_shape", {"-", "the remaining grains: \"polygon\" (grains.shapes) or \"disk\" (all-disc DEM, seed 000; random offset in the grid cell)"}},
      {"deposit:grains.diameter_spread", {"-", "s < 0.5: diameters in 5 equal classes over d(1-s)..d(1+s), uniform by number; 0: all d"}},
      {"deposit:grains.soft.E", {"Pa", "Young's modulus of the rubber (seed 001)"}},
      {"deposit:grains.soft.nu", {"-", "Poisson's ratio, in (-1, 0.5); the formulation does not lock near 0.5"}},
      {"deposit:grains.soft.density", {"kg/m^3", "rubber density"}},
      {"deposit:grains.soft.node_spacing", {"m", "EFG node spacing h (ring and interior), <= diameter / 4"}},
      {"deposit:grains.soft.damping", {"1/s", "mass-proportional damping of the deformation (not the rigid motion)"}},
      {"deposit:grains.soft.maxwell_ratio",
       {"-", "g1 in [0, 1): share of the rubber's shear (mu) term in a Maxwell branch (viscoelastic rubber, docs/model_options.md); 0: elastic"}},
      {"deposit:grains.soft.maxwell_time", {"s", "relaxation time tau of the Maxwell branch"}},
      {"deposit:grains.soft.mass_scaling", {"-", ">= 1: soft-node inertia factor for quasi-static runs"}},
      {"deposit:grains.soft.mass_scaling_kind",
       {"-", "\"uniform\": every node's inertia (a grain also falls and turns slower); \"selective\": the deformation modes only, translation and rotation keep the true inertia (docs/design.md, soft grains)"}},
      {"deposit:contact.node_spacing", {"m", "largest distance between contour nodes"}},
      {"deposit:contact.disk_contact_length", {"m", "stiffness length of disk contacts; 0: the node spacing"}},
      {"deposit:contact.kn", {"Pa/m", "normal penalty stiffness, grain-grain"}},
      {"deposit:contact.kt", {"Pa/m", "tangential penalty stiffness, grain-grain"}},
      {"deposit:contact.mu", {"-", "grain-grain friction coefficient"}},
      {"deposit:contact.damping_ratio", {"-", "fraction of critical damping, < 1"}},
      {"deposit:contact.wall.kn", {"Pa/m", "grain-wall normal stiffness; default: contact.kn"}},
      {"deposit:contact.wall.kt", {"Pa/m", "grain-wall tangential stiffness; default: contact.kt"}},
      {"deposit:contact.wall.mu", {"-", "wall friction (seed 001)"}},
      {"deposit:contact.wall.damping_ratio", {"-", "grain-wall damping ratio, < 1; default: contact.damping_ratio"}},
      {"deposit:contact.disk.kn", {"Pa/m", "normal stiffness of pairs with a rigid disk (disk-disk, disk-polygon, disk-soft; not disk-wall); default: contact.kn"}},
      {"deposit:contact.disk.kt", {"Pa/m", "tangential stiffness of pairs with a rigid disk; default: contact.kt"}},
      {"deposit:contact.disk.mu", {"-", "friction of pairs with a rigid disk; default: contact.mu"}},
      {"deposit:contact.disk.damping_ratio", {"-", "damping ratio of pairs with a rigid disk, < 1; default: contact.damping_ratio"}},
      {"deposit:contact.rolling_mu",
       {"-", "rolling resistance of pairs of a rigid disk with a disk, polygon or wall: limit moment / (R_eff f_n); 0: off (docs/model_options.md)"}},
      {"deposit:contact.rolling_damping", {"-", "rolling dashpot as a fraction of critical, < 1 (acts below the limit only)"}},
      {"deposit:contact.law",
       {"-", "normal law of the analytic disk contacts (disk-disk, disk-wall): \"linear\" or \"hertz\" (f_n = k_n L d sqrt(d / hertz_depth))"}},
      {"deposit:contact.hertz_depth", {"m", "depth at which the Hertz secant stiffness equals k_n (law = \"hertz\" only)"}},
      {"deposit:gravity.g", {"m/s^2", "gravity, downwards"}},
      {"deposit:time.safety", {"-", "fraction of the stable-step bound, <= 1"}},
      {"deposit:time.dt", {"s", "explicit step (must not exceed the bound); 0: from the bound"}},
      {"deposit:equilibrium.kinetic_ratio", {"-", "limit on mean KE per grain / (mean m g d)"}},
      {"deposit:equilibrium.unbalanced_ratio", {"-", "limit on mean abs(F_net) / mean m g"}},
      {"deposit:equilibrium.min_time", {"s", "no equilibrium check before this time"}},
      {"deposit:safety.max_depth_fraction", {"-", "stop (exit 3) if a penetration exceeds this x d"}},
      {"deposit:safety.energy_gain",
       {"-", "stop (exit 3) if the energy balance gains more than this x the energy put in (gravity released + wall work)"}},
      {"deposit:run.checkpoint_interval",
       {"s", "simulated time between checkpoints (docs/checkpoints.md); 0: at the end and on a stop only"}},
      {"oedometer:piston.velocity", {"m/s", "piston speed (seed 001: 5 cm/s)"}},
      {"oedometer:piston.gap", {"m", "start clearance above the packing"}},
      {"oedometer:stop.e_min", {"-", "void ratio of the densest packing (a friction sweep); e_min = e_max = 0: no "
                                     "relative-density stop"}},
      {"oedometer:stop.e_max", {"-", "void ratio of the loosest packing; must be > e_min when given"}},
      {"oedometer:stop.relative_density", {"-", "stop when (e_max - e) / (e_max - e_min) >= this"}},
      {"oedometer:stop.measure",
       {"-", "void ratio of the relative density: \"hull\" (seed 001) or \"window\", as e_min/e_max were taken"}},
      {"oedometer:stop.max_stress", {"Pa", "stop when sigma_v >= this; 0: off"}},
      {"oedometer:stop.max_strain", {"-", "stop when piston travel / initial height >= this, in (0, 0.9)"}},
      {"oedometer:stop.max_time", {"s", "simulated-time limit"}},
      {"oedometer:record.output_interval", {"s", "between rows of timeseries.csv"}},
      {"oedometer:record.checkpoint_interval", {"s", "simulated time between checkpoints (RUN_DIR/checkpoints, `softgrain oedometer --resume RUN_DIR`); 0: at the end and on a stop only"}},
      {"oedometer:record.permeability_grain_scale", {"-", "grains shrunk about their centroid by this factor for the permeability (a 2D section closes at contacts; 0.8: 2D DEM-fluid convention), in (0, 1]"}},
      {"oedometer:record.permeability_px_per_d50", {"px per d50", "resolution of the pore-network permeability on the first and last rows (docs/permeability.md); 0: off, else 8 to 2000"}},
      {"oedometer:index.stress_min", {"Pa", "compaction-index fit range, lower end; 0 and 0: [final/100, final]"}},
      {"oedometer:index.stress_max", {"Pa", "compaction-index fit range, upper end (> stress_min); 0: the final stress"}},
      {"oedometer:safety.max_depth_fraction", {"-", "stop (exit 3) if a penetration exceeds this x d"}},
      {"oedometer:hold.stress", {"Pa", "creep hold: once sigma_v reaches this the piston holds it (servo); 0: no hold"}},
      {"oedometer:hold.duration", {"s", "length of the hold; then loading resumes"}},
      {"oedometer:hold.relaxation", {"-", "servo gain factor alpha in (0, 2) (core/servo.hpp); cap on the approach speed to the grains = piston.velocity"}},
      {"oedometer:hold.integral_ratio", {"-", "integral time / proportional time constant of the servo; 0: proportional only"}},
      {"oedometer:hold.window", {"s", "averaging window of the hold's accuracy (summary.json hold.accuracy); 0: the inertial time d sqrt(rho / hold.stress)"}},
      {"oedometer:cycle.unload_at", {"Pa", "unload-reload: reverse the piston when sigma_v reaches this; 0: no cycle"}},
      {"oedometer:cycle.unload_to", {"Pa", "reload once sigma_v has fallen to this (< unload_at)"}},
      {"biaxial:consolidation.confining", {"Pa", "isotropic consolidation stress, then the lateral stress (seed 004: 100 kPa)"}},
      {"biaxial:consolidation.gap", {"m", "top platen start clearance above the packing"}},
      {"biaxial:consolidation.gravity", {"m/s^2", "gravity during the test (seed 004: none)"}},
      {"biaxial:consolidation.tolerance", {"-", "consolidated when every wall is within this relative error of confining"}},
      {"biaxial:consolidation.settle_time", {"s", "... at every step for this long"}},
      {"biaxial:consolidation.max_time", {"s", "simulated-time limit of the consolidation (exit 3 past it)"}},
      {"biaxial:shear.strain_rate", {"1/s", "nominal axial strain rate: platen closing speed / H0 (top and base half each)"}},
      {"biaxial:shear.max_strain", {"-", "stop at this axial strain 1 - H/H0, in (0, 0.6)"}},
      {"biaxial:shear.steady_from", {"-", "steady state = mean over axial strain in [steady_from, max_strain]"}},
      {"biaxial:servo.relaxation", {"-", "servo gain factor alpha in (0, 2): the share of the stress error removed per step (core/servo.hpp)"}},
      {"biaxial:servo.max_speed", {"m/s", "servo cap on a wall's approach speed relative to its grains (consolidation; side walls in the shear)"}},
      {"biaxial:servo.integral_ratio", {"-", "integral time / proportional time constant of the PI servo; 0: proportional only"}},
      {"biaxial:servo.window", {"s", "averaging window of the side walls' accuracy in the shear (summary.json servo); 0: the inertial time d sqrt(rho / confining)"}},
      {"biaxial:contact.friction", {"-", "grain-grain Coulomb coefficient for the test; negative: the packing's"}},
      {"biaxial:contact.wall_friction", {"-", "grain-wall Coulomb coefficient for the test; negative: the packing's"}},
      {"biaxial:record.output_interval", {"s", "between rows of timeseries.csv"}},
      {"biaxial:safety.max_depth_fraction", {"-", "stop (exit 3) if a penetration exceeds this x d"}},
  };
  return d;
}

struct Command {
  const char* name;
  const char* title;
  std::vector<KeyRecord> keys;
};

// The defaults as the code has them: each reader on an empty document.
std::vector<Command> recorded() {
  ConfigFile dep("<defaults>", ""), oed("<defaults>", ""), bx("<defaults>", "");
  read_deposition_config(dep);
  read_oedometer_config(oed);
  read_biaxial_config(bx);
  return {{"deposit", "`softgrain deposit CONFIG.toml`", dep.recorded()},
          {"oedometer", "`softgrain oedometer OEDO.toml --packing RUN_DIR`", oed.recorded()},
          {"biaxial", "`softgrain biaxial BIAXIAL.toml --packing RUN_DIR`", bx.recorded()}};
}

std::string cell(const std::string& s) { return s.empty() ? "-" : s; }
}  // namespace

std::string config_reference_markdown() {
  std::ostringstream o;
  o << "# Config reference (generated)\n\n"
    << "Generated by `softgrain config-reference` from the readers in the code (defaults and accepted\n"
    << "ranges) and the unit table in `core/config_reference.cpp`; `tests/unit/test_config_reference.cpp`\n"
    << "fails when this page is stale. Regenerate with\n"
    << "`build/release/apps/softgrain config-reference > docs/config_reference.md`.\n\n"
    << "Every key is optional. Unknown keys, wrong types and out-of-range values stop with\n"
    << "`error: FILE:LINE: key: what is wrong` (exit 2). A run writes its effective config (every key)\n"
    << "to `RUN_DIR/config.toml`.\n";
  for (const Command& c : recorded()) {
    o << "\n## " << c.title << "\n\n| key | type | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
    for (const KeyRecord& k : c.keys) {
      const auto it = docs().find(std::string(c.name) + ":" + k.key);
      const KeyDoc d = it == docs().end() ? KeyDoc{"?", "(undocumented)"} : it->second;
      o << "| " << k.key << " | " << k.type << " | " << k.default_text << " | " << cell(k.range) << " | " << d.unit
        << " | " << d.meaning << " |\n";
    }
  }
  return o.str();
}

std::vector<std::string> config_reference_gaps() {
  std::vector<std::string> gaps;
  std::map<std::string, int> seen;
  for (const Command& c : recorded())
    for (const KeyRecord& k : c.keys) {
      const std::string id = std::string(c.name) + ":" + k.key;
      if (!docs().count(id)) gaps.push_back("undocumented " + id);
      seen[id]++;
    }
  for (const auto& [id, doc] : docs())
    if (!seen.count(id)) gaps.push_back("documented but never read " + id);
  return gaps;
}

}  // namespace sg
