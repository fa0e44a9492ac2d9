// SPDX-License-Identifier: MIT
// The generic EKF against an independently written linear Kalman filter
// (standard form, explicit inverse, dynamic matrices) and hand-computed cases.
#include "fsd/estimation/ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

namespace fe = fsd::estimation;

namespace {

// Constant-velocity 2D model, state (px, py, vx, vy): exact discrete model.
struct ConstantVelocity {
  template <typename T, int N>
  Eigen::Matrix<T, N, 1> step(const Eigen::Matrix<T, N, 1>& x, const T& dt, Eigen::Matrix<T, N, N>& F) const {
    F.setIdentity();
    F(0, 2) = dt;
    F(1, 3) = dt;
    return F * x;
  }
};

struct PositionMeasurement {
  static constexpr int kDim = 2;
  Eigen::Vector2d operator()(const Eigen::Vector4d& x) const { return x.head<2>(); }
  void jacobian(const Eigen::Vector4d&, Eigen::Matrix<double, 2, 4>& H) const {
    H.setZero();
    H(0, 0) = H(1, 1) = 1.0;
  }
};

struct Scalar1 {
  static constexpr int kDim = 1;
  Eigen::Matrix<double, 1, 1> operator()(const Eigen::Matrix<double, 1, 1>& x) const { return x; }
  void jacobian(const Eigen::Matrix<double, 1, 1>&, Eigen::Matrix<double, 1, 1>& H) const { H(0, 0) = 1.0; }
};

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST(EstimationEkf, ScalarUpdateByHand) {
  fe::Ekf<double, 1> ekf(Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(4.0));
  const auto r = ekf.update(Scalar1{}, Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(1.0), kInf);
  ASSERT_TRUE(r.accepted());
  // K = 4 / 5, x = 0.8, P = (1 - K) 4 = 0.8, NIS = 1 / 5.
  EXPECT_NEAR(ekf.x()[0], 0.8, 1e-15);
  EXPECT_NEAR(ekf.P()(0, 0), 0.8, 1e-15);
  EXPECT_NEAR(r.nis, 0.2, 1e-15);
  EXPECT_EQ(r.dof, 1);
}

TEST(EstimationEkf, LinearGaussianEqualsClosedFormKalmanFilter) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector4d x0(1.0, -2.0, 0.5, 0.3);
  Eigen::Matrix4d P0 = Eigen::Matrix4d::Identity() * 2.0;
  P0(0, 2) = P0(2, 0) = 0.3;
  fe::Ekf<double, 4> ekf(x0, P0);
  Eigen::VectorXd x = x0;
  Eigen::MatrixXd P = P0;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Identity() * 0.01;
  Eigen::Matrix2d R;
  R << 0.2, 0.05, 0.05, 0.3;
  for (int k = 0; k < 100; ++k) {
    const double dt = 0.05 + 0.01 * (k % 7);
    ASSERT_TRUE(ekf.predict(ConstantVelocity{}, dt, Q));
    Eigen::MatrixXd F = Eigen::MatrixXd::Identity(4, 4);
    F(0, 2) = F(1, 3) = dt;
    x = F * x;
    P = F * P * F.transpose() + Eigen::MatrixXd(Q);
    const Eigen::Vector2d z(std::sin(0.1 * k) + g(rng), std::cos(0.1 * k) + g(rng));
    const auto r = ekf.update(PositionMeasurement{}, z, R, kInf);
    ASSERT_TRUE(r.accepted());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 4);
    H(0, 0) = H(1, 1) = 1.0;
    const Eigen::MatrixXd S = H * P * H.transpose() + Eigen::MatrixXd(R);
    const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
    const Eigen::VectorXd y = Eigen::VectorXd(z) - H * x;
    EXPECT_NEAR(r.nis, (y.transpose() * S.inverse() * y)(0, 0), 1e-9);
    x = x + K * y;
    P = (Eigen::MatrixXd::Identity(4, 4) - K * H) * P;
    ASSERT_LE((ekf.x() - Eigen::Vector4d(x)).cwiseAbs().maxCoeff(), 1e-9) << k;
    ASSERT_LE((ekf.P() - Eigen::Matrix4d(P)).cwiseAbs().maxCoeff(), 1e-9) << k;
    EXPECT_EQ((ekf.P() - ekf.P().transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(EstimationEkf, GateRejectsWithoutTouchingState) {
  fe::Ekf<double, 1> ekf(Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(3.0));
  // S = 4: a 10 sigma innovation is 20, NIS = 100.
  const auto r = ekf.update(Scalar1{}, Eigen::Matrix<double, 1, 1>(20.0), Eigen::Matrix<double, 1, 1>(1.0), 10.8);
  EXPECT_EQ(r.status, fe::UpdateStatus::rejected_gate);
  EXPECT_NEAR(r.nis, 100.0, 1e-12);
  EXPECT_EQ(ekf.x()[0], 0.0);
  EXPECT_EQ(ekf.P()(0, 0), 3.0);
  EXPECT_STRNE(r.reason, "");
}

TEST(EstimationEkf, InvalidInputLeavesStateUntouched) {
  const Eigen::Vector4d x0(1, 2, 3, 4);
  const Eigen::Matrix4d P0 = Eigen::Matrix4d::Identity();
  fe::Ekf<double, 4> ekf(x0, P0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  auto expect_untouched = [&](const fe::UpdateResult<double>& r, const char* what) {
    EXPECT_EQ(r.status, fe::UpdateStatus::rejected_invalid) << what;
    EXPECT_STRNE(r.reason, "") << what;
    EXPECT_EQ(ekf.x(), x0) << what;
    EXPECT_EQ(ekf.P(), P0) << what;
  };
  expect_untouched(ekf.update(PositionMeasurement{}, Eigen::Vector2d(nan, 0), R, kInf), "NaN z");
  expect_untouched(ekf.update(PositionMeasurement{}, Eigen::Vector2d(kInf, 0), R, kInf), "Inf z");
  Eigen::Matrix2d Rn = R;
  Rn(1, 1) = nan;
  expect_untouched(ekf.update(PositionMeasurement{}, Eigen::Vector2d(0, 0), Rn, kInf), "NaN R");
  Eigen::Matrix2d Ra = R;
  Ra(0, 1) = 0.5;
  expect_untouched(ekf.update(PositionMeasurement{}, Eigen::Vector2d(0, 0), Ra, kInf), "asymmetric R");
  expect_untouched(ekf.update(PositionMeasurement{}, Eigen::Vector2d(0, 0), -3.0 * R, kInf), "S not PD");
  const Eigen::Matrix4d Q = Eigen::Matrix4d::Identity();
  EXPECT_FALSE(ekf.predict(ConstantVelocity{}, -0.1, Q));
  EXPECT_FALSE(ekf.predict(ConstantVelocity{}, nan, Q));
  EXPECT_FALSE(ekf.predict(ConstantVelocity{}, 0.1, Eigen::Matrix4d::Constant(nan)));
  EXPECT_EQ(ekf.x(), x0);
  EXPECT_EQ(ekf.P(), P0);
  EXPECT_FALSE(ekf.reset(Eigen::Vector4d::Constant(nan), P0));
  Eigen::Matrix4d Pa = P0;
  Pa(0, 3) = 1.0;
  EXPECT_FALSE(ekf.reset(x0, Pa));
  EXPECT_EQ(ekf.x(), x0);
}

TEST(EstimationEkf, JosephFormKeepsCovariancePsdWithTinyNoise) {
  // A nearly noiseless measurement of a strongly correlated state: the simple
  // (I - K H) P form loses symmetry/PSD here, Joseph form must not.
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity() * 1e4;
  P(0, 2) = P(2, 0) = 9999.0;
  fe::Ekf<double, 4> ekf(Eigen::Vector4d::Zero(), P);
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(ekf.predict(ConstantVelocity{}, 0.01, Eigen::Matrix4d::Identity() * 1e-12));
    (void)ekf.update(PositionMeasurement{}, Eigen::Vector2d(0.01 * k, 0.0), Eigen::Matrix2d::Identity() * 1e-12, kInf);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(ekf.P());
    ASSERT_GE(es.eigenvalues().minCoeff(), -1e-9 * ekf.P().cwiseAbs().maxCoeff()) << k;
    ASSERT_EQ((ekf.P() - ekf.P().transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

namespace {
/// z = x[0..M) of a 4-state filter, dense Jacobian (no kFirstState).
template <int M>
struct FirstStates {
  static constexpr int kDim = M;
  Eigen::Matrix<double, M, 1> operator()(const Eigen::Vector4d& x) const { return x.head<M>(); }
  void jacobian(const Eigen::Vector4d&, Eigen::Matrix<double, M, 4>& H) const {
    H.setZero();
    for (int i = 0; i < M; ++i) H(i, i) = 1.0;
  }
};

template <int M>
void expect_non_pd_rejected(const Eigen::Matrix<double, M, M>& R, const char* what) {
  const Eigen::Vector4d x0(1, 2, 3, 4);
  const Eigen::Matrix4d P0 = Eigen::Matrix4d::Identity();
  fe::Ekf<double, 4> ekf(x0, P0);
  const auto r = ekf.update(FirstStates<M>{}, Eigen::Matrix<double, M, 1>::Zero(), R, kInf);
  EXPECT_EQ(r.status, fe::UpdateStatus::rejected_invalid) << what;
  EXPECT_STREQ(r.reason, "innovation covariance is not positive definite") << what;
  EXPECT_EQ(ekf.x(), x0) << what;
  EXPECT_EQ(ekf.P(), P0) << what;
}
}  // namespace

TEST(EstimationEkf, IndefiniteInnovationCovarianceRejectedForEverySize) {
  // S = I + R: the closed-form 1x1 and 2x2 inverses and the Cholesky (3x3)
  // must all see an indefinite S, including one with a positive S(0, 0).
  expect_non_pd_rejected<1>(Eigen::Matrix<double, 1, 1>(-1.0), "1x1 S = 0");
  Eigen::Matrix2d R2 = Eigen::Vector2d(1.0, -3.0).asDiagonal();
  expect_non_pd_rejected<2>(R2, "2x2 S = diag(2, -2)");
  R2 << 0.0, 1.5, 1.5, 0.0;  // S = [[1, 1.5], [1.5, 1]], det < 0
  expect_non_pd_rejected<2>(R2, "2x2 S with det < 0");
  Eigen::Matrix3d R3 = Eigen::Vector3d(1.0, 1.0, -2.0).asDiagonal();
  expect_non_pd_rejected<3>(R3, "3x3 S = diag(2, 2, -1)");
  // A positive definite 3x3 S goes through (same as the 2x2 path's answer on
  // the first two states when the third is uncorrelated).
  fe::Ekf<double, 4> a(Eigen::Vector4d(1, 2, 3, 4), Eigen::Matrix4d::Identity());
  fe::Ekf<double, 4> b = a;
  const auto ra = a.update(FirstStates<3>{}, Eigen::Vector3d(0, 0, 3), Eigen::Matrix3d::Identity(), kInf);
  const auto rb = b.update(FirstStates<2>{}, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity(), kInf);
  ASSERT_TRUE(ra.accepted());
  ASSERT_TRUE(rb.accepted());
  EXPECT_NEAR(ra.nis, rb.nis, 1e-12);
  EXPECT_LE((a.x().head<2>() - b.x().head<2>()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(ra.nis, 0.5 + 2.0, 1e-12);  // (1 + 4) / 2 from x, y; 0 from the third
}
