// SPDX-License-Identifier: MIT
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fsd/models.hpp"

namespace {

using fsd::kForce;
using fsd::kSteer;
using fsd::kVx;
using fsd::kVy;
using fsd::kYaw;
using fsd::kYawRate;
using fsd::VehicleParams;

constexpr int kN = fsd::kVehicleStateSize + fsd::kVehicleInputSize;
using Jet = ceres::Jet<double, kN>;
using Jac = Eigen::Matrix<double, fsd::kVehicleStateSize, kN>;

/// d f / d(x, u) by forward-mode automatic differentiation.
template <template <typename> class Model>
Jac jet_jacobian(const VehicleParams& p, const fsd::VehicleState<double>& x,
                 const fsd::VehicleInput<double>& u) {
  fsd::VehicleState<Jet> xj;
  fsd::VehicleInput<Jet> uj;
  for (int i = 0; i < 6; ++i) xj[i] = Jet(x[i], i);
  for (int i = 0; i < 2; ++i) uj[i] = Jet(u[i], 6 + i);
  Model<Jet> m;
  m.params = p;
  const auto f = m(xj, uj);
  Jac J;
  for (int r = 0; r < 6; ++r) J.row(r) = f[r].v.transpose();
  return J;
}

/// Same by central differences with a step scaled to each variable.
template <template <typename> class Model>
Jac central_difference_jacobian(const VehicleParams& p, const fsd::VehicleState<double>& x,
                                const fsd::VehicleInput<double>& u) {
  Model<double> m;
  m.params = p;
  Jac J;
  for (int k = 0; k < kN; ++k) {
    Eigen::Matrix<double, kN, 1> z;
    z << x, u;
    const double h = 1e-6 * std::max(1.0, std::abs(z[k]));
    Eigen::Matrix<double, kN, 1> zp = z, zm = z;
    zp[k] += h;
    zm[k] -= h;
    J.col(k) = (m(zp.head<6>(), zp.tail<2>()) - m(zm.head<6>(), zm.tail<2>())) / (2.0 * h);
  }
  return J;
}

template <template <typename> class Model>
void expect_jacobians_agree(double vx_min) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const VehicleParams p;
  for (int trial = 0; trial < 50; ++trial) {
    fsd::VehicleState<double> x;
    x << 10 * U(rng), 10 * U(rng), 3 * U(rng), vx_min + 8.0 * (1 + U(rng)), 0.5 * U(rng), 0.8 * U(rng);
    fsd::VehicleInput<double> u(0.35 * U(rng), 1500 * U(rng));
    const Jac a = jet_jacobian<Model>(p, x, u);
    const Jac n = central_difference_jacobian<Model>(p, x, u);
    const double rel = (a - n).norm() / std::max(1.0, n.norm());
    EXPECT_LE(rel, 1e-6) << "trial " << trial << "\nJet:\n" << a << "\nnumeric:\n" << n;
  }
}

TEST(VehicleModels, JetJacobiansMatchCentralDifferences) {
  expect_jacobians_agree<fsd::KinematicBicycle>(0.0);
  expect_jacobians_agree<fsd::DynamicBicycle>(1.0);
  // Blended: sample the kinematic, blend and dynamic regions (vx in [1.5, 17.5]).
  expect_jacobians_agree<fsd::BlendedModel>(1.5);
}

TEST(VehicleModels, RigidBodyJetJacobianMatchesCentralDifferences) {
  using J8 = ceres::Jet<double, 8>;
  fsd::RigidBodyState<double> x;
  x << 1, 2, 0.3, 12, -0.4, 0.5, 1.5, -2.0;
  fsd::RigidBodyState<J8> xj;
  for (int i = 0; i < 8; ++i) xj[i] = J8(x[i], i);
  const auto f = fsd::RigidBodyModel<J8>{}(xj);
  for (int k = 0; k < 8; ++k) {
    fsd::RigidBodyState<double> xp = x, xm = x;
    xp[k] += 1e-6;
    xm[k] -= 1e-6;
    const fsd::RigidBodyState<double> d = (fsd::RigidBodyModeld{}(xp) - fsd::RigidBodyModeld{}(xm)) / 2e-6;
    for (int r = 0; r < 8; ++r) EXPECT_NEAR(f[r].v[k], d[r], 1e-6);
  }
}

