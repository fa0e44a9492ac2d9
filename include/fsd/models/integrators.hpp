// SPDX-License-Identifier: MIT
#pragma once
// Fixed-step discretisation of continuous-time models xdot = f(x, u).
// Works with any functor taking (state, input), or (state) for autonomous models.

namespace fsd {

template <typename F, typename State, typename Input, typename Scalar>
State euler_step(const F& f, const State& x, const Input& u, const Scalar& dt) {
  return x + f(x, u) * dt;
}

template <typename F, typename State, typename Input, typename Scalar>
State rk4_step(const F& f, const State& x, const Input& u, const Scalar& dt) {
  const Scalar half = dt * Scalar(0.5);
  const State k1 = f(x, u);
  const State k2 = f(State(x + k1 * half), u);
  const State k3 = f(State(x + k2 * half), u);
  const State k4 = f(State(x + k3 * dt), u);
  return x + (k1 + k2 * Scalar(2) + k3 * Scalar(2) + k4) * (dt / Scalar(6));
}

/// Autonomous versions (no input), e.g. for RigidBodyModel.
template <typename F, typename State, typename Scalar>
State euler_step(const F& f, const State& x, const Scalar& dt) {
  return x + f(x) * dt;
}

template <typename F, typename State, typename Scalar>
State rk4_step(const F& f, const State& x, const Scalar& dt) {
  const Scalar half = dt * Scalar(0.5);
  const State k1 = f(x);
  const State k2 = f(State(x + k1 * half));
  const State k3 = f(State(x + k2 * half));
  const State k4 = f(State(x + k3 * dt));
  return x + (k1 + k2 * Scalar(2) + k3 * Scalar(2) + k4) * (dt / Scalar(6));
}

}  // namespace fsd
