#pragma once
// How well a servo wall holds its target stress over a stage (the oedometer
// hold, the biaxial side walls in the shear), from the relative error
// e = sigma / target - 1 of every step. docs/biaxial.md "Holding a stress".
//
// A per-step wall force in a packing jumps when contacts rearrange (a force
// chain buckles): no servo acting through the wall can prevent the jump in
// the step it happens; what it controls is how fast the error is removed.
// So the accuracy is stated on the stress a quasi-static measurement
// resolves: the mean of e over a sliding window of the inertial time
// t_i = d sqrt(rho / sigma), the time a grain of size d takes to rearrange
// under the stress sigma (the inertial number is I = rate x t_i). Shorter
// averages see the dynamics of single rearrangements; a window of t_i spans
// a strain of only I (< 1e-3 in the quasi-static regime). Beside it: the share
// of steps outside the tolerance and the longest run of them (the recovery
// time after a jump).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sg {

class Json;

// [s] d sqrt(rho / sigma): d [m] grain size, rho [kg/m^3], sigma [Pa] > 0.
double inertial_time(double d, double rho, double sigma);

struct ServoAccuracy {
  // The window slides by one sub-block: kBlocks sums held, 1/16 of a window each.
  static constexpr int kBlocks = 16;
  // Set at the start of the stage.
  double tolerance = 0.01;  // [-] on |e| (the 1%)
  double dt = 0;            // [s] the step
  int block_steps = 1;      // steps per sub-block: the window is kBlocks x block_steps steps
  // State, accumulated every step.
  std::int64_t steps = 0;
  double sum = 0;                        // [-] sum of e
  double max_step = 0;                   // [-] largest |e| of one step
  std::int64_t outside = 0;              // steps with |e| > tolerance
  std::int64_t excursion = 0;            // the current run of consecutive steps outside
  std::int64_t longest_excursion = 0;    // the longest such run
  std::array<double, kBlocks> blocks{};  // ring: sums of e over the last full sub-blocks
  int head = 0;                          // next slot of the ring
  int filled = 0;                        // full sub-blocks in the ring (<= kBlocks)
  double block_sum = 0;                  // sum of e over the sub-block being filled
  int block_n = 0;                       // its steps so far
  std::int64_t windows = 0;              // full windows evaluated
  double max_window = 0;                 // [-] largest |mean of e over a window|
};

// A fresh accumulator for a window [s] at step dt [s] (sub-blocks of
// round(window / (kBlocks dt)) >= 1 steps).
ServoAccuracy servo_accuracy(double window, double dt, double tolerance = 0.01);
// e = sigma / target - 1 of this step.
void add_step(ServoAccuracy& a, double e);
// [s] the window actually used: kBlocks x block_steps x dt.
double window_seconds(const ServoAccuracy& a);
// Every field by name (a checkpoint's protocol values), and back from a
// lookup by name (std::out_of_range when one is missing).
std::vector<std::pair<std::string, double>> accuracy_state(const ServoAccuracy& a);
ServoAccuracy accuracy_from_state(const std::function<double(const std::string&)>& value);
// summary.json object: window, windowed max error, share of steps outside,
// longest excursion, with their definition.
Json accuracy_json(const ServoAccuracy& a);

}  // namespace sg
