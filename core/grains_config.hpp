#pragma once
// The grains of a deposition config, in either of its two forms:
//
//   [grains] count = 200, soft_fraction = 0.3, [grains.soft] E = ...
//     (one table: the total and the share of each kind by number), or
//   [[grains]] kind = "polygon", count = 140, ...
//   [[grains]] kind = "soft", count = 60, E = 5e6, nu = 0.495, ...
//     (one entry per kind of grain, with its count and its material).
//
// Both fill the same DepositionConfig; the effective config.toml a run
// writes is always the table form, which reads back to the same config.
#include "core/config.hpp"
#include "core/deposition.hpp"

#include <filesystem>

namespace sg {

// [grains] (table form); base anchors relative shape paths.
void read_grains_table(ConfigTable& t, DepositionConfig& c, const std::filesystem::path& base);

// [[grains]] (one entry per kind): at most one entry of each kind, counts
// >= 1, one diameter for all, one density for the rigid kinds.
void read_grain_classes(ConfigTable& root, DepositionConfig& c, const std::filesystem::path& base);

// The rubber of [grains.soft] or of a [[grains]] kind = "soft" entry; the
// caller finishes the table.
void read_soft_material(ConfigTable& s, DepositionConfig& c);

}  // namespace sg
