#pragma once
// Figures of the curves a run writes as CSV (`--plot`): the deposition time
// series and the oedometer curves, read back from the CSV so a figure can be
// made again from any finished run directory.
#include <opencv2/core.hpp>

#include <map>
#include <string>
#include <vector>

namespace sg::app {

// timeseries.csv of `softgrain deposit`: log10 of the kinetic ratio with the
// equilibrium limit, the convex-hull void ratio and Z against time.
cv::Mat3b deposition_figure(const std::string& csv_path, double kinetic_limit);

// timeseries.csv of `softgrain oedometer`: e against log10(sigma_v), K0 and Z
// against sigma_v.
cv::Mat3b oedometer_figure(const std::string& csv_path);

// timeseries.csv of `softgrain biaxial`: the mobilised friction angle, the
// volumetric strain and Z against the axial strain (shear rows).
cv::Mat3b biaxial_figure(const std::string& csv_path);

// sweep.csv of `softgrain sweep`: the mean void ratio (measure: hull or
// window) against the numeric axis x_key, one curve per combination of the
// other axes, dashed at mean +- one sample std (seed 001 fig. 2).
cv::Mat3b sweep_figure(const std::string& csv_path, const std::vector<std::string>& axes, const std::string& x_key,
                       const std::string& measure);

// Encodes m as PNG and writes it atomically; InputError if out exists and not force.
void write_png(const cv::Mat& m, const std::string& out, bool force);

}  // namespace sg::app