TEST(VehicleModels, LowSpeedSteadyCorneringRadiusIsWheelbaseOverTanSteer) {
  // Drive the kinematic model at 2 m/s with constant steering (force balancing
  // resistance) and fit a circle to the rear-axle path: R = L / tan(delta).
  VehicleParams p;
  const fsd::KinematicBicycled model{p};
  for (double delta : {0.05, 0.15, 0.3}) {
    const double L = p.wheelbase_m();
    fsd::VehicleState<double> x;
    x << 0, 0, 0, 2.0, 2.0 * p.lr_m * std::tan(delta) / L, 2.0 * std::tan(delta) / L;
    const fsd::VehicleInput<double> u(delta, fsd::resistance_force(p, 2.0));
    double rmin = 1e9, rmax = 0;
    // The circle centre of the rear axle lies at (-lr, R) in the start body frame.
    const double R = L / std::tan(delta);
    const Eigen::Vector2d centre(-p.lr_m, R);
    for (int i = 0; i < 4000; ++i) {
      x = fsd::rk4_step(model, x, u, 0.005);
      const Eigen::Vector2d rear(x[0] - p.lr_m * std::cos(x[kYaw]), x[1] - p.lr_m * std::sin(x[kYaw]));
      const double r = (rear - centre).norm();
      rmin = std::min(rmin, r);
      rmax = std::max(rmax, r);
    }
    EXPECT_NEAR(rmin, R, 1e-6 * R) << "delta " << delta;
    EXPECT_NEAR(rmax, R, 1e-6 * R) << "delta " << delta;
    EXPECT_NEAR(x[kVx], 2.0, 1e-9);
  }
}

TEST(VehicleModels, DynamicModelApproachesKinematicRadiusAtLowLateralAcceleration) {
  // Steady state of the dynamic model at 6 m/s and small steer: the yaw rate is
  // close to the kinematic one (understeer is small at ~0.3 m/s^2).
  VehicleParams p;
  p.downforce_area_m2 = 0;
  const fsd::DynamicBicycled model{p};
  const double delta = 0.01;
  fsd::VehicleState<double> x;
  x << 0, 0, 0, 6.0, 0, 0;
  for (int i = 0; i < 4000; ++i)
    x = fsd::rk4_step(model, x, fsd::VehicleInput<double>(delta, fsd::resistance_force(p, x[kVx])), 0.002);
  const double r_kin = x[kVx] * std::tan(delta) / p.wheelbase_m();
  EXPECT_NEAR(x[kYawRate], r_kin, 0.05 * r_kin);
}

TEST(VehicleModels, BlendWeightsAreExactAtTheThresholdsAndContinuous) {
  const fsd::BlendedModeld m;
  EXPECT_EQ(m.dynamic_weight(0.0), 0.0);
  EXPECT_EQ(m.dynamic_weight(3.0), 0.0);
  EXPECT_EQ(m.dynamic_weight(4.5), 0.5);
  EXPECT_EQ(m.dynamic_weight(6.0), 1.0);
  EXPECT_EQ(m.dynamic_weight(20.0), 1.0);
  // At the thresholds the blended derivative equals the pure model's.
  fsd::VehicleState<double> x;
  x << 1, 2, 0.3, 3.0, 0.1, 0.2;
  const fsd::VehicleInput<double> u(0.1, 300);
  const fsd::KinematicBicycled kin{m.params, m.kinematic_relaxation_s};
  EXPECT_EQ(m(x, u), kin(x, u));
  x[kVx] = 6.0;
  EXPECT_EQ(m(x, u), fsd::DynamicBicycled{m.params}(x, u));
  // Continuity: the derivative changes by O(dv) across the blend region.
  for (double v = 2.9; v < 6.1; v += 0.01) {
    fsd::VehicleState<double> a = x, b = x;
    a[kVx] = v;
    b[kVx] = v + 1e-7;
    EXPECT_LT((m(a, u) - m(b, u)).norm(), 1e-3) << "v " << v;
  }
  std::string why;
  EXPECT_FALSE((fsd::BlendOptions{6.0, 3.0}.valid(&why)));
  EXPECT_FALSE(why.empty());
}

