// SPDX-License-Identifier: MIT
#pragma once
// The missions (FS disciplines) and what each one means for the stack: where its path
// comes from, how SLAM runs, when the run is over and how the car stops. MissionMonitor
// turns progress (laps, distance, speed, time) into "keep racing", "stop now" or "trigger
// the EBS" for the AS state machine and the controller.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "fsd/core/status.hpp"

namespace fsd::mission {

enum class MissionKind : std::uint8_t { acceleration, skidpad, autocross, trackdrive, ebs_test, inspection };
inline constexpr MissionKind kAllMissions[] = {MissionKind::acceleration, MissionKind::skidpad,
                                               MissionKind::autocross,    MissionKind::trackdrive,
                                               MissionKind::ebs_test,     MissionKind::inspection};

constexpr std::string_view to_string(MissionKind m) noexcept {
  switch (m) {
    case MissionKind::acceleration: return "acceleration";
    case MissionKind::skidpad: return "skidpad";
    case MissionKind::autocross: return "autocross";
    case MissionKind::trackdrive: return "trackdrive";
    case MissionKind::ebs_test: return "ebs_test";
    case MissionKind::inspection: return "inspection";
  }
  return "invalid";
}

/// Parses a mission name ("acceleration", ..., "ebs_test" or "ebs-test", "inspection").
inline Expected<MissionKind> parse_mission(std::string_view name) {
  for (MissionKind m : kAllMissions)
    if (name == to_string(m)) return m;
  if (name == "ebs-test") return MissionKind::ebs_test;
  return Status(StatusCode::invalid_argument,
                "unknown mission '" + std::string(name) +
                    "' (acceleration, skidpad, autocross, trackdrive, ebs_test, inspection)");
}

enum class PathSource : std::uint8_t {
  acceleration_path,  ///< hard-coded straight + braking lane (fsd::planning::acceleration_path)
  skidpad_path,       ///< hard-coded figure of eight (fsd::planning::skidpad_path)
  gate_tree,          ///< centerline from the detected cones (gate-tree search)
  none,               ///< the car does not follow a path (inspection)
};

enum class SlamMode : std::uint8_t {
  acceleration_prior,          ///< straight-lane prior with unknown width
  skidpad_prior,               ///< both circles hard-coded
  mapping,                     ///< map while driving (autocross: the one lap)
  mapping_then_localisation,   ///< map lap 1, freeze, localise on laps 2.. (trackdrive)
  none,
};

enum class StopRule : std::uint8_t {
  brake_in_exit_lane,   ///< after the finish line, stop inside the exit lane
  after_last_lap,       ///< after the last lap, stop on the track
  trigger_ebs_at_speed, ///< reach the test speed, then the EBS brakes (EBS test)
  after_duration,       ///< a fixed run time (inspection)
};

struct MissionSpec {
  MissionKind kind = MissionKind::trackdrive;
  PathSource path = PathSource::gate_tree;
  SlamMode slam = SlamMode::mapping_then_localisation;
  StopRule stop = StopRule::after_last_lap;
  int laps = 10;                      ///< laps to drive (lap events)
  double finish_distance_m = 0.0;     ///< distance to the finish line (acceleration, EBS test)
  double ebs_test_speed_mps = 40.0 / 3.6;  ///< EBS test: trigger at this speed (handbook: 40 km/h)
  double duration_s = 0.0;            ///< inspection run time
};

/// The Formula Student rules' defaults for a mission; every field may be changed.
inline MissionSpec mission_spec(MissionKind m) noexcept {
  MissionSpec s;
  s.kind = m;
  switch (m) {
    case MissionKind::acceleration:
      s.path = PathSource::acceleration_path;
      s.slam = SlamMode::acceleration_prior;
      s.stop = StopRule::brake_in_exit_lane;
      s.laps = 0;
      s.finish_distance_m = 75.0;
      break;
    case MissionKind::skidpad:
      s.path = PathSource::skidpad_path;
      s.slam = SlamMode::skidpad_prior;
      s.stop = StopRule::brake_in_exit_lane;
      s.laps = 4;  // right, right, left, left
      break;
    case MissionKind::autocross:
      s.path = PathSource::gate_tree;
      s.slam = SlamMode::mapping;
      s.stop = StopRule::after_last_lap;
      s.laps = 1;
      break;
    case MissionKind::trackdrive:
      s.path = PathSource::gate_tree;
      s.slam = SlamMode::mapping_then_localisation;
      s.stop = StopRule::after_last_lap;
      s.laps = 10;
      break;
    case MissionKind::ebs_test:
      s.path = PathSource::acceleration_path;
      s.slam = SlamMode::acceleration_prior;
      s.stop = StopRule::trigger_ebs_at_speed;
      s.laps = 0;
      s.finish_distance_m = 75.0;
      break;
    case MissionKind::inspection:
      s.path = PathSource::none;
      s.slam = SlamMode::none;
      s.stop = StopRule::after_duration;
      s.laps = 0;
      s.duration_s = 25.0;
      break;
  }
  return s;
}

inline Status validate(const MissionSpec& s) {
  auto bad = [](const char* m) { return Status(StatusCode::invalid_argument, std::string("MissionSpec: ") + m); };
  const bool lap_event = s.stop == StopRule::after_last_lap;
  if (lap_event && (s.laps < 1 || s.laps > 1000)) return bad("laps must be in [1, 1000] for a lap event");
  if ((s.kind == MissionKind::acceleration || s.kind == MissionKind::ebs_test) &&
      !(std::isfinite(s.finish_distance_m) && s.finish_distance_m > 0.0))
    return bad("finish_distance_m must be finite and > 0");
  if (s.stop == StopRule::trigger_ebs_at_speed && !(std::isfinite(s.ebs_test_speed_mps) && s.ebs_test_speed_mps > 0.0))
    return bad("ebs_test_speed_mps must be finite and > 0");
  if (s.stop == StopRule::after_duration && !(std::isfinite(s.duration_s) && s.duration_s > 0.0))
    return bad("duration_s must be finite and > 0");
  if (s.kind == MissionKind::skidpad && s.laps != 4) return bad("skidpad drives exactly 4 laps (R, R, L, L)");
  return Status::ok_status();
}

/// What the stack tracks of the run, fed to MissionMonitor every control step.
struct MissionProgress {
  double t_s = 0.0;            ///< time since AS Driving (the start)
  int laps_completed = 0;      ///< start/finish crossings after the start (lap events, skidpad circles)
  double distance_m = 0.0;     ///< along the mission path (acceleration, EBS test)
  double speed_mps = 0.0;
  bool path_finished = false;  ///< the mission path's sequencer reached its end (skidpad exit)
};

enum class MissionRequest : std::uint8_t {
  race,         ///< keep driving the mission
  stop,         ///< brake to a standstill (on the track or in the exit lane)
  trigger_ebs,  ///< EBS test: the speed is reached, trigger the EBS now
  done,         ///< stopped: the mission is finished (with standstill -> AS Finished)
};

constexpr std::string_view to_string(MissionRequest r) noexcept {
  switch (r) {
    case MissionRequest::race: return "race";
    case MissionRequest::stop: return "stop";
    case MissionRequest::trigger_ebs: return "trigger_ebs";
    case MissionRequest::done: return "done";
  }
  return "invalid";
}

/// Decides when a mission's run is over. Once it asks to stop it never asks to race
/// again (the decision is latched, like the car's).
class MissionMonitor {
 public:
  explicit MissionMonitor(const MissionSpec& spec) : spec_(spec) {}

