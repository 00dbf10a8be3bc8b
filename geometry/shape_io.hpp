#pragma once
// Shape files (TOML, format in docs/shapes.md): one rigid grain outline in
// its body frame, in metres.
#include <cstdint>
#include <string>

#include "geometry/descriptors.hpp"

namespace sg::geom {

struct ShapeFile {
  std::string name;
  Contour outline;               // [m] counter-clockwise, centroid at the origin
  ShapeDescriptors descriptors;  // measured by describe(outline)
  std::uint64_t seed = 0;        // generator seed; 0 = not generated / unknown
  std::string source;            // free text: where the outline came from
};

// Writes path + ".tmp", then renames it over path, so a reader never sees a
// half-written file. The outline is made counter-clockwise and recentred on
// its centroid, and [descriptors] is recomputed with describe(), so the
// file always satisfies the format whatever s.descriptors holds. Throws
// std::invalid_argument for an invalid outline or a seed above 2^63 - 1
// (TOML integers are signed 64-bit), std::runtime_error on I/O failure.
void write_shape_file(const std::string& path, const ShapeFile& s);

// Validates the file and throws sg::InputError (file, line, key) on bad
// input. Clockwise outlines are accepted and reversed; the outline is
// recentred on its centroid; descriptors are recomputed (the file's
// [descriptors] table is informational). A missing name defaults to the
// file stem.
ShapeFile read_shape_file(const std::string& path);

}  // namespace sg::geom
