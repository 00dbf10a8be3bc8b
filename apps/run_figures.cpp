#include "apps/run_figures.hpp"

#include "apps/plot.hpp"
#include "core/csv_table.hpp"
#include "core/run_output.hpp"
#include "geometry/input_error.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace sg::app {
namespace {
const std::vector<double>& column(const std::map<std::string, std::vector<double>>& t, const std::string& name,
                                  const std::string& path) {
  const auto it = t.find(name);
  if (it == t.end()) throw InputError(path, 1, name, "column missing");
  return it->second;
}

// Axis range of the finite values with 5% padding (a flat curve gets +-1).
void range(const std::vector<double>& v, double& lo, double& hi) {
  lo = std::numeric_limits<double>::max(), hi = -lo;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (hi < lo) lo = 0, hi = 1;
  const double pad = hi > lo ? 0.05 * (hi - lo) : 1;
  lo -= pad, hi += pad;
}

cv::Mat3b panel(const std::string& title, const std::string& xl, const std::string& yl, const std::vector<double>& x,
                const std::vector<double>& y, const std::vector<Series>& extra = {}) {
  std::vector<double> fx, fy;  // finite points only: log10 of 0 is not drawn
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) fx.push_back(x[i]), fy.push_back(y[i]);
  Axes a{title, xl, yl};
  range(fx, a.x0, a.x1);
  std::vector<double> all = fy;
  for (const Series& s : extra) all.insert(all.end(), s.y.begin(), s.y.end());
  range(all, a.y0, a.y1);
  std::vector<Series> s{{"", fx, fy, palette(0), false}};
  s.insert(s.end(), extra.begin(), extra.end());
  return line_plot(a, s, {520, 420});
}
}  // namespace

cv::Mat3b deposition_figure(const std::string& csv, double kinetic_limit) {
  const auto t = read_csv_columns(csv);
  const std::vector<double>& time = column(t, "time_s", csv);
  std::vector<double> lk;
  for (double k : column(t, "kinetic_ratio", csv)) lk.push_back(k > 0 ? std::log10(k) : std::nan(""));
  const Series limit{"equilibrium limit", {time.front(), time.back()},
                     {std::log10(kinetic_limit), std::log10(kinetic_limit)}, palette(3), true};
  cv::Mat3b m;
  cv::hconcat(std::vector<cv::Mat>{panel("kinetic energy", "time [s]", "log10 (KE per grain / m g d)", time, lk, {limit}),
                                   panel("void ratio (convex hull)", "time [s]", "e [-]", time,
                                         column(t, "void_ratio_hull", csv)),
                                   panel("coordination number", "time [s]", "Z = 2 Nc / Np [-]", time,
                                         column(t, "z", csv))},
              m);
  return m;
}

cv::Mat3b oedometer_figure(const std::string& csv) {
  const auto t = read_csv_columns(csv);
  const std::vector<double>& sv = column(t, "sigma_v_Pa", csv);
  // K0 and Z from 1% of the largest sigma_v on: before the piston bears on
  // the packing, sigma_h / sigma_v divides self-weight by almost nothing.
  const double smax = sv.empty() ? 0 : *std::max_element(sv.begin(), sv.end());
  std::vector<double> ls, skpa;
  for (double s : sv)
    ls.push_back(s > 0 ? std::log10(s) : std::nan("")), skpa.push_back(s >= 0.01 * smax ? s * 1e-3 : std::nan(""));
  const char* from = " (sigma_v >= 1% of max)";
  const cv::Mat3b e = panel("compression curve", "log10 (sigma_v / Pa)", "void ratio e [-]", ls,
                            column(t, "void_ratio", csv));
  const cv::Mat3b k = panel(std::string("lateral stress ratio") + from, "sigma_v [kPa]", "K0 = sigma_h / sigma_v [-]",
                            skpa, column(t, "K0", csv));
  const cv::Mat3b z = panel(std::string("coordination number") + from, "sigma_v [kPa]", "Z [-]", skpa,
                            column(t, "z", csv));
  cv::Mat3b m;
  cv::hconcat(std::vector<cv::Mat>{e, k, z}, m);
  return m;
}

