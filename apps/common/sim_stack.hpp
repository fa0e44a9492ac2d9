#pragma once
// Glue between the simulator and the full stack (fsd-sim --driver stack, closed-loop
// tests): the simulated sensors become EKF samples and SLAM cone frames for
// fsd::mission::AutonomousSystem, its command goes back to the simulated car. The AS
// start sequence (ASMS on, EBS armed, mission selected; Go after the 5 s in Ready; the
// 3 s hold) is run at simulated times -8 s ... 0 s, so the car may move at t = 0 like
// the other drivers.
#include <vector>

#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim/driver.hpp"
#include "sim_estimation.hpp"

namespace fsd::app {

class StackDriver {
 public:
  static Expected<StackDriver> create(const mission::AutonomousSystemOptions& o, const sim::SensorSuiteOptions& s) {
    auto stack = mission::AutonomousSystem::create(o);
    if (!stack) return stack.error();
    return StackDriver(std::move(*stack), s);
  }

  sim::VehicleCommand step(const sim::DriverInput& in) {
    if (!started_) {
      mission::StackInput pre;
      pre.as = ready_inputs();
      pre.as.go = false;
      pre.t_s = in.t_s - 8.0;
      (void)stack_.step(pre);
      pre.as.go = true;
      pre.t_s = in.t_s - 3.0;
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
    last_ = stack_.step(x);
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
  StackDriver(mission::AutonomousSystem s, const sim::SensorSuiteOptions& o) : stack_(std::move(s)), bridge_(o) {}
  static mission::AsInputs ready_inputs() {
    mission::AsInputs a;
    a.asms_on = a.ebs_armed = a.mission_selected = a.go = true;
    return a;
  }

  mission::AutonomousSystem stack_;
  SensorBridge bridge_;
  std::vector<std::vector<slam::ConeObservation>> obs_;
  std::vector<mission::ConeFrame> frames_;
  mission::StackOutput last_{};
  bool started_ = false, stop_requested_ = false;
};

}  // namespace fsd::app
