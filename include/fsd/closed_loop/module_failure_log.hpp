// SPDX-License-Identifier: MIT
#pragma once
// Module failures of fsd::mission::AutonomousSystem with the last reason, for run
// summaries (fsd-sim's summary.json `modules`). The stack counts failures per module
// (StackTimings, allocation-free) but keeps no text; this log watches the counts after
// each step from outside and names the failure from the module's definition of one
// (fsd/mission/module_timing.hpp) and the stack's state at that step, so the stack itself
// stays unchanged.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include "fsd/mission/autonomous_system.hpp"

namespace fsd::closed_loop {

struct ModuleFailureRecord {
  std::uint64_t count = 0;
  double first_t_s = std::numeric_limits<double>::quiet_NaN();
  double last_t_s = std::numeric_limits<double>::quiet_NaN();
  std::string_view last_reason{};  ///< static text; empty without failures
};

class ModuleFailureLog {
 public:
  /// After each stack step at time t_s (`out` is that step's output).
  void observe(const mission::AutonomousSystem& s, const mission::StackOutput& out, double t_s) noexcept {
    const mission::StackTimings& t = s.timings();
    const mission::ModuleTiming* m[4] = {&t.ekf, &t.slam, &t.planning, &t.control};
    for (int k = 0; k < 4; ++k) {
      ModuleFailureRecord& r = records_[static_cast<std::size_t>(k)];
      if (m[k]->failures() == r.count) continue;
      r.count = m[k]->failures();
      if (!std::isfinite(r.first_t_s)) r.first_t_s = t_s;
      r.last_t_s = t_s;
      r.last_reason = reason(k, s, out);
    }
  }
  /// In kStackModuleNames order: ekf, slam, planning, control.
  const std::array<ModuleFailureRecord, 4>& records() const noexcept { return records_; }

 private:
  static std::string_view reason(int module, const mission::AutonomousSystem& s,
                                 const mission::StackOutput& out) noexcept {
    using mission::StackFault;
    switch (module) {
      case 0:
        if (out.fault == StackFault::estimator_invalid) return out.reason;
        return s.ekf().initialized() ? "no valid EKF estimate (extrapolation failed or non-finite state)"
                                     : "the EKF is not initialised after Go (no GNSS pose yet)";
      case 1:
        if (out.fault == StackFault::slam_diverged) return out.reason;
        return "FastSLAM: degenerate weights (reset to uniform) or a kidnap alarm";
      case 2:
        if (out.fault == StackFault::map_not_closed) return out.reason;
        return "gate tree: no local path on the mapped cones around the car";
      case 3:
        if (out.fault == StackFault::mpc_failed) return out.reason;
        return "MPC: the solution was not usable (bad input or solver failure)";
    }
    return "unknown module";
  }

  std::array<ModuleFailureRecord, 4> records_{};
};

}  // namespace fsd::closed_loop
