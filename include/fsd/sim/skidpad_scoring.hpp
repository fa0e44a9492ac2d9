// SPDX-License-Identifier: MIT
#pragma once
// Skidpad sequence: enter, two laps of the right circle (clockwise), two laps of
// the left circle (counter-clockwise), exit. Each pass over the timekeeping line
// at the crossing ends a lap; the side of a lap is the sign of the heading change
// accumulated during it. The second lap on each side is timed; the result is
// their mean.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace fsd::sim {

enum class SkidpadSide { right, left };

struct SkidpadResult {
  bool sequence_ok = false;
  std::string error;          ///< why the sequence is wrong
  std::vector<double> lap_s;  ///< every lap, in driving order
  std::vector<SkidpadSide> sides;
  double right_timed_s = 0.0, left_timed_s = 0.0, time_s = 0.0;
};

class SkidpadScorer {
 public:
  /// Heading change since the last call (wrapped), every physics step.
  void add_heading_change(double dyaw_rad) noexcept { yaw_sum_ += dyaw_rad; }

  /// A crossing of the timekeeping line at time t.
  void crossing(double t_s) {
    if (have_start_) {
      laps_.push_back(t_s - last_);
      sides_.push_back(yaw_sum_ < 0.0 ? SkidpadSide::right : SkidpadSide::left);
      full_circle_.push_back(std::abs(yaw_sum_) > 1.5 * std::numbers::pi);
    }
    have_start_ = true;
    last_ = t_s;
    yaw_sum_ = 0.0;
  }
  std::size_t laps_done() const noexcept { return laps_.size(); }

  SkidpadResult result() const {
    SkidpadResult r;
    r.lap_s = laps_;
    r.sides = sides_;
    const SkidpadSide expected[] = {SkidpadSide::right, SkidpadSide::right, SkidpadSide::left,
                                    SkidpadSide::left};
    if (laps_.size() < 4) {
      r.error = "only " + std::to_string(laps_.size()) + " of 4 laps completed";
      return r;
    }
    if (laps_.size() > 4) {
      r.error = std::to_string(laps_.size()) + " laps driven, expected 4";
      return r;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      if (!full_circle_[i]) {
        r.error = "lap " + std::to_string(i + 1) + " is not a full circle";
        return r;
      }
      if (sides_[i] != expected[i]) {
        r.error = "lap " + std::to_string(i + 1) + " on the " +
                  (sides_[i] == SkidpadSide::right ? "right" : "left") + " circle, expected " +
                  (expected[i] == SkidpadSide::right ? "right" : "left");
        return r;
      }
    }
    r.sequence_ok = true;
    r.right_timed_s = laps_[1];
    r.left_timed_s = laps_[3];
    r.time_s = 0.5 * (laps_[1] + laps_[3]);
    return r;
  }

 private:
  bool have_start_ = false;
  double last_ = 0.0, yaw_sum_ = 0.0;
  std::vector<double> laps_;
  std::vector<SkidpadSide> sides_;
  std::vector<bool> full_circle_;
};

}  // namespace fsd::sim
