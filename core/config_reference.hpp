#pragma once
// The config reference (docs/config_reference.md), generated from the code:
// each reader runs on an empty document and records every key it asks for
// with its default and range (core/config.hpp KeyRecord); units and meanings
// come from one table here. A test regenerates the page and compares it with
// the committed one, so neither the defaults nor the key list can drift.
#include <string>
#include <vector>

namespace sg {

std::string config_reference_markdown();

// Keys a reader asks for that the table does not describe, and described
// keys that no reader asks for ("deposit: grains.count"); empty when in step.
std::vector<std::string> config_reference_gaps();

}  // namespace sg
