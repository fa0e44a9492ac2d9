// SPDX-License-Identifier: MIT
#pragma once
// The Autonomous System (AS) state machine of the FS rules: Off, Ready, Driving,
// Emergency, Finished, with the indicator (ASSI) each shows.
//
//   Off ──(ASMS on, EBS armed, mission selected, no emergency)──▶ Ready
//   Ready ──(Go, after >= ready_min_s in Ready)──▶ Driving
//   Ready ──(ASMS off, EBS disarmed, mission deselected)──▶ Off
//   Ready, Driving, Finished ──(EBS trigger: emergency stop / shutdown circuit open /
//          failed supervision; in Driving also ASMS off or EBS lost)──▶ Emergency (latched)
//   Driving ──(mission finished and standstill)──▶ Finished
//   Finished ──(ASMS off)──▶ Off
//   Emergency ──(ASMS off at standstill: the manual reset)──▶ Off
//
// In Driving the car may move only `driving_hold_s` after entering it. Inputs and outputs
// are plain structs; step() is noexcept, allocation-free and deterministic. A step whose
// time is not finite or goes backwards leaves the state unchanged and says so.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "fsd/core/assert.hpp"
#include "fsd/core/status.hpp"

namespace fsd::mission {

enum class AsState : std::uint8_t { off, ready, driving, emergency, finished };
inline constexpr int kAsStateCount = 5;

/// Autonomous System Status Indicator.
enum class Assi : std::uint8_t { off, yellow_continuous, yellow_flashing, blue_flashing, blue_continuous };

constexpr std::string_view to_string(AsState s) noexcept {
  switch (s) {
    case AsState::off: return "off";
    case AsState::ready: return "ready";
    case AsState::driving: return "driving";
    case AsState::emergency: return "emergency";
    case AsState::finished: return "finished";
  }
  return "invalid";
}

constexpr std::string_view to_string(Assi a) noexcept {
  switch (a) {
    case Assi::off: return "off";
    case Assi::yellow_continuous: return "yellow_continuous";
    case Assi::yellow_flashing: return "yellow_flashing";
    case Assi::blue_flashing: return "blue_flashing";
    case Assi::blue_continuous: return "blue_continuous";
  }
  return "invalid";
}

constexpr Assi assi_for(AsState s) noexcept {
  switch (s) {
    case AsState::off: return Assi::off;
    case AsState::ready: return Assi::yellow_continuous;
    case AsState::driving: return Assi::yellow_flashing;
    case AsState::emergency: return Assi::blue_flashing;
    case AsState::finished: return Assi::blue_continuous;
  }
  return Assi::blue_flashing;  // unknown state value: show the emergency indicator
}

struct AsInputs {
  double t_s = 0.0;
  bool asms_on = false;           ///< autonomous system master switch
  bool ebs_armed = false;         ///< check-up passed and the EBS is armed and healthy
  bool mission_selected = false;
  bool go = false;                ///< remote Go signal
  bool emergency = false;         ///< remote emergency stop, shutdown circuit open or failed supervision
  bool mission_finished = false;  ///< the mission says its run is over
  bool standstill = false;
};

enum class AsStepStatus : std::uint8_t { ok, time_not_finite, time_went_backwards };

constexpr std::string_view to_string(AsStepStatus s) noexcept {
  switch (s) {
    case AsStepStatus::ok: return "ok";
    case AsStepStatus::time_not_finite: return "time_not_finite";
    case AsStepStatus::time_went_backwards: return "time_went_backwards";
  }
  return "invalid";
}

struct AsOutputs {
  AsState state = AsState::off;
  Assi assi = Assi::off;
  bool may_move = false;       ///< Driving and at least driving_hold_s since entering it
  bool trigger_ebs = false;    ///< Emergency: open the shutdown circuit, EBS brakes
  bool hold_brakes = false;    ///< Ready, Driving before may_move, Finished: service brake held
  AsStepStatus status = AsStepStatus::ok;
  const char* reason = "";     ///< why the state is what it is (static text)
};

struct AsStateMachineOptions {
  double ready_min_s = 5.0;     ///< time in Ready before Go is accepted
  double driving_hold_s = 3.0;  ///< no motion for this long after entering Driving

