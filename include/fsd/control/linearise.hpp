// SPDX-License-Identifier: MIT
#pragma once
// Linearisation of the OCP around a trajectory for the SQP's QP: dynamics Jacobians with
// ceres::Jet (8 derivatives: the 6 vehicle states and the 2 input states, the rest of the
// dynamics is linear), a Gauss-Newton Hessian of the contouring cost (2 J'J of the residual
// P(p) - (X, Y), always positive semidefinite, so the QP stays convex) and linearised
// lane and friction rows. The QP is in deltas: z = z_bar + dz.
#include <ceres/jet.h>

#include "fsd/control/ocp.hpp"
#include "fsd/control/riccati_qp.hpp"
#include "fsd/control/trajectory.hpp"

namespace fsd::control {

using MpcQpStage = QpStage<kNx, kNu, kNc>;

/// The contour residual at (X, Y, p) and its Jacobian with respect to (X, Y, p), for the
/// Gauss-Newton cost of a stage and of the terminal state.
struct ContourLinearisation {
  Eigen::Vector2d r0;
  Eigen::Matrix<double, 2, 3> J;
};
inline ContourLinearisation linearise_contour(const Ocp& ocp, const ceres::Jet<double, 3>& X,
                                              const ceres::Jet<double, 3>& Y,
                                              const ceres::Jet<double, 3>& P) noexcept {
  const Eigen::Matrix<ceres::Jet<double, 3>, 2, 1> rc = ocp.contour_residual(X, Y, P);
  ContourLinearisation c;
  for (int i = 0; i < 2; ++i) {
    c.r0[i] = rc[i].a;
    c.J.row(i) = rc[i].v.transpose();
  }
  return c;
}

namespace detail {

/// Dynamics x_{k+1} = A dx + B du + c around (x_bar_k, u_bar_k): Jet derivatives of the
/// vehicle step, the input states and progress are integrators; c = f(z_bar) - x_bar_{k+1}.
inline void linearise_dynamics(const Ocp& ocp, const OcpX<double>& x, const OcpU<double>& u,
                               const OcpX<double>& x_next, MpcQpStage& st) noexcept {
  using J8 = ceres::Jet<double, 8>;
  const double dt = ocp.options().dt_s;
  VehicleState<J8> v;
  for (int i = 0; i < 6; ++i) v[i] = J8(x[i], i);
  const J8 steer(x[sSteer], 6), force(x[sForce], 7);
  const VehicleState<J8> vn = ocp.vehicle_step<J8>(v, steer, force);
  st.A.setZero();
  st.B.setZero();
  OcpX<double> f;
  for (int i = 0; i < 6; ++i) {
    f[i] = vn[i].a;
    for (int j = 0; j < 6; ++j) st.A(i, j) = vn[i].v[j];
    st.A(i, sSteer) = vn[i].v[6];
    st.A(i, sForce) = vn[i].v[7];
  }
  f[sSteer] = x[sSteer] + dt * u[uSteerRate];
  f[sForce] = x[sForce] + u[uForceRate];
  f[sP] = x[sP] + u[uProgress];
  st.A(sSteer, sSteer) = st.A(sForce, sForce) = st.A(sP, sP) = 1.0;
  st.B(sSteer, uSteerRate) = dt;
  st.B(sForce, uForceRate) = 1.0;
  st.B(sP, uProgress) = 1.0;
  st.c = f - x_next;
}

/// Stage cost: Gauss-Newton on the contour residual, exact elsewhere (quadratic or linear).
inline void linearise_stage_cost(const Ocp& ocp, const OcpX<double>& x, const OcpU<double>& u,
                                 MpcQpStage& st) noexcept {
  using J3 = ceres::Jet<double, 3>;
  const MpcOptions& o = ocp.options();
  const J3 X(x[sX], 0), Y(x[sY], 1), P(x[sP], 2);
  const ContourLinearisation contour = linearise_contour(ocp, X, Y, P);
  const Eigen::Vector2d& r0 = contour.r0;
  const Eigen::Matrix<double, 2, 3>& Jc = contour.J;
  const int idx[3] = {sX, sY, sP};
  st.Q.setZero();
  st.q.setZero();
  const Eigen::Matrix3d Hc = 2.0 * o.q_contour * Jc.transpose() * Jc;
  const Eigen::Vector3d gc = 2.0 * o.q_contour * Jc.transpose() * r0;
  for (int i = 0; i < 3; ++i) {
    st.q[idx[i]] += gc[i];
    for (int j = 0; j < 3; ++j) st.Q(idx[i], idx[j]) += Hc(i, j);
  }
  st.q[sVx] -= o.q_speed;
  st.Q(sR, sR) += 2.0 * o.q_yaw_rate;
  st.q[sR] += 2.0 * o.q_yaw_rate * x[sR];
  st.Q.diagonal().array() += o.regularisation;
  st.S.setZero();
  st.R.setZero();
  st.R(uSteerRate, uSteerRate) = 2.0 * o.q_steer_rate;
  st.R(uForceRate, uForceRate) = 2.0 * o.q_force_rate;
  st.R(uSlack, uSlack) = 2.0 * o.q_slack;
  st.R.diagonal().array() += o.regularisation;
  st.r << 2.0 * o.q_steer_rate * u[uSteerRate], 2.0 * o.q_force_rate * u[uForceRate], -o.q_progress,
      2.0 * o.q_slack * u[uSlack] + o.q_slack_linear;
}

/// Constraints c(z_bar) + G dz <= 0: input-rate and progress bounds, the input-state
/// bounds (not on stage 0, whose state is measured), lane and friction rows softened by
/// the slack.
inline void linearise_constraints(const Ocp& ocp, const OcpX<double>& x, const OcpU<double>& u,
                                  int stage, MpcQpStage& st) noexcept {
  using J3 = ceres::Jet<double, 3>;
  const bool first_stage = stage == 0;
  st.h = -ocp.constraints<double>(x, u, stage);
  st.Gx.setZero();
  st.Gu.setZero();
  st.Gu(0, uSteerRate) = 1.0;
  st.Gu(1, uSteerRate) = -1.0;
  st.Gu(2, uForceRate) = 1.0;
  st.Gu(3, uForceRate) = -1.0;
  st.Gu(4, uProgress) = 1.0;
  st.Gu(5, uProgress) = -1.0;
  st.Gu(6, uSlack) = -1.0;
  if (!first_stage) {
    st.Gx(7, sSteer) = 1.0;
    st.Gx(8, sSteer) = -1.0;
    st.Gx(9, sForce) = 1.0;
    st.Gx(10, sForce) = -1.0;
  }
  const int idx[3] = {sX, sY, sP};
  J3 e, left, right;  // the lane row's offset and bounds (per-point bounds carry their slope)
  ocp.lane_limits(J3(x[sX], 0), J3(x[sY], 1), J3(x[sP], 2), e, left, right);
  for (int i = 0; i < 3; ++i) {
    st.Gx(11, idx[i]) = e.v[i] - left.v[i];
    st.Gx(12, idx[i]) = -e.v[i] - right.v[i];
  }
  const J3 fr = ocp.friction_use(J3(x[sVx], 0), J3(x[sR], 1), J3(x[sForce], 2));
  st.Gx(13, sVx) = fr.v[0];
  st.Gx(13, sR) = fr.v[1];
  st.Gx(13, sForce) = fr.v[2];
  st.Gx(14, sVx) = 1.0;
  st.Gx(15, sVx) = -1.0;
  for (int row = 11; row < kNc; ++row) st.Gu(row, uSlack) = -1.0;
}

}  // namespace detail

/// Fills the QP data of stage k from (x_bar_k, u_bar_k) and x_bar_{k+1}.
inline void linearise_stage(const Ocp& ocp, const OcpX<double>& x, const OcpU<double>& u,
                            const OcpX<double>& x_next, int stage, MpcQpStage& st) noexcept {
  detail::linearise_dynamics(ocp, x, u, x_next, st);
  detail::linearise_stage_cost(ocp, x, u, st);
  detail::linearise_constraints(ocp, x, u, stage, st);
}

/// Terminal cost (Gauss-Newton) around x_bar_H.
inline void linearise_terminal(const Ocp& ocp, const OcpX<double>& x, Eigen::Matrix<double, kNx, kNx>& Q,
                               Eigen::Matrix<double, kNx, 1>& q) noexcept {
  using J3 = ceres::Jet<double, 3>;
  const MpcOptions& o = ocp.options();
  const ContourLinearisation contour = linearise_contour(ocp, J3(x[sX], 0), J3(x[sY], 1), J3(x[sP], 2));
  const Eigen::Vector2d& r0 = contour.r0;
  const Eigen::Matrix<double, 2, 3>& Jc = contour.J;
  const int idx[3] = {sX, sY, sP};
  Q.setZero();
  q.setZero();
  const Eigen::Matrix3d Hc = 2.0 * o.q_contour * Jc.transpose() * Jc;
  const Eigen::Vector3d gc = 2.0 * o.q_contour * Jc.transpose() * r0;
  for (int i = 0; i < 3; ++i) {
    q[idx[i]] += gc[i];
    for (int j = 0; j < 3; ++j) Q(idx[i], idx[j]) += Hc(i, j);
  }
  q[sVx] -= o.q_speed;
  Q(sR, sR) += 2.0 * o.q_yaw_rate;
  q[sR] += 2.0 * o.q_yaw_rate * x[sR];
  Q.diagonal().array() += o.regularisation;
}

}  // namespace fsd::control