cv::Mat3b biaxial_figure(const std::string& csv) {
  const auto t = read_csv_columns(csv);
  const std::vector<double>& stage = column(t, "stage", csv);
  // The shear rows only (stage 1): the consolidation has no axial strain.
  auto shear = [&](const std::string& name) {
    std::vector<double> v = column(t, name, csv);
    for (std::size_t k = 0; k < v.size(); ++k)
      if (stage[k] != 1) v[k] = std::nan("");
    return v;
  };
  const std::vector<double> ea = shear("axial_strain");
  const cv::Mat3b phi = panel("mobilised friction angle", "axial strain [-]", "phi = asin((s1-s3)/(s1+s3)) [deg]", ea,
                              shear("phi_mobilised_deg"));
  const cv::Mat3b ev = panel("volumetric strain (compression > 0)", "axial strain [-]", "eps_v [-]", ea,
                             shear("volumetric_strain"));
  const cv::Mat3b z = panel("coordination number", "axial strain [-]", "Z [-]", ea, shear("z"));
  cv::Mat3b m;
  cv::hconcat(std::vector<cv::Mat>{phi, ev, z}, m);
  return m;
}

cv::Mat3b sweep_figure(const std::string& csv, const std::vector<std::string>& axes, const std::string& x_key,
                       const std::string& measure) {
  const auto t = read_csv_columns(csv);
  const std::vector<double>& x = column(t, x_key, csv);
  const std::vector<double>& mean = column(t, "e_" + measure + "_mean", csv);
  const std::vector<double>& sd = column(t, "e_" + measure + "_std", csv);
  // One curve per combination of the other axes, in row order.
  std::map<std::vector<double>, std::size_t> curve_of;
  std::vector<Series> s;
  for (std::size_t r = 0; r < x.size(); ++r) {
    std::vector<double> key;
    std::string label;
    for (const std::string& a : axes)
      if (a != x_key) {
        key.push_back(column(t, a, csv)[r]);
        std::ostringstream l;
        l << (label.empty() ? "" : ", ") << a.substr(a.rfind('.') + 1) << " " << key.back();
        label += l.str();
      }
    auto [it, fresh] = curve_of.try_emplace(key, s.size());
    if (fresh) {
      const cv::Scalar c = palette(static_cast<int>(s.size() / 3));
      s.push_back({label.empty() ? "mean" : label, {}, {}, c, false});
      s.push_back({"", {}, {}, c, true});  // mean + std
      s.push_back({"", {}, {}, c, true});  // mean - std
    }
    const double d = std::isfinite(sd[r]) ? sd[r] : 0;
    for (int k = 0; k < 3; ++k) {
      s[it->second + k].x.push_back(x[r]);
      s[it->second + k].y.push_back(mean[r] + (k == 0 ? 0 : k == 1 ? d : -d));
    }
  }
  Axes a{"void ratio (" + measure + "), mean and +-1 std over seeds", x_key, "e"};
  range(x, a.x0, a.x1);
  std::vector<double> all;
  for (const Series& c : s) all.insert(all.end(), c.y.begin(), c.y.end());
  range(all, a.y0, a.y1);
  a.legend_low = true;
  return line_plot(a, s, {640, 480});
}

void write_png(const cv::Mat& m, const std::string& out, bool force) {
  if (!force && std::filesystem::exists(out)) throw InputError(out, 0, "", "output exists (use --force to overwrite)");
  std::vector<unsigned char> b;
  if (!cv::imencode(".png", m, b)) throw std::runtime_error("cannot encode a PNG");
  write_file_atomic(out, std::string(b.begin(), b.end()));
}

}  // namespace sg::app
