// SPDX-License-Identifier: MIT
#pragma once
// The rigid-body process model discretised for the EKF predict, written out
// for its structure. Mathematically it is Discretized<RigidBodyProcess>:
//   state:       one classical RK4 step of xdot = f(x);
//   transition:  F = I + B + B^2 / 2,  B = A(x_mid) h,  x_mid = x + f(x) h / 2
//                (first Magnus term of dF/dt = A F, error O(h^3)),
// so the filter's numbers do not change (tests compare both to 1e-12). What
// changes is the cost, which the generic path spends on dense 8x8 algebra:
//   * r, ax, ay are constant over a step and psi grows linearly (psi' = r), so
//     the RK4 stages need only three headings (psi, psi + r h/2, psi + r h),
//     which are one sin/cos and two small rotations, and the Jacobian's
//     midpoint is RK4's second stage;
//   * A is sparse (13 non-zeros), so B^2 / 2 has 14 non-zeros
//     that are written in closed form instead of an 8x8 product;
//   * F = I except in rows 0..4 with 21 off-identity terms, so F P F' is two
//     passes of 21 column AXPYs (336 multiply-adds) instead of two dense 8x8
//     products (1024); propagate_covariance() is picked up by Ekf::predict.
#include <Eigen/Core>
#include <cmath>

#include "fsd/models/rigid_body_model.hpp"

namespace fsd::estimation {

struct RigidBodyStep {
  template <typename T>
  using State = RigidBodyState<T>;
  template <typename T>
  using Matrix = Eigen::Matrix<T, kRigidBodyStateSize, kRigidBodyStateSize>;

  /// x(t + h) by RK4 and the transition F (every coefficient is written).
  template <typename T>
  State<T> step(const State<T>& x, const T& h, Matrix<T>& F) const noexcept {
    using std::cos;
    using std::sin;
    const T half = h * T(0.5);
    const T psi = x[kRbYaw], vx = x[kRbVx], vy = x[kRbVy];
    const T r = x[kRbYawRate], ax = x[kRbAx], ay = x[kRbAy];
    // Headings psi, psi + r h/2 and psi + r h: one sin/cos and two rotations by
    // the small angle r h/2 (the same numbers as three sin/cos calls to ~1e-16).
    const T c0 = cos(psi), s0 = sin(psi);
    T cd, sd;
    small_angle_cos_sin(r * half, cd, sd);
    const T cm = c0 * cd - s0 * sd, sm = s0 * cd + c0 * sd;
    const T c1 = cm * cd - sm * sd, s1 = sm * cd + cm * sd;

    // RK4 stages of (X', Y', vx', vy'); psi' = r and the rest are constant.
    const T k1X = c0 * vx - s0 * vy, k1Y = s0 * vx + c0 * vy;
    const T k1u = ax + r * vy, k1w = ay - r * vx;
    const T u2 = vx + k1u * half, w2 = vy + k1w * half;  // velocity at the midpoint
    const T k2X = cm * u2 - sm * w2, k2Y = sm * u2 + cm * w2;
    const T k2u = ax + r * w2, k2w = ay - r * u2;
    const T u3 = vx + k2u * half, w3 = vy + k2w * half;
    const T k3X = cm * u3 - sm * w3, k3Y = sm * u3 + cm * w3;
    const T k3u = ax + r * w3, k3w = ay - r * u3;
    const T u4 = vx + k3u * h, w4 = vy + k3w * h;
    const T k4X = c1 * u4 - s1 * w4, k4Y = s1 * u4 + c1 * w4;
    const T k4u = ax + r * w4, k4w = ay - r * u4;

    const T sixth = h / T(6);
    State<T> out = x;
    out[kRbX] += (k1X + k2X * T(2) + k3X * T(2) + k4X) * sixth;
    out[kRbY] += (k1Y + k2Y * T(2) + k3Y * T(2) + k4Y) * sixth;
    out[kRbYaw] += (r + r * T(2) + r * T(2) + r) * sixth;
    out[kRbVx] += (k1u + k2u * T(2) + k3u * T(2) + k4u) * sixth;
    out[kRbVy] += (k1w + k2w * T(2) + k3w * T(2) + k4w) * sixth;

    // F = I + B + B^2/2 at the midpoint (cm, sm, u2, w2); see RigidBodyProcess
    // for A. (B^2)(0..1, 5) cancel exactly and are zero here.
    const T h2 = h * half;  // h^2 / 2
    F.setIdentity();
    F(kRbX, kRbYaw) = -(sm * u2 + cm * w2) * h;
    F(kRbX, kRbVx) = cm * h + sm * r * h2;
    F(kRbX, kRbVy) = -sm * h + cm * r * h2;
    F(kRbX, kRbAx) = cm * h2;
    F(kRbX, kRbAy) = -sm * h2;
    F(kRbY, kRbYaw) = (cm * u2 - sm * w2) * h;
    F(kRbY, kRbVx) = sm * h - cm * r * h2;
    F(kRbY, kRbVy) = cm * h + sm * r * h2;
    F(kRbY, kRbAx) = sm * h2;
    F(kRbY, kRbAy) = cm * h2;
    F(kRbYaw, kRbYawRate) = h;
    F(kRbVx, kRbVx) = T(1) - r * r * h2;
    F(kRbVx, kRbVy) = r * h;
    F(kRbVx, kRbYawRate) = w2 * h - r * u2 * h2;
    F(kRbVx, kRbAx) = h;
    F(kRbVx, kRbAy) = r * h2;
    F(kRbVy, kRbVx) = -r * h;
    F(kRbVy, kRbVy) = T(1) - r * r * h2;
    F(kRbVy, kRbYawRate) = -u2 * h - r * w2 * h2;
    F(kRbVy, kRbAx) = -r * h2;
    F(kRbVy, kRbAy) = h;
    return out;
  }

