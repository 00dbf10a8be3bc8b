#pragma once
// A 64-bit FNV-1a hash of the full dynamic state (poses, velocities, walls,
// time, tangential contact history): equal hashes mean bit-identical runs.
#include "core/world.hpp"

#include <cstdint>

namespace sg {
std::uint64_t state_hash(const World& w);
}