  bool valid(std::string* why = nullptr) const {
    if (!(std::isfinite(ready_min_s) && ready_min_s >= 0.0)) {
      if (why) *why = "ready_min_s must be finite and >= 0";
      return false;
    }
    if (!(std::isfinite(driving_hold_s) && driving_hold_s >= 0.0)) {
      if (why) *why = "driving_hold_s must be finite and >= 0";
      return false;
    }
    return true;
  }
};

class AsStateMachine {
 public:
  /// Invalid options are an error naming the field.
  static Expected<AsStateMachine> create(const AsStateMachineOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "AsStateMachineOptions: " + why);
    return AsStateMachine(o);
  }
  /// `o` must be valid (FSD_ASSERT; the defaults are the rules' 5 s and 3 s). For options
  /// from a file use create(), which says what is wrong.
  explicit AsStateMachine(const AsStateMachineOptions& o = {}) : opt_(o) {
    FSD_ASSERT(o.valid(), "invalid AsStateMachineOptions (use AsStateMachine::create to get the reason)");
  }

  AsOutputs step(const AsInputs& in) noexcept {
    if (!std::isfinite(in.t_s)) return output(AsStepStatus::time_not_finite, "step time is not finite");
    if (started_ && in.t_s < last_t_) return output(AsStepStatus::time_went_backwards, "step time went backwards");
    started_ = true;
    last_t_ = in.t_s;
    switch (state_) {
      case AsState::off:
        if (in.asms_on && in.ebs_armed && in.mission_selected && !in.emergency) {
          enter(AsState::ready, in.t_s, "ASMS on, EBS armed, mission selected");
        } else {
          reason_ = !in.asms_on ? "ASMS off" : !in.ebs_armed ? "EBS not armed"
                    : !in.mission_selected ? "no mission selected" : "emergency signal present";
        }
        break;
      case AsState::ready:
        if (in.emergency) enter(AsState::emergency, in.t_s, "EBS triggered in Ready");
        else if (!in.asms_on || !in.ebs_armed || !in.mission_selected)
          enter(AsState::off, in.t_s, !in.asms_on ? "ASMS switched off" : !in.ebs_armed ? "EBS disarmed" : "mission deselected");
        else if (in.go && in.t_s - entered_t_ >= opt_.ready_min_s)
          enter(AsState::driving, in.t_s, "Go received");
        else
          reason_ = in.go ? "Go ignored: not yet ready_min_s in Ready" : "waiting for Go";
        break;
      case AsState::driving:
        if (in.emergency) enter(AsState::emergency, in.t_s, "EBS triggered while driving");
        else if (!in.asms_on) enter(AsState::emergency, in.t_s, "ASMS switched off while driving");
        else if (!in.ebs_armed) enter(AsState::emergency, in.t_s, "EBS no longer available while driving");
        else if (in.mission_finished && in.standstill) enter(AsState::finished, in.t_s, "mission finished at standstill");
        else reason_ = in.mission_finished ? "mission finished, stopping" : "driving the mission";
        break;
      case AsState::emergency:
        // Latched: only the manual reset (ASMS off with the car at rest) leaves it.
        if (!in.asms_on && in.standstill) enter(AsState::off, in.t_s, "reset: ASMS off at standstill");
        break;
      case AsState::finished:
        if (in.emergency) enter(AsState::emergency, in.t_s, "EBS triggered in Finished");
        else if (!in.asms_on) enter(AsState::off, in.t_s, "ASMS switched off after the mission");
        break;
    }
    return output(AsStepStatus::ok, reason_);
  }

  AsState state() const noexcept { return state_; }
  /// Time the current state was entered (meaningful after the first transition).
  double entered_at_s() const noexcept { return entered_t_; }
  const AsStateMachineOptions& options() const noexcept { return opt_; }

 private:
  void enter(AsState s, double t, const char* why) noexcept {
    state_ = s;
    entered_t_ = t;
    reason_ = why;
  }
  AsOutputs output(AsStepStatus status, const char* reason) const noexcept {
    AsOutputs o;
    o.state = state_;
    o.assi = assi_for(state_);
    o.may_move = state_ == AsState::driving && last_t_ - entered_t_ >= opt_.driving_hold_s;
    o.trigger_ebs = state_ == AsState::emergency;
    o.hold_brakes = state_ == AsState::ready || state_ == AsState::finished ||
                    (state_ == AsState::driving && !o.may_move);
    o.status = status;
    o.reason = reason;
    return o;
  }

  AsStateMachineOptions opt_;
  AsState state_ = AsState::off;
  double entered_t_ = 0.0;
  double last_t_ = 0.0;
  bool started_ = false;
  const char* reason_ = "ASMS off";
};

}  // namespace fsd::mission