  /// out = F P F' for an F with step()'s sparsity (out must not alias P).
  template <typename T>
  static void propagate_covariance(const Matrix<T>& F, const Matrix<T>& P, Matrix<T>& out) noexcept {
    // V = P F' (column j of M F' is sum_k F(j, k) M.col(k)); V' = F P, since P
    // is symmetric, and out = (V') F' by the same column pass.
    Matrix<T> V;
    times_Ft(F, P, V);
    const Matrix<T> Vt = V.transpose();
    times_Ft(F, Vt, out);
  }

 private:
  // cos and sin of a (typically tiny) angle: r h / 2 is ~0.01 rad at 200 Hz.
  // Below 0.1 rad the Taylor series to degree 10 is exact in double (the
  // first omitted terms are < 3e-19); larger angles use the library.
  template <typename T>
  static void small_angle_cos_sin(const T& a, T& c, T& s) noexcept {
    using std::abs;
    using std::cos;
    using std::sin;
    if (!(abs(a) < T(0.1))) {
      c = cos(a);
      s = sin(a);
      return;
    }
    const T a2 = a * a;
    s = a * (T(1) - a2 * T(1.0 / 6) * (T(1) - a2 * T(1.0 / 20) * (T(1) - a2 * T(1.0 / 42) *
                                                                       (T(1) - a2 * T(1.0 / 72)))));
    c = T(1) - a2 * T(0.5) * (T(1) - a2 * T(1.0 / 12) * (T(1) - a2 * T(1.0 / 30) *
                                                             (T(1) - a2 * T(1.0 / 56) * (T(1) - a2 * T(1.0 / 90)))));
  }

  // out = M F' for F = I outside rows 0..4, with the pattern written by step().
  template <typename T>
  static void times_Ft(const Matrix<T>& F, const Matrix<T>& M, Matrix<T>& out) noexcept {
    out.col(kRbX) = M.col(kRbX) + F(kRbX, kRbYaw) * M.col(kRbYaw) + F(kRbX, kRbVx) * M.col(kRbVx) +
                    F(kRbX, kRbVy) * M.col(kRbVy) + F(kRbX, kRbAx) * M.col(kRbAx) + F(kRbX, kRbAy) * M.col(kRbAy);
    out.col(kRbY) = M.col(kRbY) + F(kRbY, kRbYaw) * M.col(kRbYaw) + F(kRbY, kRbVx) * M.col(kRbVx) +
                    F(kRbY, kRbVy) * M.col(kRbVy) + F(kRbY, kRbAx) * M.col(kRbAx) + F(kRbY, kRbAy) * M.col(kRbAy);
    out.col(kRbYaw) = M.col(kRbYaw) + F(kRbYaw, kRbYawRate) * M.col(kRbYawRate);
    for (int j : {int(kRbVx), int(kRbVy)})
      out.col(j) = F(j, kRbVx) * M.col(kRbVx) + F(j, kRbVy) * M.col(kRbVy) + F(j, kRbYawRate) * M.col(kRbYawRate) +
                   F(j, kRbAx) * M.col(kRbAx) + F(j, kRbAy) * M.col(kRbAy);
    out.template rightCols<3>() = M.template rightCols<3>();
  }
};

}  // namespace fsd::estimation
