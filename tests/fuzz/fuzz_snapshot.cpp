// Fuzzes the HDF5 snapshot reader (core/snapshot.cpp, used by `pores`).
#include "core/snapshot.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sg::fuzz::input_file(data, size, ".h5");
  sg::fuzz::expect_clean([&] { sg::read_snapshot(path); });
  return 0;
}
