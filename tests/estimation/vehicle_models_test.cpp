// SPDX-License-Identifier: MIT
// Analytic Jacobians of the vehicle EKF models against ceres::Jet autodiff and
// central differences; the discretised transition against numeric
// differentiation of the RK4 step; autodiff and analytic EKF updates agree; the
// structured RigidBodyStep and the selection-matrix update path equal the
// generic dense ones.
#include "fsd/estimation/vehicle_models.hpp"

#include <gtest/gtest.h>

#include <random>
#include <type_traits>

#include "fsd/estimation/autodiff.hpp"
#include "fsd/estimation/ekf.hpp"
#include "fsd/estimation/rigid_body_step.hpp"

namespace fe = fsd::estimation;
using State = fe::VehicleEkfState<double>;

namespace {

State random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State x;
  x << 10 * u(rng), 10 * u(rng), 3 * u(rng), 5 + 10 * u(rng), u(rng), u(rng), 5 * u(rng), 5 * u(rng);
  return x;
}

template <int M, typename F>
Eigen::Matrix<double, M, 8> numeric_jacobian(const F& f, const State& x) {
  Eigen::Matrix<double, M, 8> J;
  for (int i = 0; i < 8; ++i) {
    const double h = 1e-6 * (1.0 + std::abs(x[i]));
    State xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

template <typename Model>
void check_measurement(const Model& m) {
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const State x = random_state(rng);
    Eigen::Matrix<double, Model::kDim, 8> H, Ha;
    m.jacobian(x, H);
    fe::AutoDiffMeasurement<Model>{m}.jacobian(x, Ha);
    const auto Hn = numeric_jacobian<Model::kDim>([&](const State& s) { return m(s); }, x);
    EXPECT_LE((H - Ha).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((H - Hn).cwiseAbs().maxCoeff(), 1e-7);
  }
}

template <typename Model>
void check_process(const Model& m) {
  std::mt19937 rng(4);
  for (int k = 0; k < 20; ++k) {
    const State x = random_state(rng);
    Eigen::Matrix<double, 8, 8> A, Aa;
    m.jacobian(x, A);
    fe::AutoDiffProcess<Model>{m}.jacobian(x, Aa);
    const auto An = numeric_jacobian<8>([&](const State& s) { return State(m(s)); }, x);
    EXPECT_LE((A - Aa).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((A - An).cwiseAbs().maxCoeff(), 1e-6);
  }
}

}  // namespace

TEST(EstimationVehicleModels, MeasurementJacobians) {
  check_measurement(fe::GnssPositionModel{});
  check_measurement(fe::GnssHeadingModel{});
  check_measurement(fe::GnssVelocityModel{});
  check_measurement(fe::ImuAccelModel{});
  check_measurement(fe::ImuYawRateModel{});
  check_measurement(fe::GssVelocityModel{-0.6, 0.25});
}

TEST(EstimationVehicleModels, ProcessJacobians) {
  check_process(fe::RigidBodyProcess{});
  check_process(fe::KinematicFallbackProcess{0.2, 0.73, 1.53, 0.05});
}

TEST(EstimationVehicleModels, RigidBodyProcessIsTheModelsRigidBody) {
  std::mt19937 rng(5);
  const State x = random_state(rng);
  EXPECT_EQ(State(fe::RigidBodyProcess{}(x)), State(fsd::RigidBodyModeld{}(x)));
}

TEST(EstimationVehicleModels, GssLeverArm) {
  // Pure rotation r = 1 rad/s about the origin: a sensor 0.6 m behind the
  // origin and 0.25 m to the left moves with omega x p = (-0.25, -0.6).
  State x = State::Zero();
  x[fsd::kRbYawRate] = 1.0;
  const Eigen::Vector2d z = fe::GssVelocityModel{-0.6, 0.25}(x);
  EXPECT_NEAR(z[0], -0.25, 1e-15);
  EXPECT_NEAR(z[1], -0.6, 1e-15);
}

TEST(EstimationVehicleModels, HeadingResidualIsWrapped) {
  const auto y = fe::GnssHeadingModel{}.residual(Eigen::Matrix<double, 1, 1>(3.1), Eigen::Matrix<double, 1, 1>(-3.1));
  EXPECT_NEAR(y[0], 6.2 - 2 * M_PI, 1e-12);
}

TEST(EstimationVehicleModels, KinematicFallbackSteadyStateIsTheBicycle) {
  State x = State::Zero();
  x[fsd::kRbVx] = 10.0;
  const fe::KinematicFallbackProcess m{0.1, 0.73, 1.53, 0.05};
  for (int k = 0; k < 2000; ++k) x = fsd::rk4_step(m, x, 0.001);
  // vx itself drifts slowly (dvx/dt = r vy), so r and vy lag the kinematic
  // values by about tau x their rate of change (~1e-3).
  const double k = std::tan(0.1) / 1.53;
  EXPECT_NEAR(x[fsd::kRbYawRate], x[fsd::kRbVx] * k, 2e-3);
  EXPECT_NEAR(x[fsd::kRbVy], x[fsd::kRbVx] * 0.73 * k, 2e-3);
  EXPECT_GT(x[fsd::kRbYawRate], 0.6);
}

TEST(EstimationVehicleModels, DiscretizedTransitionMatchesNumericDerivativeOfStep) {
  std::mt19937 rng(6);
  const fe::Discretized<fe::RigidBodyProcess> f{};
  for (double dt : {0.001, 0.005, 0.01}) {
    const State x = random_state(rng);
    Eigen::Matrix<double, 8, 8> F, dummy;
    (void)f.step(x, dt, F);
    const auto Fn = numeric_jacobian<8>([&](const State& s) { return f.step(s, dt, dummy); }, x);
    // Midpoint (Magnus) transition: error O(dt^3).
    EXPECT_LE((F - Fn).cwiseAbs().maxCoeff(), 100.0 * dt * dt * dt + 1e-8) << dt;
  }
}

TEST(EstimationVehicleModels, DirectMeasurementsDeclareTheirSelection) {
  // Ekf::update trusts kFirstState instead of calling jacobian(): they must agree.
  const State x = State::Constant(0.3);
  auto check = [&](const auto& m) {
    using Model = std::decay_t<decltype(m)>;
    Eigen::Matrix<double, Model::kDim, 8> H, sel = Eigen::Matrix<double, Model::kDim, 8>::Zero();
    m.jacobian(x, H);
    for (int i = 0; i < Model::kDim; ++i) sel(i, Model::kFirstState + i) = 1.0;
    EXPECT_EQ(H, sel);
  };
  check(fe::GnssPositionModel{});
  check(fe::GnssHeadingModel{});
  check(fe::GnssVelocityModel{});
  check(fe::ImuAccelModel{});
  check(fe::ImuYawRateModel{});
}

namespace {
/// Hides kFirstState, so Ekf::update takes the dense path with jacobian().
template <typename Model>
struct DensePath {
  static constexpr int kDim = Model::kDim;
  Model m{};
  Eigen::Matrix<double, kDim, 1> operator()(const State& x) const { return m(x); }
  void jacobian(const State& x, Eigen::Matrix<double, kDim, 8>& H) const { m.jacobian(x, H); }
};

fe::VehicleEkfCovariance<double> random_spd(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, 8, 8> L;
  for (int i = 0; i < 64; ++i) L.data()[i] = u(rng);
  return L * L.transpose() + 0.1 * Eigen::Matrix<double, 8, 8>::Identity();
}
}  // namespace

TEST(EstimationVehicleModels, SelectionUpdateEqualsDenseUpdate) {
  std::mt19937 rng(9);
  for (int k = 0; k < 20; ++k) {
    const State x = random_state(rng);
    const auto P = random_spd(rng);
    auto compare = [&](const auto& sel, const auto& dense) {
      using Model = std::decay_t<decltype(sel)>;
      constexpr int M = Model::kDim;
      fe::Ekf<double, 8> a(x, P), b(x, P);
      const Eigen::Matrix<double, M, 1> z = sel(x) + Eigen::Matrix<double, M, 1>::Constant(0.2);
      Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Identity() * 0.05;
      R(0, M - 1) = R(M - 1, 0) = (M == 2) ? 0.01 : R(0, 0);
      const auto ra = a.update(sel, z, R, 1e9);
      const auto rb = b.update(dense, z, R, 1e9);
      ASSERT_EQ(ra.status, fe::UpdateStatus::accepted);
      ASSERT_EQ(rb.status, fe::UpdateStatus::accepted);
      EXPECT_NEAR(ra.nis, rb.nis, 1e-12 * (1 + rb.nis));
      EXPECT_LE((a.x() - b.x()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((a.P() - b.P()).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff());
      EXPECT_GT((a.P() - P).cwiseAbs().maxCoeff(), 1e-3);  // the update did change P
    };
    compare(fe::GnssPositionModel{}, DensePath<fe::GnssPositionModel>{});
    compare(fe::GnssVelocityModel{}, DensePath<fe::GnssVelocityModel>{});
    compare(fe::ImuAccelModel{}, DensePath<fe::ImuAccelModel>{});
    compare(fe::ImuYawRateModel{}, DensePath<fe::ImuYawRateModel>{});
  }
}

TEST(EstimationVehicleModels, RigidBodyStepEqualsGenericDiscretization) {
  // Same x(t + h), F and F P F' as Discretized<RigidBodyProcess> with dense
  // algebra, on both sides of the small-angle switch (|r h / 2| = 0.1) and
  // for large yaw rates.
  std::mt19937 rng(10);
  const fe::Discretized<fe::RigidBodyProcess> generic{};
  for (double dt : {0.001, 0.005, 0.01, 0.05, 0.2}) {
    for (double r : {0.0, -0.7, 1.9, 4.0, -12.0}) {
      State x = random_state(rng);
      x[fsd::kRbYawRate] = r;
      Eigen::Matrix<double, 8, 8> Fg, Fs;
      const State xg = generic.step(x, dt, Fg);
      const State xs = fe::RigidBodyStep{}.step(x, dt, Fs);
      EXPECT_LE((xg - xs).cwiseAbs().maxCoeff(), 1e-12 * (1 + xg.cwiseAbs().maxCoeff())) << dt << " " << r;
      EXPECT_LE((Fg - Fs).cwiseAbs().maxCoeff(), 1e-12 * (1 + Fg.cwiseAbs().maxCoeff())) << dt << " " << r;
      const auto P = random_spd(rng);
      Eigen::Matrix<double, 8, 8> FPFt;
      fe::RigidBodyStep::propagate_covariance(Fs, P, FPFt);
      const Eigen::Matrix<double, 8, 8> dense = Fs * P * Fs.transpose();
      EXPECT_LE((FPFt - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff()) << dt << " " << r;
    }
  }
}

TEST(EstimationVehicleModels, RigidBodyStepTransitionMatchesJetDerivativeOfStep) {
  // F against the exact derivative of the RK4 step by ceres::Jet (step() is a
  // template on the scalar): equal to O(h^3), the Magnus truncation.
  using Jet = ceres::Jet<double, 8>;
  std::mt19937 rng(11);
  for (double dt : {0.001, 0.005, 0.01}) {
    const State x = random_state(rng);
    Eigen::Matrix<double, 8, 8> F;
    (void)fe::RigidBodyStep{}.step(x, dt, F);
    Eigen::Matrix<Jet, 8, 1> xj;
    for (int i = 0; i < 8; ++i) xj[i] = Jet(x[i], i);
    Eigen::Matrix<Jet, 8, 8> Fj;
    const Eigen::Matrix<Jet, 8, 1> yj = fe::RigidBodyStep{}.step(xj, Jet(dt), Fj);
    Eigen::Matrix<double, 8, 8> J;
    for (int i = 0; i < 8; ++i) J.row(i) = yj[i].v.transpose();
    EXPECT_LE((F - J).cwiseAbs().maxCoeff(), 100.0 * dt * dt * dt) << dt;
    EXPECT_GT((F - Eigen::Matrix<double, 8, 8>::Identity()).cwiseAbs().maxCoeff(), 0.5 * dt);
  }
}

TEST(EstimationVehicleModels, AutodiffAndAnalyticEkfAgree) {
  std::mt19937 rng(8);
  State x0 = random_state(rng);
  fe::VehicleEkfCovariance<double> P0 = fe::VehicleEkfCovariance<double>::Identity() * 0.5;
  fe::Ekf<double, 8> a(x0, P0), b(x0, P0), c(x0, P0);
  const auto Q = fe::VehicleEkfCovariance<double>::Identity() * 1e-3;
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(a.predict(fe::Discretized<fe::RigidBodyProcess>{}, 0.01, Q));
    ASSERT_TRUE(b.predict(fe::Discretized<fe::AutoDiffProcess<fe::RigidBodyProcess>>{}, 0.01, Q));
    ASSERT_TRUE(c.predict(fe::RigidBodyStep{}, 0.01, Q));  // the structured path VehicleEkf uses
    const Eigen::Vector2d z(0.1 * k, -0.2);
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 0.01;
    const auto ra = a.update(fe::GssVelocityModel{-0.6, 0.1}, z, R, 1e9);
    const auto rb = b.update(fe::AutoDiffMeasurement<fe::GssVelocityModel>{{-0.6, 0.1}}, z, R, 1e9);
    const auto rc = c.update(fe::GssVelocityModel{-0.6, 0.1}, z, R, 1e9);
    ASSERT_EQ(ra.status, rb.status);
    ASSERT_EQ(ra.status, rc.status);
    EXPECT_NEAR(ra.nis, rb.nis, 1e-9);
    EXPECT_NEAR(ra.nis, rc.nis, 1e-9);
  }
  EXPECT_LE((a.x() - b.x()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((a.P() - b.P()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((a.x() - c.x()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((a.P() - c.P()).cwiseAbs().maxCoeff(), 1e-9);
}
