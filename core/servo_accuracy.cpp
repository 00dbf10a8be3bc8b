#include "core/servo_accuracy.hpp"

#include <stdexcept>

#include "core/run_output.hpp"

#include <algorithm>
#include <cmath>

namespace sg {

double inertial_time(double d, double rho, double sigma) { return d * std::sqrt(rho / sigma); }

ServoAccuracy servo_accuracy(double window, double dt, double tolerance) {
  ServoAccuracy a;
  a.tolerance = tolerance;
  a.dt = dt;
  a.block_steps = std::max(1, static_cast<int>(std::lround(window / (ServoAccuracy::kBlocks * dt))));
  return a;
}

void add_step(ServoAccuracy& a, double e) {
  ++a.steps;
  a.sum += e;
  a.max_step = std::max(a.max_step, std::abs(e));
  if (std::abs(e) > a.tolerance) {
    ++a.outside;
    a.longest_excursion = std::max(a.longest_excursion, ++a.excursion);
  } else {
    a.excursion = 0;
  }
  a.block_sum += e;
  if (++a.block_n < a.block_steps) return;
  a.blocks[a.head] = a.block_sum;  // a sub-block is full: slide the window by one
  a.head = (a.head + 1) % ServoAccuracy::kBlocks;
  a.filled = std::min(a.filled + 1, ServoAccuracy::kBlocks);
  a.block_sum = 0, a.block_n = 0;
  if (a.filled < ServoAccuracy::kBlocks) return;
  double s = 0;
  for (double b : a.blocks) s += b;
  ++a.windows;
  a.max_window = std::max(a.max_window, std::abs(s / (ServoAccuracy::kBlocks * a.block_steps)));
}

double window_seconds(const ServoAccuracy& a) { return ServoAccuracy::kBlocks * a.block_steps * a.dt; }

Json accuracy_json(const ServoAccuracy& a) {
  const double dt = a.dt;
  const double n = a.steps > 0 ? static_cast<double>(a.steps) : 1;
  Json j;
  j.num("tolerance", a.tolerance).num("window_s", window_seconds(a))
      .integer("window_steps", std::int64_t{ServoAccuracy::kBlocks} * a.block_steps).integer("windows", a.windows)
      .num("windowed_max_error", a.windows > 0 ? a.max_window : NAN)
      .num("steps_outside_fraction", static_cast<double>(a.outside) / n)
      .integer("longest_excursion_steps", a.longest_excursion).num("longest_excursion_s", a.longest_excursion * dt)
      .str("definition", "e = sigma / target - 1 every step; windowed_max_error: largest |mean of e| over a window "
                         "sliding by 1/16 of itself (window: the inertial time d sqrt(rho / target) unless set); "
                         "steps_outside_fraction: share of steps with |e| > tolerance; longest_excursion: the "
                         "longest run of consecutive steps with |e| > tolerance (the recovery time after a jump)");
  return j;
}

std::vector<std::pair<std::string, double>> accuracy_state(const ServoAccuracy& a) {
  std::vector<std::pair<std::string, double>> v = {
      {"tolerance", a.tolerance}, {"dt", a.dt}, {"block_steps", a.block_steps},
      {"steps", static_cast<double>(a.steps)}, {"sum", a.sum}, {"max_step", a.max_step},
      {"outside", static_cast<double>(a.outside)}, {"excursion", static_cast<double>(a.excursion)},
      {"longest_excursion", static_cast<double>(a.longest_excursion)}, {"head", a.head}, {"filled", a.filled},
      {"block_sum", a.block_sum}, {"block_n", a.block_n}, {"windows", static_cast<double>(a.windows)},
      {"max_window", a.max_window}};
  for (int k = 0; k < ServoAccuracy::kBlocks; ++k) v.emplace_back("block_" + std::to_string(k), a.blocks[k]);
  return v;
}

ServoAccuracy accuracy_from_state(const std::function<double(const std::string&)>& value) {
  ServoAccuracy a;
  const auto count = [&](const char* name) { return static_cast<std::int64_t>(value(name)); };
  a.tolerance = value("tolerance"), a.dt = value("dt"), a.block_steps = static_cast<int>(count("block_steps"));
  a.steps = count("steps"), a.sum = value("sum"), a.max_step = value("max_step"), a.outside = count("outside");
  a.excursion = count("excursion"), a.longest_excursion = count("longest_excursion");
  a.head = static_cast<int>(count("head")), a.filled = static_cast<int>(count("filled"));
  a.block_sum = value("block_sum"), a.block_n = static_cast<int>(count("block_n")), a.windows = count("windows");
  a.max_window = value("max_window");
  if (a.block_steps < 1 || a.head < 0 || a.head >= ServoAccuracy::kBlocks || a.filled < 0 ||
      a.filled > ServoAccuracy::kBlocks || a.block_n < 0)
    throw std::out_of_range("servo accuracy state out of range");
  for (int k = 0; k < ServoAccuracy::kBlocks; ++k) a.blocks[k] = value("block_" + std::to_string(k));
  return a;
}

}  // namespace sg
