// SPDX-License-Identifier: MIT
#pragma once
// A generic extended Kalman filter over a fixed-size state.
//
// The filter is templated on the scalar and the state dimension; process and
// measurement models are functors checked by concepts (no virtual calls). All
// matrices are fixed-size Eigen types, so predict() and update() allocate
// nothing and are noexcept.
//
// Predict (discrete model x_k+1 = f(x_k, dt), Jacobian F = df/dx):
//   x <- f(x, dt),   P <- F P F' + Q.
// Update (measurement z = h(x) + v, v ~ N(0, R), Jacobian H = dh/dx):
//   y = z - h(x) (or the model's own residual, e.g. wrapped angles)
//   S = H P H' + R,  NIS = y' S^-1 y  (compared with a chi-square gate)
//   K = P H' S^-1,   x <- x + K y
//   P <- (I - K H) P (I - K H)' + K R K'        (Joseph form: stays symmetric
//                                                 positive semi-definite even
//                                                 with a suboptimal K; evaluated
//                                                 in O(N^2 M), see update())
// The result is symmetrised, and nothing is written unless it is finite.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <limits>

#include "fsd/estimation/update_result.hpp"
#include "fsd/models/integrators.hpp"

namespace fsd::estimation {

/// A discrete-time process model: `step(x, dt, F)` returns x(t + dt) and writes
/// the Jacobian F = d x(t + dt) / d x(t).
template <typename M, typename T, int N>
concept DiscreteProcessModel =
    requires(const M& m, const Eigen::Matrix<T, N, 1>& x, const T& dt, Eigen::Matrix<T, N, N>& F) {
      { m.step(x, dt, F) } -> std::convertible_to<Eigen::Matrix<T, N, 1>>;
    };

/// A continuous-time process model xdot = f(x) with an analytic Jacobian
/// `jacobian(x, A)`, A = df/dx. `operator()` must be a template on the scalar or
/// at least accept Eigen::Matrix<T, N, 1>.
template <typename M, typename T, int N>
concept ContinuousProcessModel =
    requires(const M& m, const Eigen::Matrix<T, N, 1>& x, Eigen::Matrix<T, N, N>& A) {
      { m(x) } -> std::convertible_to<Eigen::Matrix<T, N, 1>>;
      m.jacobian(x, A);
    };

/// A measurement model z = h(x) with `static constexpr int kDim`, value
/// `h(x)` and analytic Jacobian `h.jacobian(x, H)`. It may define
/// `residual(z, zhat)` (e.g. to wrap angles); otherwise y = z - zhat.
template <typename M, typename T, int N>
concept MeasurementModel =
    requires { { M::kDim } -> std::convertible_to<int>; } &&
    requires(const M& m, const Eigen::Matrix<T, N, 1>& x, Eigen::Matrix<T, M::kDim, N>& H) {
      { m(x) } -> std::convertible_to<Eigen::Matrix<T, M::kDim, 1>>;
      m.jacobian(x, H);
    };

/// Discretises a continuous model: the state with one classical RK4 step, the
/// transition Jacobian with F = I + A dt + A^2 dt^2 / 2 where A is evaluated at
/// the Euler midpoint x + f(x) dt / 2. This is the first Magnus term of the
/// variational equation dF/dt = A(x(t)) F, accurate to O(dt^3) also for
/// nonlinear models, for one Jacobian and one 8x8 product instead of the four
/// Jacobians of a differentiated RK4 step.
template <typename Model>
struct Discretized {
  Model model{};

  template <typename T, int N>
  Eigen::Matrix<T, N, 1> step(const Eigen::Matrix<T, N, 1>& x, const T& dt,
                              Eigen::Matrix<T, N, N>& F) const noexcept {
    Eigen::Matrix<T, N, N> A;
    const Eigen::Matrix<T, N, 1> mid = x + model(x) * (T(0.5) * dt);
    model.jacobian(mid, A);
    const Eigen::Matrix<T, N, N> Adt = A * dt;
    F.noalias() = Adt * (T(0.5) * Adt);
    F += Adt;
    F.diagonal().array() += T(1);
    return rk4_step(model, x, dt);
  }
};

/// Whether every coefficient is finite (NaN and Inf fail): x * 0 is 0 for a
/// finite x and NaN otherwise, so one vectorised sum decides (Eigen's
/// allFinite() is an out-of-line compare per coefficient).
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  using T = typename Derived::Scalar;
  return (m.array() * T(0)).sum() == T(0);
}

