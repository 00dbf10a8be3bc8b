#include "core/dataset.hpp"

#include "core/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace sg {

bool Series::has_hold() const {
  return std::any_of(rows.begin(), rows.end(), [](const Observation& o) { return o.branch == Branch::hold; });
}

const Series* Dataset::find(const std::string& n) const {
  for (const Series& s : series)
    if (s.name == n) return &s;
  return nullptr;
}

double number_fraction(double fv, double d_rigid, double d_soft) {
  // Grain counts are volume / grain area: n_s / n = (fv / d_s^2) / (fv / d_s^2 + (1 - fv) / d_r^2).
  const double ns = fv / (d_soft * d_soft), nr = (1 - fv) / (d_rigid * d_rigid);
  return ns + nr > 0 ? ns / (ns + nr) : 0;
}

namespace {

// Factor from a stated unit to SI; 0 for an unknown unit.
double stress_unit(const std::string& u) {
  if (u == "Pa") return 1;
  if (u == "kPa") return 1e3;
  if (u == "MPa") return 1e6;
  return 0;
}

// Factor from a stated time unit to s; 0 for an unknown unit.
double time_unit(const std::string& u) {
  if (u == "s") return 1;
  if (u == "min") return 60;
  if (u == "h") return 3600;
  return 0;
}

struct ColumnSpec {
  std::string name, unit;
  double factor = 1;
};

// [series.columns]: name = unit. sigma_v and void_ratio are required.
std::vector<ColumnSpec> read_columns(ConfigTable& t) {
  ConfigTable c = t.table("columns");
  std::vector<ColumnSpec> cols;
  for (const std::string& k : c.keys()) {
    ColumnSpec s{k, c.string(k, ""), 1};
    if (k == "sigma_v" || k == "sigma_h") {
      s.factor = stress_unit(s.unit);
      if (s.factor == 0) c.fail(k, "unknown unit \"" + s.unit + "\" (Pa, kPa or MPa)");
    } else if (k == "void_ratio") {
      if (s.unit != "-") c.fail(k, "unknown unit \"" + s.unit + "\" (a void ratio is \"-\")");
    } else if (k == "branch") {
      if (s.unit != "-") c.fail(k, "unknown unit \"" + s.unit + "\" (branch is text: \"-\")");
    } else if (k == "time") {
      s.factor = time_unit(s.unit);
      if (s.factor == 0) c.fail(k, "unknown unit \"" + s.unit + "\" (s, min or h)");
    } else {
      c.fail(k, "unknown column (sigma_v, void_ratio, sigma_h, branch, time)");
    }
    cols.push_back(s);
  }
  for (const char* need : {"sigma_v", "void_ratio"}) {
    bool found = false;
    for (const ColumnSpec& s : cols) found = found || s.name == need;
    if (!found) t.fail("columns", std::string("must state the unit of column ") + need);
  }
  c.finish();
  return cols;
}

// The protocol keys of one [[series]]; errors name what the simulator cannot run.
SeriesProtocol read_protocol(ConfigTable& t) {
  SeriesProtocol p;
  p.test = t.string("test", p.test);
  if (p.test != "oedometer") t.fail("test", "\"" + p.test + "\": the simulator runs only \"oedometer\" series");
  p.initial_state = t.string("initial_state", p.initial_state);
  if (p.initial_state != "deposited")
    t.fail("initial_state", "\"" + p.initial_state + "\": only \"deposited\" (gravity deposition in the box) can be simulated");
  p.piston_speed = t.number("piston_speed", 0, Range::positive);
  if (p.piston_speed > 1) t.fail("piston_speed", "must be <= 1 m/s (an oedometer, not an impact)");
  p.width = t.number("width", 0, Range::positive);
  p.height = t.number("height", 0, Range::positive);
  p.diameter = t.number("diameter", 0, Range::positive);
  p.soft_diameter = t.number("soft_diameter", p.diameter, Range::positive);
  p.diameter_spread = t.number("diameter_spread", 0, Range::non_negative);
  if (p.diameter_spread >= 0.5) t.fail("diameter_spread", "must be < 0.5");
  const double dmax = std::max(p.diameter, p.soft_diameter) * (1 + p.diameter_spread);
  if (p.width < 5 * dmax) t.fail("width", "narrower than 5 grain diameters: too few grains across to simulate");
  if (p.height < 3 * dmax) t.fail("height", "lower than 3 grain diameters: too few grains to simulate");
  if (p.width * p.height / (dmax * dmax) > 20000) t.fail("width", "more than ~20000 grains: too large for a diagnosis");
  const double f = t.number("soft_fraction", 0, Range::fraction);
  const std::string basis = t.string("fraction_basis", "number");
  if (basis == "number")
    p.soft_fraction = f;
  else if (basis == "volume")
    p.soft_fraction = number_fraction(f, p.diameter, p.soft_diameter);
  else
    t.fail("fraction_basis", "\"" + basis + "\": must be \"number\" or \"volume\"");
  return p;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

double parse_value(const std::string& file, long line, const std::string& col, const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size()) throw InputError(file, line, col, "not a number: \"" + cell + "\"");
  if (!std::isfinite(v)) throw InputError(file, line, col, "NaN or infinite value");
  return v;
}

// The whole CSV, read in chunks up to a cap: a path from the manifest may
// name anything, and /dev/zero never ends a line. 64 MiB is ~2 million rows,
// far beyond a measured series.
std::string read_csv_text(const std::string& file) {
  constexpr std::size_t cap = std::size_t(64) << 20, chunk = std::size_t(1) << 16;
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file, 0, "file", "is a directory, not the series CSV");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "file", "cannot read the series CSV");
  std::string text;
  while (in) {
    const std::size_t at = text.size();
    text.resize(at + chunk);
    in.read(text.data() + at, static_cast<std::streamsize>(chunk));
    text.resize(at + static_cast<std::size_t>(in.gcount()));
    if (text.size() > cap) throw InputError(file, 0, "file", "larger than 64 MiB: not a series of observations");
  }
  return text;
}

