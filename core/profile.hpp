#pragma once
// Wall-clock time per named stage of the step (DESIGN.md section 3).
#include <array>
#include <chrono>
#include <string_view>

namespace sg {

enum class Stage : int {
  update_contours, broad_phase, narrow_phase, contact_forces,
  internal_forces, integrate, control, record, count
};

constexpr std::array<std::string_view, static_cast<int>(Stage::count)> stage_names{
    "update_contours", "broad_phase", "narrow_phase", "contact_forces",
    "internal_forces", "integrate", "control", "record"};

struct Profile {
  std::array<double, static_cast<int>(Stage::count)> seconds{};  // [s] cumulative
  double& operator[](Stage s) { return seconds[static_cast<int>(s)]; }
  double total() const {
    double t = 0;
    for (double s : seconds) t += s;
    return t;
  }
};

// Adds the lifetime of the object to one stage of a profile.
class StageTimer {
 public:
  StageTimer(Profile& p, Stage s) : p_(p), s_(s), t0_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    p_[s_] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  Profile& p_;
  Stage s_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace sg
