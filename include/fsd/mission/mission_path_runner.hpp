// SPDX-License-Identifier: MIT
#pragma once
// MissionPathRunner: the missions with a hard-coded path (acceleration, skidpad, EBS
// test). At the start the path (planning::acceleration_path / skidpad_path) is placed in
// the frame of the averaged start pose: the car stands start_offset_m behind the start
// line, entry_length_m before the skidpad crossing. Every step the MissionSequencer
// follows the progress along it, which gives the laps (skidpad circles, the acceleration
// run past its finish distance), and the MissionMonitor decides when the run is over:
// brake in the exit lane, or trigger the EBS (EBS test). Inspection has no path: its
// monitor ends it after its duration.
#include <cmath>
#include <memory>
#include <string>

#include "fsd/core/assert.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/mission/mission.hpp"
#include "fsd/planning/mission_paths.hpp"

namespace fsd::mission {

struct MissionPathOptions {
  /// The paths' `origin` is ignored (set from the start pose). 2 m point spacing, as the
  /// centerline the MPC is tested on.
  planning::AccelerationOptions acceleration = [] {
    planning::AccelerationOptions a;
    a.spacing_m = 2.0;
    return a;
  }();
  planning::SkidpadOptions skidpad = [] {
    planning::SkidpadOptions k;
    k.spacing_m = 2.0;
    return k;
  }();
  /// The start pose is the mean of the GNSS poses over this long at rest before the car
  /// moves (one heading sample's noise turns the whole path) [s].
  double start_average_s = 1.0;
  /// Without GNSS poses coming, the start waits this much longer than start_average_s [s].
  double start_wait_extra_s = 1.0;

  bool valid(const MissionSpec& mission, std::string* why) const {
    if (mission.path == PathSource::acceleration_path &&
        !OptionCheck(why, "paths.acceleration.")
             .nested(acceleration)
             .require(mission.finish_distance_m < acceleration.length_m + acceleration.braking_length_m,
                      "mission.finish_distance_m must lie on the acceleration path (length_m + braking_length_m)")
             .ok())
      return false;
    if (mission.path == PathSource::skidpad_path &&
        !OptionCheck(why, "paths.skidpad.")
             .nested(skidpad)
             .require(2 * skidpad.laps_per_side == mission.laps, "paths.skidpad.laps_per_side must be mission.laps / 2")
             .ok())
      return false;
    return OptionCheck(why, "paths.")
        .positive("start_average_s", start_average_s)
        .non_negative("start_wait_extra_s", start_wait_extra_s)
        .ok();
  }
};

class MissionPathRunner {
 public:
  struct Update {
    int laps = 0;                                   ///< completed: skidpad circles, 1 past the acceleration finish
    MissionRequest request = MissionRequest::race;  ///< the monitor's decision when it changed this step, else race
  };

  /// Invalid options for `spec` are an error naming the field.
  static Expected<MissionPathRunner> create(const MissionSpec& spec, const MissionPathOptions& o) {
    std::string why;
    if (!o.valid(spec, &why)) return Status(StatusCode::invalid_argument, "MissionPathOptions: " + why);
    return MissionPathRunner(spec, o);
  }
  /// `o` must be valid for `spec` (FSD_ASSERT; AutonomousSystem builds the part from options
  /// it has checked). For other options use create(), which says what is wrong.
  MissionPathRunner(const MissionSpec& spec, const MissionPathOptions& o) : spec_(spec), o_(o), monitor_(spec) {
    FSD_ASSERT(o.valid(spec, nullptr), "invalid MissionPathOptions (use MissionPathRunner::create to get the reason)");
  }

  /// Builds the path in the frame of the start pose (allocates; once per mission).
  Status start(const Pose2d& start_pose) {
    const bool accel = spec_.path == PathSource::acceleration_path;
    const double ahead = accel ? o_.acceleration.start_offset_m : o_.skidpad.entry_length_m;
    const Pose2d origin{start_pose.x + ahead * std::cos(start_pose.yaw), start_pose.y + ahead * std::sin(start_pose.yaw),
                        start_pose.yaw};
    auto path = [&] {
      if (accel) {
        planning::AccelerationOptions a = o_.acceleration;
        a.origin = origin;
        return planning::acceleration_path(a);
      }
      planning::SkidpadOptions k = o_.skidpad;
      k.origin = origin;
      return planning::skidpad_path(k);
    }();
    if (!path) return path.error();
    path_ = std::make_unique<planning::MissionPath>(std::move(*path));
    sequencer_ = std::make_unique<planning::MissionSequencer>(*path_);
    return Status::ok_status();
  }
  /// Every step after the start: `t_s` since the start, the stack's pose and speed.
  Update update(double t_s, const Pose2d& pose, double speed_mps, bool standstill) noexcept {
    MissionProgress p;
    p.t_s = t_s;
    p.speed_mps = std::max(0.0, speed_mps);
    Update u;
    if (sequencer_) {
      const planning::MissionSequencer::State st = sequencer_->update(pose);
      if (spec_.path == PathSource::acceleration_path) {
        p.distance_m = st.progress_m - o_.acceleration.start_offset_m;  // from the start line
        laps_ = p.distance_m >= spec_.finish_distance_m ? 1 : 0;
      } else {
        // Phases begun after the entry and the first circle = circles completed.
        int begun = 0;
        for (const planning::PhaseSpan& span : path_->phases) begun += span.begin_m <= st.progress_m ? 1 : 0;
        laps_ = std::max(0, begun - 2);
      }
      p.laps_completed = laps_;
      p.path_finished = st.phase == planning::MissionPhase::exit || st.phase == planning::MissionPhase::finished;
    }
    const MissionRequest before = monitor_.request();
    const MissionRequest r = monitor_.update(p, standstill);
    u.laps = laps_;
    if (before == MissionRequest::race && r != MissionRequest::race) u.request = r;
    return u;
  }
  /// The path once started, else null.
  const planning::MissionPath* path() const noexcept { return path_.get(); }
  /// The path's phase at the current progress (finished without a path).
  planning::MissionPhase phase() const noexcept {
    return sequencer_ ? sequencer_->state().phase : planning::MissionPhase::finished;
  }
  int laps() const noexcept { return laps_; }

 private:
  MissionSpec spec_;
  MissionPathOptions o_;
  MissionMonitor monitor_;
  // Heap: the sequencer keeps a pointer to the path, which must survive a move.
  std::unique_ptr<planning::MissionPath> path_;
  std::unique_ptr<planning::MissionSequencer> sequencer_;
  int laps_ = 0;
};

}  // namespace fsd::mission
