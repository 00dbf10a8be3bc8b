// Two e-sigma_v curves side by side (oedometer_curves.hpp).
#include "core/oedometer_curves.hpp"

#include "core/csv_table.hpp"
#include "geometry/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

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

std::vector<OedometerRecord> read_oedometer_series(const std::string& path) {
  const CsvTable t = read_csv_table(path);
  const char* names[] = {"time_s", "height_m", "sigma_v_Pa", "sigma_h_Pa", "void_ratio", "max_depth_m",
                         "inertial_number", "branch_id"};
  constexpr int n = sizeof(names) / sizeof(names[0]);
  std::size_t col[n];
  for (int k = 0; k < n; ++k) col[k] = t.column(names[k]);
  std::vector<OedometerRecord> out;
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const long line = static_cast<long>(row) + 2;
    double v[n];
    for (int k = 0; k < n; ++k) {
      const std::string& cell = t.rows[row][col[k]];
      char* end = nullptr;
      v[k] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size()) throw InputError(path, line, names[k], "not a number: \"" + cell + "\"");
    }
    if (v[7] != 0 && v[7] != 1 && v[7] != 2 && v[7] != 3)
      throw InputError(path, line, "branch_id", "must be 0, 1, 2 or 3 (load, hold, unload, reload)");
    OedometerRecord q;
    q.time = v[0], q.height = v[1], q.sigma_v = v[2], q.sigma_h = v[3], q.void_ratio = v[4], q.max_depth = v[5];
    q.inertial = v[6], q.branch = static_cast<OedometerBranch>(static_cast<int>(v[7]));
    out.push_back(q);
  }
  return out;
}

}  // namespace sg