TEST(VehicleModels, AtRestWithZeroInputNothingMoves) {
  const fsd::VehicleState<double> x = fsd::VehicleState<double>::Zero();
  const fsd::VehicleInput<double> u = fsd::VehicleInput<double>::Zero();
  const fsd::BlendedModeld m;
  EXPECT_EQ(m(x, u), fsd::VehicleState<double>::Zero());
  auto y = x;
  for (int i = 0; i < 1000; ++i) y = fsd::rk4_step(m, y, u, 0.01);
  EXPECT_EQ(y, x);
  EXPECT_EQ(fsd::KinematicBicycled{}(x, u), fsd::VehicleState<double>::Zero());
  fsd::RigidBodyState<double> r = fsd::RigidBodyState<double>::Zero();
  EXPECT_EQ(fsd::rk4_step(fsd::RigidBodyModeld{}, r, 0.1), r);
}

TEST(VehicleModels, FloatAndDoubleAgree) {
  fsd::VehicleState<double> x;
  x << 3, -1, 0.7, 11.0, 0.3, 0.4;
  const fsd::VehicleInput<double> u(0.12, 900);
  const fsd::BlendedModeld md;
  const fsd::BlendedModelf mf;
  auto xd = x;
  fsd::VehicleState<float> xf = x.cast<float>();
  for (int i = 0; i < 200; ++i) {  // 1 s at 200 Hz
    xd = fsd::rk4_step(md, xd, u, 0.005);
    xf = fsd::rk4_step(mf, xf, fsd::VehicleInput<float>(u.cast<float>()), 0.005f);
  }
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(xf[i], xd[i], 1e-3 * std::max(1.0, std::abs(xd[i]))) << i;
}

TEST(VehicleModels, Rk4IsFourthOrderAndEulerFirstOrder) {
  // Halving dt must shrink the global error ~16x for RK4 and ~2x for Euler.
  fsd::VehicleState<double> x0;
  x0 << 0, 0, 0, 10.0, 0.0, 0.0;
  const fsd::VehicleInput<double> u(0.1, 500);
  const fsd::DynamicBicycled m;
  auto run = [&](double dt, bool rk4) {
    auto x = x0;
    for (int i = 0; i < static_cast<int>(std::lround(1.0 / dt)); ++i)
      x = rk4 ? fsd::rk4_step(m, x, u, dt) : fsd::euler_step(m, x, u, dt);
    return x;
  };
  const auto truth = run(1e-4, true);
  const double e1 = (run(0.02, true) - truth).norm(), e2 = (run(0.01, true) - truth).norm();
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
  const double f1 = (run(0.002, false) - truth).norm(), f2 = (run(0.001, false) - truth).norm();
  EXPECT_GT(f1 / f2, 1.8);
  EXPECT_LT(f1 / f2, 2.2);
}

TEST(VehicleParams, DefaultsAreValidAndBadValuesAreNamed) {
  std::string why;
  EXPECT_TRUE(VehicleParams{}.valid(&why)) << why;
  EXPECT_NEAR(VehicleParams{}.max_steer_rate_radps(), 2 * 0.60 / 0.4, 1e-12);
  struct Case {
    void (*mutate)(VehicleParams&);
    const char* expect;
  };
  const Case cases[] = {
      {[](VehicleParams& p) { p.mass_kg = -1; }, "mass_kg"},
      {[](VehicleParams& p) { p.mass_kg = std::nan(""); }, "mass_kg"},
      {[](VehicleParams& p) { p.lf_m = 0; }, "lf_m"},
      {[](VehicleParams& p) { p.tire_front.E = 2; }, "tyre E"},
      {[](VehicleParams& p) { p.aero_balance_front = 1.5; }, "aero_balance_front"},
      {[](VehicleParams& p) { p.max_steer_rad = 2.0; }, "max_steer_rad"},
      {[](VehicleParams& p) { p.lock_to_lock_time_s = 0; }, "lock_to_lock_time_s"},
      {[](VehicleParams& p) { p.max_recuperation_force_N = -5; }, "force limits"},
  };
  for (const Case& c : cases) {
    VehicleParams p;
    c.mutate(p);
    why.clear();
    EXPECT_FALSE(p.valid(&why));
    EXPECT_NE(why.find(c.expect), std::string::npos) << why;
  }
}

}  // namespace