namespace detail {
/// Inverse of a small symmetric matrix S, false unless S is positive definite.
/// M = 1 and M = 2 (every measurement of the vehicle EKF) are closed form, a
/// 2x2 is positive definite iff s00 > 0 and det > 0; larger M use Cholesky.
template <typename T, int M>
bool invert_spd(const Eigen::Matrix<T, M, M>& S, Eigen::Matrix<T, M, M>& Sinv) noexcept {
  if constexpr (M == 1) {
    if (!(S(0, 0) > T(0))) return false;
    Sinv(0, 0) = T(1) / S(0, 0);
    return true;
  } else if constexpr (M == 2) {
    const T det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(S(0, 0) > T(0)) || !(det > T(0))) return false;
    const T inv = T(1) / det;
    Sinv(0, 0) = S(1, 1) * inv;
    Sinv(1, 1) = S(0, 0) * inv;
    Sinv(0, 1) = Sinv(1, 0) = -S(0, 1) * inv;
    return true;
  } else {
    const Eigen::LLT<Eigen::Matrix<T, M, M>> llt(S);
    if (llt.info() != Eigen::Success) return false;
    Sinv = llt.solve(Eigen::Matrix<T, M, M>::Identity());
    Sinv = T(0.5) * (Sinv + Sinv.transpose());
    return true;
  }
}
}  // namespace detail

template <typename T, int N>
class Ekf {
 public:
  static constexpr int kDim = N;
  using Scalar = T;
  using State = Eigen::Matrix<T, N, 1>;
  using Covariance = Eigen::Matrix<T, N, N>;

  Ekf() noexcept : x_(State::Zero()), P_(Covariance::Identity()) {}
  Ekf(const State& x, const Covariance& P) noexcept : x_(x), P_(P) {}

  const State& x() const noexcept { return x_; }
  const Covariance& P() const noexcept { return P_; }

  /// Replaces state and covariance. Returns false (and changes nothing) when
  /// either is not finite or P is not symmetric.
  bool reset(const State& x, const Covariance& P) noexcept {
    if (!all_finite(x) || !all_finite(P)) return false;
    if (((P - P.transpose()).cwiseAbs().maxCoeff()) > T(1e-9) * (T(1) + P.cwiseAbs().maxCoeff()))
      return false;
    x_ = x;
    P_ = T(0.5) * (P + P.transpose());
    return true;
  }

  /// Direct access for a caller that must re-normalise the state (e.g. wrap a
  /// heading angle); the caller keeps the state finite.
  State& mutable_x() noexcept { return x_; }

  /// Predicts over dt >= 0 with discrete process noise Q. Returns false and
  /// leaves the filter untouched when dt, Q or the result are not finite.
  template <typename Model>
    requires DiscreteProcessModel<Model, T, N>
  bool predict(const Model& model, const T& dt, const Covariance& Q) noexcept {
    using std::isfinite;
    if (!(dt >= T(0)) || !isfinite(dt) || !all_finite(Q)) return false;
    Covariance F;
    const State x_new = model.step(x_, dt, F);
    Covariance P_new;
    if constexpr (requires { Model::propagate_covariance(F, P_, P_new); }) {
      Model::propagate_covariance(F, P_, P_new);  // the model knows F's sparsity
    } else {
      P_new.noalias() = F * P_ * F.transpose();
    }
    P_new += Q;
    if (!all_finite(x_new) || !all_finite(P_new)) return false;
    x_ = x_new;
    P_ = T(0.5) * (P_new + P_new.transpose());
    return true;
  }

