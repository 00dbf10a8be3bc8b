// Fuzzes the checkpoint reader (core/checkpoint.cpp) against the 6-grain
// packing of tests/fuzz/seed_config.toml (the seed corpus is its checkpoint).
#include "core/checkpoint.hpp"
#include "core/deposition.hpp"
#include "fuzz_input.hpp"

namespace {
const sg::World& packing() {
  static const sg::World w = [] {
    sg::DepositionConfig c;
    c.max_time = 0.02;
    c.box_width = 0.3;
    c.box_height = 0.3;
    c.count = 6;
    c.disk_fraction = 0.34;
    return sg::build_deposition(c);
  }();
  return w;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sg::fuzz::input_file(data, size, ".h5");
  sg::World w = packing();
  sg::fuzz::expect_clean([&] { sg::read_checkpoint(path, w); });
  return 0;
}
