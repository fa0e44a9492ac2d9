// SPDX-License-Identifier: MIT
#pragma once
// What both MPC backends take and return, so they can be swapped and compared.
#include <limits>
#include <string_view>

#include "fsd/models/vehicle_state.hpp"

namespace fsd::control {

enum class MpcStatus {
  solved,          ///< converged (or the RTI iterations done) with a usable command
  max_iterations,  ///< iteration limit hit; the command is still the best iterate
  bad_input,       ///< NaN/Inf in the measured state: the last safe command is held
  solver_failure,  ///< the QP/NLP failed: the last safe command is held, warm start reset
};

constexpr std::string_view to_string(MpcStatus s) noexcept {
  switch (s) {
    case MpcStatus::solved: return "solved";
    case MpcStatus::max_iterations: return "max_iterations";
    case MpcStatus::bad_input: return "bad_input";
    case MpcStatus::solver_failure: return "solver_failure";
  }
  return "unknown";
}

/// The measured state handed to a solve: the vehicle state and the actuator state
/// (steering angle and force the car currently applies).
struct MpcMeasurement {
  VehicleState<double> state = VehicleState<double>::Zero();
  double steer_rad = 0.0;
  double force_N = 0.0;
};

struct MpcSolution {
  MpcStatus status = MpcStatus::solver_failure;
  int iterations = 0;      ///< SQP iterations (RTI) or NLopt evaluations
  int qp_iterations = 0;   ///< interior-point iterations summed over the SQP iterations
  double cost = std::numeric_limits<double>::quiet_NaN();
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();  ///< incl. dynamics defects
  double kkt_residual = std::numeric_limits<double>::quiet_NaN();  ///< of the last QP (fast backend)
  double solve_time_ms = 0.0;
  double steer_cmd_rad = 0.0;  ///< command: the planned steering angle after one stage
  double force_cmd_N = 0.0;    ///< and the planned force
  double progress_m = 0.0;     ///< centerline progress p of the measured state
  bool usable() const noexcept { return status == MpcStatus::solved || status == MpcStatus::max_iterations; }
};

}  // namespace fsd::control
