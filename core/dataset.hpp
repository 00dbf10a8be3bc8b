#pragma once
// Measured data (DESIGN.md section 7, docs/dataset.md): a TOML manifest
// listing series, each with the protocol it was measured under and a CSV of
// observations with stated units. Everything is checked on reading: a
// missing column, an unknown unit, a NaN, a stress that is not monotone
// along a branch, or a protocol the simulator cannot run is one InputError
// naming the file, the line and the column, before anything runs.
#include <string>
#include <vector>

namespace sg {

// How a series was measured (what the simulation must reproduce).
struct SeriesProtocol {
  std::string test = "oedometer";     // the only test the workflow runs so far
  double soft_fraction = 0;           // [-] rubber grains BY NUMBER (converted from volume on reading)
  double piston_speed = 0;            // [m/s] loading rate
  double width = 0, height = 0;       // [m] sample width, and height at the first measured stress
  double diameter = 0;                // [m] equivalent diameter of the rigid grains
  double soft_diameter = 0;           // [m] of the rubber grains (= diameter when not given)
  double diameter_spread = 0;         // [-] sizes uniform over d (1 -+ spread)
  std::string initial_state = "deposited";  // gravity-deposited in the box, then loaded
};

// hold: a creep stage, the vertical stress held constant (the rows' time
// column says when, from the start of the hold).
enum class Branch { load, unload, hold };

struct Observation {
  double sigma_v = 0;     // [Pa] vertical stress
  double void_ratio = 0;  // [-]
  double sigma_h = 0;     // [Pa] lateral stress; NaN when the series has none
  Branch branch = Branch::load;
  long line = 0;          // line in the CSV
  double time = 0;        // [s] since the hold began (hold rows; 0 on the others)
};

struct Series {
  std::string name;
  std::string file;       // the CSV (resolved against the manifest)
  long line = 0;          // line of the series in the manifest
  SeriesProtocol protocol;
  bool has_sigma_h = false;
  std::vector<Observation> rows;
  bool has_hold() const;  // creep rows (branch = hold, with a time column)
};

struct Dataset {
  std::string source;     // the manifest
  std::string name, description;
  bool synthetic = false; // made by a model, not measured (stated in reports)
  std::vector<Series> series;
  const Series* find(const std::string& name) const;
};

Dataset read_dataset(const std::string& manifest);  // InputError

const char* branch_name(Branch b);  // "load", "unload", "hold"

// Number fraction of rubber from a volume (area) fraction, for two sizes.
double number_fraction(double volume_fraction, double d_rigid, double d_soft);

// Writes a manifest entry and CSV in the format read_dataset reads (used by
// the synthetic-data generators of tests and docs; units: kPa).
std::string manifest_series_toml(const Series& s, const std::string& csv_name);
std::string series_csv(const Series& s);

}  // namespace sg
