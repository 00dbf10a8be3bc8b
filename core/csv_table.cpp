// The CSV files the runs write, read back (csv_table.hpp).
#include "core/csv_table.hpp"

#include "geometry/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace sg {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) v.push_back(f);
  if (!line.empty() && line.back() == ',') v.emplace_back();  // an empty last cell
  return v;
}

}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw InputError(path, 1, name, "column missing");
  return static_cast<std::size_t>(it - names.begin());
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot read the CSV file");
  CsvTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, 1, "", "empty CSV file");
  t.names = split(line);
  for (long row = 2; std::getline(in, line); ++row) {
    t.rows.push_back(split(line));
    if (t.rows.back().size() != t.names.size()) throw InputError(path, row, "", "row has a different number of columns");
  }
  return t;
}

std::map<std::string, std::vector<double>> read_csv_columns(const std::string& path) {
  const CsvTable csv = read_csv_table(path);
  std::map<std::string, std::vector<double>> t;
  for (const std::vector<std::string>& f : csv.rows)
    for (std::size_t k = 0; k < f.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(f[k].c_str(), &end);
      t[csv.names[k]].push_back(end == f[k].c_str() ? std::nan("") : v);
    }
  return t;
}

}  // namespace sg
