// Fuzzes the measured-data reader (core/dataset.cpp): the dataset.toml
// manifest and the CSVs its [[series]] name. One input is the manifest,
// then up to three CSVs, separated by NUL bytes (neither format has a
// use for one); they go to a.csv, b.csv, c.csv in a per-process directory,
// so a manifest that names one of them reads the fuzzed text. A part that
// is not in the input is not on disk either (a missing CSV is a case too).
#include "core/dataset.hpp"
#include "fuzz_input.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace fs = std::filesystem;

namespace {
const fs::path& work_dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("softgrain_fuzz_dataset_" + std::to_string(getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

void put(const fs::path& path, std::string_view text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(text.data(), static_cast<std::streamsize>(text.size()));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& dir = work_dir();
  const char* names[] = {"dataset.toml", "a.csv", "b.csv", "c.csv"};
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (std::size_t part = 0; part < 4; ++part) {
    const fs::path path = dir / names[part];
    if (rest.data() == nullptr) {  // no such part in this input
      fs::remove(path);
      continue;
    }
    const std::size_t cut = part < 3 ? rest.find('\0') : std::string_view::npos;
    put(path, rest.substr(0, cut));
    rest = cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 1);
  }
  sg::fuzz::expect_clean([&] { sg::read_dataset((dir / names[0]).string()); });
  return 0;
}