  /// `standstill`: speed below the AS standstill threshold. Inspection does not drive, so
  /// its run is done as soon as its time is up.
  MissionRequest update(const MissionProgress& p, bool standstill) noexcept {
    if (request_ == MissionRequest::race && over(p))
      request_ = spec_.stop == StopRule::trigger_ebs_at_speed ? MissionRequest::trigger_ebs : MissionRequest::stop;
    if ((request_ == MissionRequest::stop || request_ == MissionRequest::trigger_ebs) &&
        (standstill || spec_.stop == StopRule::after_duration))
      request_ = MissionRequest::done;
    return request_;
  }
  MissionRequest request() const noexcept { return request_; }
  const MissionSpec& spec() const noexcept { return spec_; }

 private:
  bool over(const MissionProgress& p) const noexcept {
    switch (spec_.stop) {
      case StopRule::brake_in_exit_lane:
        return spec_.kind == MissionKind::skidpad ? p.path_finished || p.laps_completed >= spec_.laps
                                                  : p.distance_m >= spec_.finish_distance_m;
      case StopRule::after_last_lap: return p.laps_completed >= spec_.laps;
      case StopRule::trigger_ebs_at_speed: return p.speed_mps >= spec_.ebs_test_speed_mps;
      case StopRule::after_duration: return p.t_s >= spec_.duration_s;
    }
    return true;  // unknown rule value: stop
  }

  MissionSpec spec_;
  MissionRequest request_ = MissionRequest::race;
};

}  // namespace fsd::mission
