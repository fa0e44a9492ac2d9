// SPDX-License-Identifier: MIT
#pragma once
// The reference backend: the same OCP solved by NLopt's SLSQP by single shooting over the
// inputs, with exact gradients of the cost and of every constraint from ceres::Jet
// (forward sensitivities dx_k/dU through the Jet Jacobians of the dynamics). Slow (it is
// dense in H) but independent of the fast backend's QP and Gauss-Newton model, so the
// tests use it as the truth.
#include <memory>

#include "fsd/control/mpc_solution.hpp"
#include "fsd/control/ocp.hpp"
#include "fsd/control/trajectory.hpp"
#include "fsd/core/status.hpp"

namespace fsd::control {

struct NloptOptions {
  int max_evaluations = 3000;
  double ftol_rel = 1e-12;
  double xtol_rel = 1e-10;
  double constraint_tol = 1e-8;
  double max_slack = 50.0;
};

class NloptMpcSolver {
 public:
  static Expected<NloptMpcSolver> create(const VehicleParams& params, const MpcOptions& options,
                                         const planning::CenterlineSpline& spline,
                                         const NloptOptions& nlopt = {});
  NloptMpcSolver(NloptMpcSolver&&) noexcept;
  NloptMpcSolver& operator=(NloptMpcSolver&&) noexcept;
  ~NloptMpcSolver();

  /// Solves from the shifted previous solution (or a cold guess). Allocates; not for the car.
  MpcSolution solve(const MpcMeasurement& m);
  /// Starts the next solve from these inputs (the states are rolled out from the measurement).
  void set_guess(const Trajectory& t, const Eigen::Vector2d& origin);
  const Trajectory& trajectory() const noexcept;
  const Ocp& ocp() const noexcept;

 private:
  struct Impl;
  explicit NloptMpcSolver(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsd::control
