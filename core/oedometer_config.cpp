// The oedometer's configuration (docs/oedometer.md): reading it with line-
// numbered errors, and writing the effective configuration of a run.
#include "core/oedometer.hpp"

#include "core/config.hpp"

#include <sstream>

namespace sg {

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
    c.checkpoint_interval = t.number("checkpoint_interval", c.checkpoint_interval, Range::non_negative);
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

std::string to_toml(const OedometerConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# softgrain oedometer: effective configuration\n# source: " << c.source << "\n\n"
    << "[piston]\nvelocity = " << c.velocity << "  # m/s\ngap = " << c.gap << "  # m\n\n"
    << "[stop]\ne_min = " << c.e_min << "\ne_max = " << c.e_max << "\nrelative_density = " << c.relative_density << "\nmeasure = \"" << c.measure << '"'
    << "\nmax_stress = " << c.max_stress << "  # Pa\nmax_strain = " << c.max_strain << "\nmax_time = " << c.max_time
    << "  # s\n\n[record]\noutput_interval = " << c.output_interval << "  # s\ncheckpoint_interval = " << c.checkpoint_interval << "  # s\npermeability_px_per_d50 = "
    << c.permeability_px_per_d50 << "\npermeability_grain_scale = " << c.permeability_grain_scale << "\n\n"
    << "[index]\nstress_min = " << c.index_stress_min << "  # Pa\nstress_max = " << c.index_stress_max
    << "  # Pa\n\n[safety]\nmax_depth_fraction = " << c.max_depth_fraction << "\n\n[hold]\nstress = " << c.hold_stress
    << "  # Pa, 0: off\nduration = " << c.hold_duration << "  # s\nrelaxation = " << c.hold_relaxation << "\nintegral_ratio = " << c.hold_integral_ratio
    << "\nwindow = " << c.hold_window << "  # s, 0: inertial time"
    << "\n\n[cycle]\nunload_at = " << c.unload_at << "  # Pa, 0: off\nunload_to = " << c.unload_to << "  # Pa\n";
  return o.str();
}

}  // namespace sg
