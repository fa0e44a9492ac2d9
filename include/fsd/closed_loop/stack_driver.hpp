// SPDX-License-Identifier: MIT
#pragma once
// Glue between the simulator and the full stack (fsd-sim --driver stack, closed-loop
// tests): the simulated sensors become EKF samples and SLAM cone frames for
// fsd::mission::AutonomousSystem, its command goes back to the simulated car. The AS
// start sequence (as_start.hpp: Ready, Go, the hold, with the times of the stack's
// AsStateMachineOptions) runs before t = 0, so the car may move at t = 0 like the other
// drivers.
#include <algorithm>
#include <vector>

#include "fsd/closed_loop/as_start.hpp"
#include "fsd/closed_loop/estimating_driver.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim/driver.hpp"

namespace fsd::closed_loop {

class StackDriver {
 public:
  static Expected<StackDriver> create(const mission::AutonomousSystemOptions& o, const sim::SensorSuiteOptions& s) {
    auto stack = mission::AutonomousSystem::create(o);
    if (!stack) return stack.error();
    return StackDriver(std::move(*stack), s, as_start_times(o.as));
  }

  sim::VehicleCommand step(const sim::DriverInput& in) {
    return step(in, [](mission::AutonomousSystem& s, const mission::StackInput& x) { return s.step(x); });
  }
  /// As step(), with `run(stack, input)` making the call of the stack's step() (the
  /// allocation test wraps it to count the allocations of that call alone).
  template <typename Run>
  sim::VehicleCommand step(const sim::DriverInput& in, Run&& run) {
    if (!started_) {
      mission::StackInput pre;
      pre.as = ready_inputs();
      pre.as.go = false;
      pre.t_s = in.t_s + start_.ready_s;
      (void)stack_.step(pre);
      pre.as.go = true;
      pre.t_s = in.t_s + start_.go_s;
      (void)stack_.step(pre);
      started_ = true;
    }
    mission::StackInput x;
    x.t_s = in.t_s;
    x.as = ready_inputs();
    x.steer_rad = in.truth.steer_rad;
    frames_.clear();
    if (in.sensors) {
      x.samples = bridge_.convert(*in.sensors, in.t_s, in.truth.steer_rad);
      obs_.resize(in.sensors->cones.size());
      for (std::size_t k = 0; k < in.sensors->cones.size(); ++k) {
        const auto& d = in.sensors->cones[k];
        obs_[k].clear();
        for (const auto& c : d.cones) obs_[k].push_back({c.position_m, c.covariance_m2, c.color});
        frames_.push_back({d.t_s, obs_[k]});
      }
    }
    x.cone_frames = frames_;
    last_ = run(stack_, x);
    sim::VehicleCommand cmd;
    cmd.steer_rad = last_.steer_rad;
    cmd.force_N = stop_requested_ ? std::min(last_.force_N, 0.0) : last_.force_N;
    return cmd;
  }
  /// The run is over (the simulator's end): the stack stops by itself after its laps;
  /// this only forbids driving on.
  void request_stop() { stop_requested_ = true; }

  const mission::AutonomousSystem& stack() const noexcept { return stack_; }
  const mission::StackOutput& last() const noexcept { return last_; }

 private:
  StackDriver(mission::AutonomousSystem s, const sim::SensorSuiteOptions& o, AsStartTimes start)
      : stack_(std::move(s)), bridge_(o), start_(start) {}
  static mission::AsInputs ready_inputs() {
    mission::AsInputs a;
    a.asms_on = a.ebs_armed = a.mission_selected = a.go = true;
    return a;
  }

  mission::AutonomousSystem stack_;
  SensorBridge bridge_;
  AsStartTimes start_;
  std::vector<std::vector<slam::ConeObservation>> obs_;
  std::vector<mission::ConeFrame> frames_;
  mission::StackOutput last_{};
  bool started_ = false, stop_requested_ = false;
};

}  // namespace fsd::closed_loop
