// [[grains]] entries (one per kind: polygon, disk, soft) against the table
// form [grains] + soft_fraction (issue 3): the same config, the same built
// grains, the written config.toml reads back to it, and bad entries are one
// error at their line and key.
#include "core/config.hpp"
#include "core/deposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace sg {
namespace {

DepositionConfig config(const std::string& text) {
  ConfigFile f("<test>", text);
  return read_deposition_config(f);
}

int count_kind(const World& w, BodyKind k) {
  int n = 0;
  for (BodyKind b : w.bodies().kind) n += b == k;
  return n;
}

const char* classes =
    "[box]\nwidth = 0.6\nheight = 1.6\n"
    "[[grains]]\nkind = \"polygon\"\ncount = 140\ndensity = 2600\n"
    "[[grains]]\nkind = \"soft\"\ncount = 60\nE = 4e6\nnu = 0.49\ndensity = 1100\nnode_spacing = 0.005\ndamping = 200\n";

const char* table =
    "[box]\nwidth = 0.6\nheight = 1.6\n"
    "[grains]\ncount = 200\ndensity = 2600\nsoft_fraction = 0.3\n"
    "[grains.soft]\nE = 4e6\nnu = 0.49\ndensity = 1100\nnode_spacing = 0.005\ndamping = 200\n";

void expect_same_grains(const DepositionConfig& a, const DepositionConfig& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.shapes, b.shapes);
  EXPECT_EQ(a.diameter, b.diameter);
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(std::lround(a.soft_fraction * a.count), std::lround(b.soft_fraction * b.count));
  EXPECT_EQ(std::lround(a.disk_fraction * a.count), std::lround(b.disk_fraction * b.count));
  EXPECT_EQ(a.soft.E, b.soft.E);
  EXPECT_EQ(a.soft.nu, b.soft.nu);
  EXPECT_EQ(a.soft.density, b.soft.density);
  EXPECT_EQ(a.soft_node_spacing, b.soft_node_spacing);
  EXPECT_EQ(a.soft_damping, b.soft_damping);
}

TEST(GrainsConfig, EntriesPerKindEqualTheTableForm) {
  const DepositionConfig a = config(classes), b = config(table);
  expect_same_grains(a, b);
  const World w = build_deposition(a);
  EXPECT_EQ(count_kind(w, BodyKind::soft), 60);
  EXPECT_EQ(count_kind(w, BodyKind::polygon), 140);
  EXPECT_EQ(w.bodies().kind, build_deposition(b).bodies().kind);  // same kinds on the same slots
}

TEST(GrainsConfig, TheCountsAreKeptExactly) {
  // count = sum, fraction = n / sum: the generator's lround(fraction * count)
  // must give n back for every split.
  for (int total = 1; total <= 2000; total += 7)
    for (int n = 0; n <= total; ++n)
      ASSERT_EQ(std::lround(static_cast<double>(n) / total * total), n) << n << " of " << total;
  const DepositionConfig c = config(
      "[[grains]]\nkind = \"disk\"\ncount = 7\nsize_ratio = 1.5\n[[grains]]\nkind = \"polygon\"\ncount = 3\n"
      "[[grains]]\nkind = \"soft\"\ncount = 13\n");
  const World w = build_deposition(c);
  EXPECT_EQ(count_kind(w, BodyKind::disk), 7);
  EXPECT_EQ(count_kind(w, BodyKind::polygon), 3);
  EXPECT_EQ(count_kind(w, BodyKind::soft), 13);
  EXPECT_EQ(c.disk_size_ratio, 1.5);
}

TEST(GrainsConfig, WrittenConfigReadsBackToTheEntries) {
  DepositionConfig a = config(classes);
  ConfigFile f("<written>", to_toml(a));
  const DepositionConfig b = read_deposition_config(f);
  // to_toml spells out the default shape files (as absolute paths).
  for (const std::string& s : default_shape_files()) a.shapes.push_back(std::filesystem::absolute(s).string());
  expect_same_grains(b, a);
}

// The example in the entries form deposits the same grains on the same
// slots as the table-form example: identical effective configs but for the
// source line.
TEST(GrainsConfig, ExampleInBothFormsIsOneConfig) {
  auto effective = [](const std::string& name) {
    std::string t = to_toml(read_deposition_config(SOFTGRAIN_SOURCE_DIR "/data/examples/" + name));
    return t.substr(t.find('\n', t.find("# source:")));
  };
  EXPECT_EQ(effective("deposit_200_srm30_entries.toml"), effective("deposit_200_srm30.toml"));
}

void expect_error(const std::string& text, const std::string& what) {
  try {
    config(text);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), what);
  }
}

TEST(GrainsConfig, BadEntriesAreOneErrorAtTheirLine) {
  const std::string poly = "[[grains]]\nkind = \"polygon\"\ncount = 5\n";
  expect_error(poly + "[[grains]]\nkind = \"soft\"\ncount = 3\nnu = 0.5\n",
               "<test>:7: grains[1].nu: must be in (-1, 0.5) (0.5 is incompressible)");
  expect_error(poly + "[[grains]]\nkind = \"soft\"\ncount = 3\nnode_spacing = 0.02\n",
               "<test>:7: grains[1].node_spacing: must be <= diameter / 4 (0.010000 m) so the grain has enough nodes");
  expect_error(poly + "[[grains]]\nkind = \"soft\"\ncount = 3\nmass_scaling_kind = \"modal\"\n",
               "<test>:7: grains[1].mass_scaling_kind: must be \"uniform\" or \"selective\", got \"modal\"");
  expect_error(poly + "[[grains]]\nkind = \"gravel\"\ncount = 3\n",
               "<test>:5: grains[1].kind: must be \"polygon\", \"disk\" or \"soft\", got \"gravel\"");
  expect_error(poly + "[[grains]]\ncount = 3\n", "<test>:4: grains[1].kind: missing: \"polygon\", \"disk\" or \"soft\"");
  expect_error(poly + "[[grains]]\nkind = \"soft\"\n", "<test>:4: grains[1].count: missing: the number of grains of this kind");
  expect_error(poly + "[[grains]]\nkind = \"polygon\"\ncount = 3\n",
               "<test>:5: grains[1].kind: a second entry of kind \"polygon\" (one entry per kind)");
  expect_error(poly + "[[grains]]\nkind = \"soft\"\ncount = 3\ndiameter = 0.05\n",
               "<test>:7: grains[1].diameter: must be the same in every entry (0.040000 m before): one grain size for all kinds");
  expect_error(poly + "[[grains]]\nkind = \"disk\"\ncount = 3\ndensity = 1000\n",
               "<test>:7: grains[1].density: must be the same for the polygon and disk entries (2650.000000 kg/m^3 before): one rigid density");
  expect_error(poly + "[[grains]]\nkind = \"soft\"\ncount = 0\n", "<test>:6: grains[1].count: must be >= 1, got 0");
  expect_error(poly + "[[grains]]\nkind = \"soft\"\ncount = 3\nshapes = []\n", "<test>:7: grains[1].shapes: unknown key");
  expect_error("grains = []\n", "<test>:1: grains: needs at least one [[grains]] entry");
  expect_error("grains = [1]\n", "<test>:1: grains: grains[0] is not a table (write one [[grains]] entry per kind)");
}

}  // namespace
}  // namespace sg