Branch parse_branch(const std::string& file, long line, const std::string& cell) {
  if (cell == "load") return Branch::load;
  if (cell == "unload") return Branch::unload;
  if (cell == "hold") return Branch::hold;
  throw InputError(file, line, "branch", "\"" + cell + "\": must be load, unload or hold");
}

// [s] of a hold row: its time since the hold began, >= 0 (time: the
// column's spec, null when the manifest states none).
double hold_time(const std::string& file, long line, const ColumnSpec* time, const std::string& cell) {
  if (!time) throw InputError(file, line, "time", "a hold row needs the time since the hold began (state the column's unit)");
  const double t = parse_value(file, line, "time", cell) * time->factor;
  if (t < 0) throw InputError(file, line, "time", "must be >= 0 (time since the hold began)");
  return t;
}

// Along a branch: sigma_v increases while loading (past a hold's stress
// too) and decreases while unloading; a hold keeps the stress of its first
// row (within 2%, a creep test's servo) with time increasing, and follows
// loading to that stress.
// hold_stress: of the hold under way (its first row's), set when one starts.
void check_order(const Series& s, const Observation& o, double& hold_stress) {
  if (s.rows.empty()) {
    if (o.branch != Branch::load) throw InputError(s.file, o.line, "branch", "a series starts with loading");
    return;
  }
  const Observation& prev = s.rows.back();
  if (o.branch == Branch::load && (prev.branch == Branch::load || prev.branch == Branch::hold) && !(o.sigma_v > prev.sigma_v))
    throw InputError(s.file, o.line, "sigma_v", "not increasing along the loading branch");
  if (o.branch == Branch::unload && prev.branch == Branch::unload && !(o.sigma_v < prev.sigma_v))
    throw InputError(s.file, o.line, "sigma_v", "not decreasing along the unloading branch");
  if (o.branch != Branch::hold) return;
  if (prev.branch == Branch::hold) {
    if (std::abs(o.sigma_v / hold_stress - 1) > 0.02)
      throw InputError(s.file, o.line, "sigma_v", "a hold keeps its stress: more than 2% from the hold's first row");
    if (!(o.time > prev.time)) throw InputError(s.file, o.line, "time", "not increasing along the hold");
  } else if (prev.branch != Branch::load || o.sigma_v < 0.98 * prev.sigma_v) {
    throw InputError(s.file, o.line, "branch", "a hold follows loading to its stress (the previous row)");
  } else {
    hold_stress = o.sigma_v;
  }
}

// Rows of one CSV: a header naming the columns, then one observation per line.
void read_rows(Series& s, const std::vector<ColumnSpec>& cols) {
  std::istringstream in(read_csv_text(s.file));
  std::string text;
  long line = 0;
  std::map<std::string, int> at;
  double hold_stress = 0;  // [Pa] of the hold under way
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos || text[0] == '#') continue;
    const std::vector<std::string> cells = split_csv(text);
    if (at.empty()) {  // the header
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (!at.emplace(cells[i], static_cast<int>(i)).second)
          throw InputError(s.file, line, cells[i].empty() ? "(empty name)" : cells[i], "named twice in the header");
      for (const ColumnSpec& c : cols)
        if (!at.count(c.name)) throw InputError(s.file, line, c.name, "missing column (the manifest states its unit)");
      continue;
    }
    if (cells.size() != at.size())
      throw InputError(s.file, line, "row", std::to_string(cells.size()) + " cells, the header has " + std::to_string(at.size()));
    Observation o;
    o.line = line;
    o.sigma_h = std::nan("");
    std::string time_cell;
    const ColumnSpec* time = nullptr;
    for (const ColumnSpec& c : cols) {
      const std::string& cell = cells[at[c.name]];
      if (c.name == "branch") {
        o.branch = parse_branch(s.file, line, cell);
        continue;
      }
      if (c.name == "time") {  // read below: only hold rows need one
        time_cell = cell, time = &c;
        continue;
      }
      const double v = parse_value(s.file, line, c.name, cell) * c.factor;
      if (c.name == "sigma_v") o.sigma_v = v;
      if (c.name == "void_ratio") o.void_ratio = v;
      if (c.name == "sigma_h") o.sigma_h = v;
    }
    if (o.sigma_v <= 0) throw InputError(s.file, line, "sigma_v", "must be > 0 (a compression test)");
    if (o.void_ratio <= 0) throw InputError(s.file, line, "void_ratio", "must be > 0");
    if (o.branch == Branch::hold) o.time = hold_time(s.file, line, time, time_cell);
    check_order(s, o, hold_stress);
    s.rows.push_back(o);
  }
  if (s.rows.size() < 3) throw InputError(s.file, line, "rows", "fewer than 3 observations");
}

}  // namespace