  /// Fuses measurement z with covariance R through model h. `gate` is the
  /// chi-square threshold for NIS (+infinity disables gating). The state is
  /// changed only when the result is `accepted`.
  template <typename Model>
    requires MeasurementModel<Model, T, N>
  UpdateResult<T> update(const Model& h, const Eigen::Matrix<T, Model::kDim, 1>& z,
                         const Eigen::Matrix<T, Model::kDim, Model::kDim>& R,
                         const T& gate) noexcept {
    constexpr int M = Model::kDim;
    UpdateResult<T> res;
    res.dof = M;
    res.gate = gate;
    if (!all_finite(z)) return reject(res, UpdateStatus::rejected_invalid, "measurement is not finite");
    if (!all_finite(R)) return reject(res, UpdateStatus::rejected_invalid, "measurement covariance is not finite");
    if ((R - R.transpose()).cwiseAbs().maxCoeff() > T(1e-9) * (T(1) + R.cwiseAbs().maxCoeff()))
      return reject(res, UpdateStatus::rejected_invalid, "measurement covariance is not symmetric");
    // A selection model (z = x[I..I+M), H = [0 I 0]) reads P H' and H P H'
    // as blocks of P instead of multiplying by H.
    constexpr bool kSelection = requires { Model::kFirstState; };
    Eigen::Matrix<T, M, N> H;
    Eigen::Matrix<T, N, M> PHt;
    Eigen::Matrix<T, M, M> S;
    if constexpr (kSelection) {
      PHt = P_.template middleCols<M>(Model::kFirstState);
      S = P_.template block<M, M>(Model::kFirstState, Model::kFirstState);
    } else {
      h.jacobian(x_, H);
      PHt.noalias() = P_ * H.transpose();
      S.noalias() = H * PHt;
    }
    const Eigen::Matrix<T, M, 1> zhat = h(x_);
    Eigen::Matrix<T, M, 1> y;
    if constexpr (requires { h.residual(z, zhat); }) {
      y = h.residual(z, zhat);
    } else {
      y = z - zhat;
    }
    S += R;
    S = T(0.5) * (S + S.transpose());
    if (!all_finite(y) || !all_finite(S))
      return reject(res, UpdateStatus::rejected_invalid, "innovation is not finite");
    Eigen::Matrix<T, M, M> Sinv;
    if (!detail::invert_spd(S, Sinv))
      return reject(res, UpdateStatus::rejected_invalid, "innovation covariance is not positive definite");
    res.nis = y.dot(Sinv * y);
    if (!(res.nis >= T(0))) return reject(res, UpdateStatus::rejected_invalid, "NIS is not finite");
    if (res.nis > gate) return reject(res, UpdateStatus::rejected_gate, "NIS above the chi-square gate");
    Eigen::Matrix<T, N, M> K;
    K.noalias() = PHt * Sinv;  // K = P H' S^-1
    const State x_new = x_ + K * y;
    // Joseph form in product order without forming the N x N matrix I - K H:
    //   A = (I - K H) P = P - K (P H')',
    //   A (I - K H)' + K R K' = A - (A H' - K R) K',
    // two rank-M updates, O(N^2 M) instead of O(N^3); no term relies on K
    // being optimal. For a selection H, A H' is a block of A.
    Covariance A = P_;
    A.noalias() -= K * PHt.transpose();
    Eigen::Matrix<T, N, M> D;
    if constexpr (kSelection) {
      D = A.template middleCols<M>(Model::kFirstState);
    } else {
      D.noalias() = A * H.transpose();
    }
    D.noalias() -= K * R;
    Covariance P_new = A;
    P_new.noalias() -= D * K.transpose();
    if (!all_finite(x_new) || !all_finite(P_new))
      return reject(res, UpdateStatus::rejected_invalid, "update produced a non-finite state");
    x_ = x_new;
    P_ = T(0.5) * (P_new + P_new.transpose());
    res.status = UpdateStatus::accepted;
    return res;
  }

 private:
  static UpdateResult<T> reject(UpdateResult<T> r, UpdateStatus s, const char* why) noexcept {
    r.status = s;
    r.reason = why;
    return r;
  }

  State x_;
  Covariance P_;
};

template <int N>
using Ekfd = Ekf<double, N>;
template <int N>
using Ekff = Ekf<float, N>;

}  // namespace fsd::estimation
