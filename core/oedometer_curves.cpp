// Two e-sigma_v curves side by side (oedometer_curves.hpp).
#include "core/oedometer_curves.hpp"

#include "geometry/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace sg {

double void_ratio_at(const std::vector<OedometerRecord>& all, double sigma, int half) {
  std::vector<const OedometerRecord*> r;
  for (const OedometerRecord& q : all)
    if (q.branch == OedometerBranch::load) r.push_back(&q);
  const int n = static_cast<int>(r.size());
  std::vector<double> s(n);
  for (int k = 0; k < n; ++k) {
    double sum = 0;
    int cnt = 0;
    for (int j = std::max(0, k - half); j <= std::min(n - 1, k + half); ++j) sum += r[j]->sigma_v, ++cnt;
    s[k] = sum / cnt;
  }
  for (int k = 1; k < n; ++k)
    if (s[k - 1] < sigma && s[k] >= sigma) {
      const double t = (sigma - s[k - 1]) / (s[k] - s[k - 1]);
      return r[k - 1]->void_ratio + t * (r[k]->void_ratio - r[k - 1]->void_ratio);
    }
  return std::nan("");
}

CurveDifference compare_curves(const std::vector<OedometerRecord>& a, const std::vector<OedometerRecord>& b,
                               double lo, double hi, int half) {
  CurveDifference d;
  d.lo = lo, d.hi = hi;
  for (double s = lo; s <= hi; s *= 1.02) {
    const double ea = void_ratio_at(a, s, half), eb = void_ratio_at(b, s, half);
    if (std::isnan(ea) || std::isnan(eb)) continue;
    ++d.compared;
    const double dev = std::abs(ea - eb) / eb;
    if (dev > d.worst) d.worst = dev, d.at = s;
  }
  return d;
}

double quasi_static_stress(double speed, double height, double diameter, double density, double limit) {
  const double root = speed * diameter / (height * limit);  // sqrt(sigma / rho) [m/s] at I = limit
  return density * root * root;
}

namespace {

// The header's column indices by name.
std::map<std::string, std::size_t> header_columns(const std::string& line) {
  std::map<std::string, std::size_t> at;
  std::stringstream h(line);
  std::string name;
  for (std::size_t k = 0; std::getline(h, name, ','); ++k) at[name] = k;
  return at;
}

}  // namespace

std::vector<OedometerRecord> read_oedometer_series(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "file", "cannot read the oedometer's timeseries.csv");
  std::string line;
  std::getline(in, line);
  const std::map<std::string, std::size_t> at = header_columns(line);
  const char* names[] = {"time_s", "height_m", "sigma_v_Pa", "void_ratio", "max_depth_m", "inertial_number", "branch_id"};
  std::vector<std::size_t> col;
  for (const char* n : names) {
    const auto it = at.find(n);
    if (it == at.end()) throw InputError(path, 1, n, "column missing: not an oedometer timeseries.csv");
    col.push_back(it->second);
  }
  std::vector<OedometerRecord> out;
  for (long row = 2; std::getline(in, line); ++row) {
    std::vector<std::string> cells;
    std::stringstream r(line);
    for (std::string c; std::getline(r, c, ',');) cells.push_back(c);
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const std::string cell = col[k] < cells.size() ? cells[col[k]] : "";
      char* end = nullptr;
      v[k] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size()) throw InputError(path, row, names[k], "not a number: \"" + cell + "\"");
    }
    if (v[6] != 0 && v[6] != 1 && v[6] != 2 && v[6] != 3) throw InputError(path, row, "branch_id", "must be 0, 1, 2 or 3 (load, hold, unload, reload)");
    OedometerRecord q;
    q.time = v[0], q.height = v[1], q.sigma_v = v[2], q.void_ratio = v[3], q.max_depth = v[4], q.inertial = v[5];
    q.branch = static_cast<OedometerBranch>(static_cast<int>(v[6]));
    out.push_back(q);
  }
  return out;
}

}  // namespace sg
