// Fuzzes the TOML config reader (core/config.cpp through the deposition's
// key table): any text must end as a DepositionConfig or an InputError.
#include "core/deposition.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sg::fuzz::input_file(data, size, ".toml");
  sg::fuzz::expect_clean([&] { sg::read_deposition_config(path); });
  return 0;
}
