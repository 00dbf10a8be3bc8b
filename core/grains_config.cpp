#include "core/grains_config.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>

namespace sg {
namespace fs = std::filesystem;

namespace {

// The cap keeps a typo (or a hostile file) from asking for terabytes.
constexpr std::int64_t max_grains = 1'000'000;

std::vector<std::string> read_shapes(ConfigTable& t, const fs::path& base) {
  std::vector<std::string> out;
  for (const std::string& s : t.strings("shapes", {})) {
    const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : base / s;
    if (!fs::exists(p)) t.fail("shapes", "shape file not found: " + p.string());
    out.push_back(p.string());
  }
  return out;
}

void check_disk_size_ratio(ConfigTable& t, const char* key, double r) {
  if (r < 1 || r > 4) t.fail(key, "must be in [1, 4]");
}

}  // namespace

void read_soft_material(ConfigTable& s, DepositionConfig& c) {
  c.soft.E = s.number("E", c.soft.E, Range::positive);
  c.soft.nu = s.number("nu", c.soft.nu);
  if (!(c.soft.nu > -1 && c.soft.nu < 0.5)) s.fail("nu", "must be in (-1, 0.5) (0.5 is incompressible)");
  c.soft.density = s.number("density", c.soft.density, Range::positive);
  c.soft.maxwell.ratio = s.number("maxwell_ratio", c.soft.maxwell.ratio, Range::fraction);
  if (c.soft.maxwell.ratio >= 1)
    s.fail("maxwell_ratio", "must be < 1 (the long-term shear modulus (1 - g1) mu must stay > 0)");
  c.soft.maxwell.time = s.number("maxwell_time", c.soft.maxwell.time, Range::positive);
  c.soft_node_spacing = s.number("node_spacing", c.soft_node_spacing, Range::positive);
  if (c.soft_node_spacing > 0.25 * c.diameter)
    s.fail("node_spacing", "must be <= diameter / 4 (" + std::to_string(0.25 * c.diameter) +
                               " m) so the grain has enough nodes");
  c.soft_damping = s.number("damping", c.soft_damping, Range::non_negative);
  c.mass_scaling = s.number("mass_scaling", c.mass_scaling, Range::positive);
  if (c.mass_scaling < 1) s.fail("mass_scaling", "must be >= 1");
  c.mass_scaling_kind = s.string("mass_scaling_kind", c.mass_scaling_kind);
  if (c.mass_scaling_kind != "uniform" && c.mass_scaling_kind != "selective")
    s.fail("mass_scaling_kind", "must be \"uniform\" or \"selective\", got \"" + c.mass_scaling_kind + "\"");
}

void read_grains_table(ConfigTable& t, DepositionConfig& c, const fs::path& base) {
  const std::int64_t count = t.integer("count", c.count, 1);
  if (count > max_grains) t.fail("count", "must be <= 1000000, got " + std::to_string(count));
  c.count = static_cast<int>(count);
  c.shapes = read_shapes(t, base);
  c.diameter = t.number("diameter", c.diameter, Range::positive);
  c.disk_fraction = t.number("disk_fraction", c.disk_fraction, Range::fraction);
  c.disk_size_ratio = t.number("disk_size_ratio", c.disk_size_ratio, Range::positive);
  check_disk_size_ratio(t, "disk_size_ratio", c.disk_size_ratio);
  c.spacing = t.number("spacing", c.spacing, Range::positive);
  c.density = t.number("density", c.density, Range::positive);
  c.soft_fraction = t.number("soft_fraction", c.soft_fraction, Range::fraction);
  if (c.disk_fraction + c.soft_fraction > 1) t.fail("soft_fraction", "disk_fraction + soft_fraction must be <= 1");
  c.rigid_shape = t.string("rigid_shape", c.rigid_shape);
  if (c.rigid_shape != "polygon" && c.rigid_shape != "disk")
    t.fail("rigid_shape", "must be \"polygon\" or \"disk\", got \"" + c.rigid_shape + "\"");
  c.diameter_spread = t.number("diameter_spread", c.diameter_spread, Range::non_negative);
  if (c.diameter_spread >= 0.5) t.fail("diameter_spread", "must be < 0.5 (the smallest grain is d (1 - spread))");
  if (c.diameter_spread > 0 && c.disk_size_ratio > 1)
    t.fail("diameter_spread", "give either diameter_spread (all grains) or disk_size_ratio (disks only), not both");
  ConfigTable s = t.table("soft");
  read_soft_material(s, c);
  s.finish();
}

// Kinds of [[grains]] entries: "polygon" (the angular rigid grains of the
// shape files), "disk" (rigid discs with [contact.disk], the rubber proxy of
// seed 000), "soft" (EFG rubber discs). The generator takes the counts as
// shares of the total (count = sum, fractions = n / sum, and it rounds
// fraction * count back to n exactly).
void read_grain_classes(ConfigTable& root, DepositionConfig& c, const fs::path& base) {
  const toml::array* a = root.array("grains");
  if (a->empty()) root.fail("grains", "needs at least one [[grains]] entry");
  static const std::array<std::string, 3> kinds = {"polygon", "disk", "soft"};
  std::array<std::int64_t, 3> n{};
  std::optional<double> diameter, rigid_density;
  std::int64_t total = 0;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* e = (*a)[i].as_table();
    const std::string prefix = "grains[" + std::to_string(i) + "]";
    if (!e) root.fail("grains", prefix + " is not a table (write one [[grains]] entry per kind)");
    ConfigTable t(e, root.file(), prefix + ".", static_cast<long>(e->source().begin.line));
    if (!t.has("kind")) t.fail("kind", "missing: \"polygon\", \"disk\" or \"soft\"");
    const std::string kind = t.string("kind", "");
    std::size_t k = 0;
    while (k < kinds.size() && kinds[k] != kind) ++k;
    if (k == kinds.size()) t.fail("kind", "must be \"polygon\", \"disk\" or \"soft\", got \"" + kind + "\"");
    if (n[k] > 0) t.fail("kind", "a second entry of kind \"" + kind + "\" (one entry per kind)");
    if (!t.has("count")) t.fail("count", "missing: the number of grains of this kind");
    n[k] = t.integer("count", 0, 1);
    total += n[k];
    if (total > max_grains) t.fail("count", "the grains of all entries must be <= 1000000, got " + std::to_string(total));
    const double d = t.number("diameter", c.diameter, Range::positive);
    if (diameter && d != *diameter)
      t.fail("diameter", "must be the same in every entry (" + std::to_string(*diameter) +
                             " m before): one grain size for all kinds");
    diameter = c.diameter = d;
    if (kind == "soft") {
      read_soft_material(t, c);
    } else {
      const double rho = t.number("density", c.density, Range::positive);
      if (rigid_density && rho != *rigid_density)
        t.fail("density", "must be the same for the polygon and disk entries (" + std::to_string(*rigid_density) +
                              " kg/m^3 before): one rigid density");
      rigid_density = c.density = rho;
      if (kind == "polygon") c.shapes = read_shapes(t, base);
      if (kind == "disk") {
        c.disk_size_ratio = t.number("size_ratio", c.disk_size_ratio, Range::positive);
        check_disk_size_ratio(t, "size_ratio", c.disk_size_ratio);
      }
    }
    t.finish();
  }
  c.count = static_cast<int>(total);
  c.disk_fraction = static_cast<double>(n[1]) / static_cast<double>(total);
  c.soft_fraction = static_cast<double>(n[2]) / static_cast<double>(total);
}

}  // namespace sg
