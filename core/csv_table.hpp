#pragma once
// The CSV files the runs write (timeseries.csv, sweep.csv), read back: one
// header row of column names, comma-separated cells kept as text. Shared by
// the figures (apps/run_figures), the curve comparison (oedometer_curves) and
// the diagnosis (series_simulation).
#include <map>
#include <string>
#include <vector>

namespace sg {

struct CsvTable {
  std::string path;
  std::vector<std::string> names;               // header row
  std::vector<std::vector<std::string>> rows;   // each with names.size() cells; rows[0] is line 2
  // Index of the column `name`; InputError (path, line 1, name) if missing.
  std::size_t column(const std::string& name) const;
};

// InputError (file, line) if the file cannot be read, is empty or has a row
// with a different number of cells than the header.
CsvTable read_csv_table(const std::string& path);

// The table's columns as numbers by header name; a text cell (timeseries.csv's
// branch: load, unload) is NaN. The errors of read_csv_table.
std::map<std::string, std::vector<double>> read_csv_columns(const std::string& path);

}  // namespace sg
