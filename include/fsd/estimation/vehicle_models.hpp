// SPDX-License-Identifier: MIT
#pragma once
// Process and measurement models of the paper's 8-state vehicle EKF
// (section "State Estimation"), state x = (X, Y, psi, vx, vy, r, ax, ay):
// ENU position of the vehicle origin, heading, vehicle-frame velocity, yaw
// rate and vehicle-frame acceleration (ISO 8855: x forward, y left, z up).
//
// Every functor is a template on the scalar so it can be evaluated with
// ceres::Jet (see autodiff.hpp); analytic Jacobians are given alongside and are
// tested against automatic and numeric differentiation.
#include <Eigen/Core>
#include <cmath>

#include "fsd/core/angle.hpp"
#include "fsd/models/rigid_body_model.hpp"

namespace fsd::estimation {

inline constexpr int kVehicleEkfDim = kRigidBodyStateSize;  // 8

template <typename T>
using VehicleEkfState = RigidBodyState<T>;
template <typename T>
using VehicleEkfCovariance = Eigen::Matrix<T, kVehicleEkfDim, kVehicleEkfDim>;

/// Rigid body with constant acceleration and yaw rate (fsd::RigidBodyModel), with
/// its analytic Jacobian A = df/dx.
struct RigidBodyProcess {
  template <typename S>
  RigidBodyState<S> operator()(const RigidBodyState<S>& x) const {
    return RigidBodyModel<S>{}(x);
  }

  template <typename S>
  void jacobian(const RigidBodyState<S>& x, Eigen::Matrix<S, 8, 8>& A) const {
    using std::cos;
    using std::sin;
    const S c = cos(x[kRbYaw]), s = sin(x[kRbYaw]);
    const S vx = x[kRbVx], vy = x[kRbVy], r = x[kRbYawRate];
    A.setZero();
    A(kRbX, kRbYaw) = -s * vx - c * vy;
    A(kRbX, kRbVx) = c;
    A(kRbX, kRbVy) = -s;
    A(kRbY, kRbYaw) = c * vx - s * vy;
    A(kRbY, kRbVx) = s;
    A(kRbY, kRbVy) = c;
    A(kRbYaw, kRbYawRate) = S(1);
    A(kRbVx, kRbVy) = r;
    A(kRbVx, kRbYawRate) = vy;
    A(kRbVx, kRbAx) = S(1);
    A(kRbVy, kRbVx) = -r;
    A(kRbVy, kRbYawRate) = -vx;
    A(kRbVy, kRbAy) = S(1);
  }
};

/// Fallback process model when neither GNSS nor the ground-speed sensor is
/// available (paper: "we switch from the rigid body model to the kinematic
/// bicycle model using only the IMU"). Position, heading and vx follow the rigid
/// body; vy and r relax with time constant tau to the kinematic bicycle's
/// values for the measured steering angle d (fsd::KinematicBicycle):
///   vy -> vx lr tan(d) / L,   r -> vx tan(d) / L.
/// With the IMU's yaw rate this keeps vx observable while cornering.
struct KinematicFallbackProcess {
  double steer_rad = 0.0;
  double lr_m = 0.73;
  double wheelbase_m = 1.53;
  double relaxation_s = 0.05;

  template <typename S>
  RigidBodyState<S> operator()(const RigidBodyState<S>& x) const {
    using std::tan;
    RigidBodyState<S> xdot = RigidBodyModel<S>{}(x);
    const S k(tan(steer_rad) / wheelbase_m);
    const S inv_tau(1.0 / relaxation_s);
    xdot[kRbVy] = (x[kRbVx] * S(lr_m) * k - x[kRbVy]) * inv_tau;
    xdot[kRbYawRate] = (x[kRbVx] * k - x[kRbYawRate]) * inv_tau;
    return xdot;
  }

  template <typename S>
  void jacobian(const RigidBodyState<S>& x, Eigen::Matrix<S, 8, 8>& A) const {
    using std::tan;
    RigidBodyProcess{}.jacobian(x, A);
    const S k(tan(steer_rad) / wheelbase_m);
    const S inv_tau(1.0 / relaxation_s);
    A.row(kRbVy).setZero();
    A(kRbVy, kRbVx) = S(lr_m) * k * inv_tau;
    A(kRbVy, kRbVy) = -inv_tau;
    A.row(kRbYawRate).setZero();
    A(kRbYawRate, kRbVx) = k * inv_tau;
    A(kRbYawRate, kRbYawRate) = -inv_tau;
  }
};

namespace detail {
/// z = x[I..I+M): a measurement that reads M consecutive states directly.
template <int I, int M>
struct DirectMeasurement {
  static constexpr int kDim = M;
  static constexpr int kFirstState = I;  ///< H is a selection: Ekf::update reads blocks of P
  template <typename S>
  Eigen::Matrix<S, M, 1> operator()(const RigidBodyState<S>& x) const {
    return x.template segment<M>(I);
  }
  template <typename S>
  void jacobian(const RigidBodyState<S>& /*x*/, Eigen::Matrix<S, M, 8>& H) const {
    H.setZero();
    for (int i = 0; i < M; ++i) H(i, I + i) = S(1);
  }
};
}  // namespace detail

/// GNSS position (X, Y) (paper eq. GNSS_pos), antenna already moved to the origin.
struct GnssPositionModel : detail::DirectMeasurement<kRbX, 2> {};

/// Dual-antenna GNSS heading psi (eq. GNSS_heading); the residual is wrapped.
struct GnssHeadingModel : detail::DirectMeasurement<kRbYaw, 1> {
  template <typename S>
  Eigen::Matrix<S, 1, 1> residual(const Eigen::Matrix<S, 1, 1>& z, const Eigen::Matrix<S, 1, 1>& zhat) const {
    return Eigen::Matrix<S, 1, 1>(angle_diff(z[0], zhat[0]));
  }
};

/// GNSS velocity in the vehicle frame (vx, vy) (eq. GNSS_vel).
struct GnssVelocityModel : detail::DirectMeasurement<kRbVx, 2> {};

/// IMU acceleration (ax, ay), vehicle frame, gravity removed (eq. IMU_a).
struct ImuAccelModel : detail::DirectMeasurement<kRbAx, 2> {};

/// IMU yaw rate r (eq. IMU_r).
struct ImuYawRateModel : detail::DirectMeasurement<kRbYawRate, 1> {};

/// Ground-speed sensor (optical, e.g. Kistler Correvit) at vehicle-frame
/// position p = (px, py): it sees the rigid-body velocity of its own mounting
/// point, v + omega x p with omega = (0, 0, r) (eq. GSS, the lever-arm term):
///   z = (vx - r py, vy + r px).
struct GssVelocityModel {
  static constexpr int kDim = 2;
  double px_m = 0.0;
  double py_m = 0.0;

  template <typename S>
  Eigen::Matrix<S, 2, 1> operator()(const RigidBodyState<S>& x) const {
    return {x[kRbVx] - x[kRbYawRate] * S(py_m), x[kRbVy] + x[kRbYawRate] * S(px_m)};
  }
  template <typename S>
  void jacobian(const RigidBodyState<S>& /*x*/, Eigen::Matrix<S, 2, 8>& H) const {
    H.setZero();
    H(0, kRbVx) = S(1);
    H(0, kRbYawRate) = S(-py_m);
    H(1, kRbVy) = S(1);
    H(1, kRbYawRate) = S(px_m);
  }
};

}  // namespace fsd::estimation
