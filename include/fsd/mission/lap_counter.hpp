// SPDX-License-Identifier: MIT
#pragma once
// LapCounter: a lap is a crossing of the timekeeping line in the driving direction. The
// line is given as a pose: it runs through the pose's point, perpendicular to its heading,
// and a crossing is a step from behind it to on or past it. Only a crossing near the
// line's centre counts (another part of the track may pass the line's extension), and only
// after the car has driven most of a lap since the last one (the start, or a wobble on the
// line, is not a lap).
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "fsd/core/assert.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/mission/finish_line.hpp"

namespace fsd::mission {

struct LapCounterOptions {
  double line_half_length_m = 10.0;  ///< a crossing counts within this of the line's centre [m]
  double min_lap_distance_m = 50.0;  ///< a crossing counts after this much driving since the last lap [m]
  /// After the last lap the car stops at least this far past the line (rules: it must cross
  /// it; at least the car's length) [m].
  double stop_past_line_m = 4.0;
  double stop_creep_mps = 2.0;  ///< until then the car keeps at least this speed [m/s]
  FinishLineOptions finish_line{};

  bool valid(std::string* why) const {
    return OptionCheck(why, "laps.")
        .positive("line_half_length_m", line_half_length_m)
        .positive("min_lap_distance_m", min_lap_distance_m)
        .non_negative("stop_past_line_m", stop_past_line_m)
        .positive("stop_creep_mps", stop_creep_mps)
        .nested(finish_line)
        .ok();
  }
};

class LapCounter {
 public:
  /// Invalid options are an error naming the field.
  static Expected<LapCounter> create(const LapCounterOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "LapCounterOptions: " + why);
    return LapCounter(o);
  }
  /// `o` must be valid (FSD_ASSERT; AutonomousSystem builds the part from options it has
  /// checked). For other options use create(), which says what is wrong.
  explicit LapCounter(const LapCounterOptions& o = {}) : o_(o) {
    FSD_ASSERT(o.valid(nullptr), "invalid LapCounterOptions (use LapCounter::create to get the reason)");
  }

  /// Starts counting at `position` (the car, at rest) with the line `line`.
  void start(const Pose2d& line, const Eigen::Vector2d& position) noexcept {
    line_ = line;
    last_ = position;
    distance_since_lap_m_ = 0.0;
    laps_ = 0;
  }
  /// Moves the line (the car keeps its position and distance since the last lap).
  void set_line(const Pose2d& line) noexcept { line_ = line; }
  /// The car's new position; true when it completed a lap.
  bool update(const Eigen::Vector2d& p) noexcept {
    distance_since_lap_m_ += (p - last_).norm();
    const Eigen::Vector2d h(std::cos(line_.yaw), std::sin(line_.yaw));
    const Eigen::Vector2d c(line_.x, line_.y);
    const double before = (last_ - c).dot(h), after = (p - c).dot(h);
    last_ = p;
    if (!(before < 0.0 && after >= 0.0 && (p - c).norm() < o_.line_half_length_m &&
          distance_since_lap_m_ > o_.min_lap_distance_m))
      return false;
    ++laps_;
    distance_since_lap_m_ = 0.0;
    return true;
  }
  int laps() const noexcept { return laps_; }
  const Pose2d& line() const noexcept { return line_; }
  double distance_since_lap_m() const noexcept { return distance_since_lap_m_; }

 private:
  LapCounterOptions o_;
  Pose2d line_{};
  Eigen::Vector2d last_ = Eigen::Vector2d::Zero();
  double distance_since_lap_m_ = 0.0;
  int laps_ = 0;
};

}  // namespace fsd::mission
