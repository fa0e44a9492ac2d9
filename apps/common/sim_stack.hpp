#pragma once
// Glue between the simulator and the full stack (fsd-sim --driver stack, closed-loop
// tests): the simulated sensors become EKF samples and SLAM cone frames for
// fsd::mission::AutonomousSystem, its command goes back to the simulated car. The AS
// start sequence (ASMS on, EBS armed, mission selected; Go after the 5 s in Ready; the
// 3 s hold) is run at simulated times -8 s ... 0 s, so the car may move at t = 0 like
// the other drivers.
#include <cstdio>
#include <string>
#include <vector>

#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim/driver.hpp"
#include "json_writer.hpp"
#include "sim_estimation.hpp"
#include "stack_failures.hpp"

namespace fsd::app {

class StackDriver {
 public:
  static Expected<StackDriver> create(const mission::AutonomousSystemOptions& o, const sim::SensorSuiteOptions& s) {
    auto stack = mission::AutonomousSystem::create(o);
    if (!stack) return stack.error();
    return StackDriver(std::move(*stack), s);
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

/// summary.json's "modules" block: per module median / p99 / max run time [ms], calls
/// and failures (see fsd::mission::StackTimings for what they count); with a failure log,
/// also the last failure's reason and time (`last_failure`, `last_failure_t_s`, null
/// without failures).
inline std::string stack_modules_json(const mission::AutonomousSystem& s, const ModuleFailureLog* log = nullptr) {
  const mission::StackTimings& t = s.timings();
  const mission::ModuleTiming* m[4] = {&t.ekf, &t.slam, &t.planning, &t.control};
  JsonObject o;
  for (int k = 0; k < 4; ++k) {
    JsonObject x;
    x.add("median_ms", 1e3 * m[k]->median_s()).add("p99_ms", 1e3 * m[k]->p99_s()).add("max_ms", 1e3 * m[k]->max_s());
    x.add("calls", static_cast<unsigned long>(m[k]->count())).add("failures", static_cast<unsigned long>(m[k]->failures()));
    if (log) {
      const ModuleFailureRecord& r = log->records()[static_cast<std::size_t>(k)];
      if (r.count) x.add("last_failure", r.last_reason).add("first_failure_t_s", r.first_t_s).add("last_failure_t_s", r.last_t_s);
      else x.raw("last_failure", "null").raw("first_failure_t_s", "null").raw("last_failure_t_s", "null");
    }
    o.add(mission::kStackModuleNames[k], x);
  }
  return o.str();
}

/// One line per module (+ the failures' times and last reason with a log): fsd-sim's
/// console summary and the report's module table.
inline std::string stack_modules_text(const mission::AutonomousSystem& s, const ModuleFailureLog* log = nullptr) {
  const mission::StackTimings& t = s.timings();
  const mission::ModuleTiming* m[4] = {&t.ekf, &t.slam, &t.planning, &t.control};
  std::string out;
  char buf[320];
  for (int k = 0; k < 4; ++k) {
    std::snprintf(buf, sizeof buf, "  %-8s median %.3f ms, p99 %.3f ms, max %.3f ms, %llu calls, %llu failures\n",
                  std::string(mission::kStackModuleNames[k]).c_str(), 1e3 * m[k]->median_s(), 1e3 * m[k]->p99_s(),
                  1e3 * m[k]->max_s(), static_cast<unsigned long long>(m[k]->count()),
                  static_cast<unsigned long long>(m[k]->failures()));
    out += buf;
    if (log && log->records()[static_cast<std::size_t>(k)].count) {
      const ModuleFailureRecord& r = log->records()[static_cast<std::size_t>(k)];
      std::snprintf(buf, sizeof buf, "           failures at t %.2f ... %.2f s, last: %s\n", r.first_t_s, r.last_t_s,
                    std::string(r.last_reason).c_str());
      out += buf;
    }
  }
  return out;
}
inline void print_stack_modules(const mission::AutonomousSystem& s, const ModuleFailureLog* log = nullptr) {
  std::fputs(stack_modules_text(s, log).c_str(), stdout);
}

}  // namespace fsd::app