Dataset read_dataset(const std::string& manifest) {
  ConfigFile file(manifest);
  ConfigTable root = file.root();
  Dataset d;
  d.source = manifest;
  {
    ConfigTable t = root.table("dataset");
    d.name = t.string("name", fs::path(manifest).stem().string());
    d.description = t.string("description", "");
    d.synthetic = t.boolean("synthetic", false);
    t.finish();
  }
  const toml::array* list = root.array("series");
  if (!list || list->empty()) root.fail("series", "no [[series]] in the manifest");
  const fs::path base = fs::path(manifest).parent_path();
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::table* tab = list->get(i)->as_table();
    const long line = static_cast<long>(list->get(i)->source().begin.line);
    if (!tab) throw InputError(manifest, line, "series", "expected [[series]] tables");
    ConfigTable t(tab, manifest, "series[" + std::to_string(i) + "].", line);
    Series s;
    s.line = line;
    s.name = t.string("name", "");
    if (s.name.empty()) t.fail("name", "every series needs a name");
    if (d.find(s.name)) t.fail("name", "\"" + s.name + "\" is used twice");
    const std::string csv = t.string("file", "");
    if (csv.empty()) t.fail("file", "every series needs its CSV file");
    s.file = (fs::path(csv).is_absolute() ? fs::path(csv) : base / csv).string();
    s.protocol = read_protocol(t);
    const std::vector<ColumnSpec> cols = read_columns(t);
    for (const ColumnSpec& c : cols) s.has_sigma_h = s.has_sigma_h || c.name == "sigma_h";
    t.finish();
    read_rows(s, cols);
    d.series.push_back(std::move(s));
  }
  root.finish();
  return d;
}

const char* branch_name(Branch b) {
  switch (b) {
    case Branch::load: return "load";
    case Branch::unload: return "unload";
    case Branch::hold: return "hold";
  }
  return "load";
}

std::string manifest_series_toml(const Series& s, const std::string& csv_name) {
  std::ostringstream o;
  o.precision(10);
  const SeriesProtocol& p = s.protocol;
  o << "[[series]]\nname = \"" << s.name << "\"\nfile = \"" << csv_name << "\"\ntest = \"" << p.test
    << "\"\nsoft_fraction = " << p.soft_fraction << "\nfraction_basis = \"number\"\npiston_speed = " << p.piston_speed
    << "  # m/s\nwidth = " << p.width << "  # m\nheight = " << p.height << "  # m\ndiameter = " << p.diameter
    << "  # m\nsoft_diameter = " << p.soft_diameter << "  # m\ndiameter_spread = " << p.diameter_spread
    << "\ninitial_state = \"" << p.initial_state << "\"\ncolumns = { sigma_v = \"kPa\", void_ratio = \"-\""
    << (s.has_sigma_h ? ", sigma_h = \"kPa\"" : "") << ", branch = \"-\"" << (s.has_hold() ? ", time = \"s\"" : "") << " }\n\n";
  return o.str();
}

std::string series_csv(const Series& s) {
  std::ostringstream o;
  o.precision(8);
  const bool hold = s.has_hold();
  o << "sigma_v,void_ratio" << (s.has_sigma_h ? ",sigma_h" : "") << ",branch" << (hold ? ",time" : "") << "\n";
  for (const Observation& r : s.rows) {
    o << r.sigma_v / 1e3 << ',' << r.void_ratio;
    if (s.has_sigma_h) o << ',' << r.sigma_h / 1e3;
    o << ',' << branch_name(r.branch);
    if (hold) o << ',';
    if (hold && r.branch == Branch::hold) o << r.time;  // [s]; empty on the other rows
    o << '\n';
  }
  return o.str();
}

}  // namespace sg
