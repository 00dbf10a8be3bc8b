#pragma once
// Pictures of a snapshot drawn with OpenCV: grains filled by kind or by a
// field, soft grains with their deformed ring (contours/xy, the interpolated
// boundary, not the nodal parameters), walls, and optional force chains
// between grain centres with line width proportional to the pair force.
#include "core/snapshot.hpp"

#include <opencv2/core.hpp>

#include <string>

namespace sg::app {

enum class Colouring { kind, speed, omega, material };

struct RenderOptions {
  Colouring colour = Colouring::kind;
  bool forces = false;      // force chains
  int width = 1000;         // [px] picture width (the height follows the aspect)
  double max_line = 6;      // [px] force-chain width of the largest pair force
  std::string title;        // empty: time and counts
};

cv::Mat3b render_snapshot(const SnapshotData& s, const RenderOptions& o);

// Parses "kind", "speed", "omega", "material"; false when unknown.
bool parse_colouring(const std::string& name, Colouring& c);

}  // namespace sg::app
