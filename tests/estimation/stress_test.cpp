// SPDX-License-Identifier: MIT
// Long random runs: covariance stays symmetric PSD over 1e6 valid cycles, and
// 1e5 fuzzed samples (NaN, Inf, huge, out-of-order, unknown ids) never give a
// non-finite state. (Compiled with -O2, see CMakeLists.txt.)
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "fsd/estimation.hpp"

namespace fe = fsd::estimation;

namespace {

bool symmetric_psd(const fe::VehicleEkf& ekf, double* asym = nullptr) {
  const auto& P = ekf.filter().P();
  const double norm = P.cwiseAbs().maxCoeff();
  const double a = (P - P.transpose()).cwiseAbs().maxCoeff();
  if (asym) *asym = std::max(*asym, a / norm);
  const Eigen::SelfAdjointEigenSolver<fe::VehicleEkfCovariance<double>> es(P, Eigen::EigenvaluesOnly);
  return a <= 1e-9 * norm && es.eigenvalues().minCoeff() >= -1e-9 * norm;
}

}  // namespace

TEST(EstimationStress, MillionRandomValidCyclesKeepPSymmetricPsd) {
  fe::VehicleEkfOptions o;
  o.history_capacity = 64;
  fe::VehicleEkf ekf(o);
  ASSERT_TRUE(ekf.initialize({0, 0, 0}, 0.0, 5.0).ok());
  std::mt19937_64 rng(1234);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double t = 0.0, asym = 0.0;
  int accepted = 0;
  const int n = 1000000;
  for (int k = 0; k < n; ++k) {
    t += 0.001 + 0.004 * u(rng);
    const auto e = ekf.estimate();
    // Plausible samples around the estimate with random noise levels; about a
    // tenth are far off (gate) and every sensor type appears.
    const double spread = u(rng) < 0.1 ? 30.0 : 1.0;
    const double sd = std::pow(10.0, -3.0 + 3.0 * u(rng));
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sd * sd;
    const Eigen::Vector2d n2(g(rng) * sd * spread, g(rng) * sd * spread);
    fe::UpdateResult<double> r;
    switch (k % 10) {
      case 0: r = ekf.process(fe::GnssPositionSample{t, e.x.head<2>() + n2, R}); break;
      case 1: r = ekf.process(fe::GnssHeadingSample{t, fsd::wrap_angle(e.yaw_rad() + n2[0]), sd * sd}); break;
      case 2: r = ekf.process(fe::GnssVelocitySample{t, e.x.segment<2>(3) + n2, R}); break;
      case 3:
      case 6: r = ekf.process(fe::GssSample{t, Eigen::Vector2d(e.vx_mps(), e.vy_mps() - 0.6 * e.yaw_rate_radps()) + n2, R}); break;
      case 4:
      case 7: r = ekf.process(fe::ImuAccelSample{t, Eigen::Vector2d(g(rng), g(rng)) * 3.0, R}); break;
      case 8: r = ekf.process(fe::SteeringSample{t, 0.3 * (u(rng) - 0.5)}); break;
      default: r = ekf.process(fe::ImuYawRateSample{t, 0.5 * g(rng), sd * sd}); break;
    }
    accepted += r.accepted();
    if (k % 997 == 0) {
      ASSERT_TRUE(symmetric_psd(ekf, &asym)) << "cycle " << k;
    }
    ASSERT_TRUE(ekf.filter().x().allFinite()) << "cycle " << k;
  }
  EXPECT_TRUE(symmetric_psd(ekf, &asym));
  EXPECT_GT(accepted, n / 2);
  std::printf("max |P - P'| / |P| = %.3g over %d cycles, %d accepted\n", asym, n, accepted);
}

TEST(EstimationStress, FuzzedSamplesNeverGiveNonFiniteState) {
  fe::VehicleEkfOptions o;
  o.history_capacity = 64;
  fe::VehicleEkf ekf(o);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(), 1e300, -1e300, 0.0, -1.0, 1e-300};
  auto value = [&]() {
    const double p = u(rng);
    if (p < 0.1) return special[static_cast<std::size_t>(u(rng) * 8) % 8];
    if (p < 0.5) return 100.0 * (u(rng) - 0.5);
    return u(rng) - 0.5;
  };
  double t = 0.0;
  int counts[7] = {};
  for (int k = 0; k < 100000; ++k) {
    const double p = u(rng);
    double ts = t;
    if (p < 0.05) ts = value();                      // garbage timestamp
    else if (p < 0.15) ts = t - u(rng);              // late (inside or beyond the horizon)
    else t = ts = t + 0.01 * u(rng);
    fe::RawSample raw;
    raw.sensor = static_cast<fe::SensorId>(static_cast<int>(u(rng) * 8));  // 7 = unknown id
    raw.t_s = ts;
    raw.value = {value(), value()};
    const double var = u(rng) < 0.9 ? std::pow(10.0, -4.0 + 4.0 * u(rng)) : value();
    raw.cov = {var, u(rng) < 0.95 ? 0.0 : value(), 0.0, var};
    if (u(rng) < 0.02) (void)ekf.initialize({value(), value(), value()}, ts, value());
    const auto r = ekf.process(raw);
    ++counts[static_cast<int>(r.status)];
    ASSERT_TRUE(ekf.filter().x().allFinite()) << "sample " << k;
    ASSERT_TRUE(ekf.filter().P().allFinite()) << "sample " << k;
  }
  EXPECT_GT(counts[static_cast<int>(fe::UpdateStatus::accepted)], 1000);
  EXPECT_GT(counts[static_cast<int>(fe::UpdateStatus::rejected_invalid)], 1000);
  EXPECT_GT(counts[static_cast<int>(fe::UpdateStatus::rejected_stale)], 100);
}
