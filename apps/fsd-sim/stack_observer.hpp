// SPDX-License-Identifier: MIT
#pragma once
// fsd-sim --driver stack: what the stack did, next to the truth. Wraps the stack's
// simulator glue (closed_loop::StackDriver, or closed_loop::RecordingStackDriver with --record) and after each
// control step keeps the stack's pose beside the true pose of the same instant, and the
// module failures with their reason (closed_loop::ModuleFailureLog). The simulator's truth is only
// read here, never handed to the stack.
#include <vector>

#include "fsd/closed_loop/module_failure_log.hpp"
#include "fsd/closed_loop/recording_stack_driver.hpp"
#include "fsd/closed_loop/stack_driver.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim/driver.hpp"

namespace fsd::app {

/// One control step: the stack's pose (StackOutput::pose) and the truth at t_s.
struct StackTraceRow {
  double t_s = 0.0;
  Pose2d estimate{}, truth{};
  mission::StackPhase phase = mission::StackPhase::waiting;
};

inline const mission::AutonomousSystem& stack_of(const closed_loop::StackDriver& d) { return d.stack(); }
inline const mission::AutonomousSystem& stack_of(const closed_loop::RecordingStackDriver& d) { return d.loop().stack(); }
inline const mission::StackOutput& last_of(const closed_loop::StackDriver& d) { return d.last(); }
inline const mission::StackOutput& last_of(const closed_loop::RecordingStackDriver& d) { return d.loop().last(); }

template <typename D>
class StackObserver {
 public:
  explicit StackObserver(D& d) : d_(d) { trace_.reserve(1 << 16); }

  sim::VehicleCommand step(const sim::DriverInput& in) {
    const sim::VehicleCommand cmd = d_.step(in);
    const mission::StackOutput& out = last_of(d_);
    // Before Go the stack has no pose of its own (it waits at the origin of its frame).
    if (out.phase != mission::StackPhase::waiting) trace_.push_back({in.t_s, out.pose, in.truth.pose, out.phase});
    failures_.observe(stack_of(d_), out, in.t_s);
    return cmd;
  }
  void request_stop() { d_.request_stop(); }

  const std::vector<StackTraceRow>& trace() const noexcept { return trace_; }
  const closed_loop::ModuleFailureLog& failures() const noexcept { return failures_; }
  const mission::AutonomousSystem& stack() const { return stack_of(d_); }

 private:
  D& d_;
  std::vector<StackTraceRow> trace_;
  closed_loop::ModuleFailureLog failures_;
};

}  // namespace fsd::app
