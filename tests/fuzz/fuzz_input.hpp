#pragma once
// libFuzzer targets read files by path, as the command line does: each
// input goes to a per-process temporary file first. Only InputError may
// leave a reader; anything else (another exception, a crash, a sanitizer
// report) is a finding.
#include "geometry/input_error.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace sg::fuzz {

inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("softgrain_fuzz_" + std::to_string(getpid()) + ext)).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}

template <class F> void expect_clean(F&& read) {
  try {
    read();
  } catch (const InputError&) {
    // the one way a bad input may end
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: not an InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace sg::fuzz
