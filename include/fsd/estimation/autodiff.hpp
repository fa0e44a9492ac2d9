// SPDX-License-Identifier: MIT
#pragma once
// Jacobians by forward-mode automatic differentiation with ceres::Jet.
//
// Optional: this header needs the Ceres headers (link Ceres::ceres or add its
// include directory); the rest of fsd::estimation does not. Wrap any model whose
// operator() is a template on the scalar:
//   fsd::estimation::Ekf<double, 8> ekf;
//   ekf.update(AutoDiffMeasurement<GssVelocityModel>{{0.3, 0.1}}, z, R, gate);
//   ekf.predict(Discretized<AutoDiffProcess<RigidBodyProcess>>{}, dt, Q);
#include <Eigen/Core>
#include <ceres/jet.h>

namespace fsd::estimation {

/// J = d f(x) / dx at x, for f: R^N -> R^M evaluated with ceres::Jet<double, N>.
template <typename F, int M, int N>
void autodiff_jacobian(const F& f, const Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, M, N>& J) {
  using Jet = ceres::Jet<double, N>;
  Eigen::Matrix<Jet, N, 1> xj;
  for (int i = 0; i < N; ++i) xj[i] = Jet(x[i], i);
  const Eigen::Matrix<Jet, M, 1> yj = f(xj);
  for (int r = 0; r < M; ++r) J.row(r) = yj[r].v.transpose();
}

/// A measurement model whose jacobian() is computed by autodiff of its operator().
template <typename Model>
struct AutoDiffMeasurement : Model {
  using Model::operator();
  template <int N>
  void jacobian(const Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, Model::kDim, N>& H) const {
    autodiff_jacobian(static_cast<const Model&>(*this), x, H);
  }
};

/// A continuous process model whose jacobian() is computed by autodiff.
template <typename Model>
struct AutoDiffProcess : Model {
  using Model::operator();
  template <int N>
  void jacobian(const Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& A) const {
    autodiff_jacobian(static_cast<const Model&>(*this), x, A);
  }
};

}  // namespace fsd::estimation
