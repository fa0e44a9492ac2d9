// SPDX-License-Identifier: MIT
// IMU simulator: noise and bias statistics per channel, determinism, validation.
#include "fsd/sim/imu_sim.hpp"

#include <gtest/gtest.h>

#include "noise_stats.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace fsd::sim {
namespace {

using fsd::testing::Moments;
using fsd::testing::expect_noise;

TruthSample truth_at(double t) {
  TruthSample s;
  s.t_s = t;
  s.pose = Pose2d{3.0, 4.0, -1.0};
  s.velocity_mps = Eigen::Vector2d(8.0, 0.2);
  s.yaw_rate_radps = 0.9;
  s.accel_mps2 = Eigen::Vector2d(-2.0, 7.5);
  return s;
}

TEST(ImuSim, NoiseAndBiasMatchConfiguration) {
  ImuSimOptions o;
  o.accel_sigma_mps2 = 0.2;
  o.yaw_rate_sigma_radps = 0.004;
  o.accel_bias_mps2 = Eigen::Vector2d(0.05, -0.1);
  o.yaw_rate_bias_radps = 0.002;
  ImuSim imu = ImuSim::create(o, 21).value();
  Moments ax, ay, r;
  ImuReading out;
  for (int k = 0; k < 100000; ++k) {
    ASSERT_TRUE(imu.poll(truth_at(k / 200.0), out));
    ax.add(out.accel_mps2.x() + 2.0);
    ay.add(out.accel_mps2.y() - 7.5);
    r.add(out.yaw_rate_radps - 0.9);
  }
  expect_noise(ax, 0.05, 0.2, "accel x");
  expect_noise(ay, -0.1, 0.2, "accel y");
  expect_noise(r, 0.002, 0.004, "yaw rate");
}

TEST(ImuSim, DefaultsAreUnbiasedAt200Hz) {
  ImuSim imu = ImuSim::create({}, 22).value();
  EXPECT_EQ(imu.options().schedule.rate_hz, 200.0);
  Moments ax, r;
  ImuReading out;
  for (int k = 0; k < 100000; ++k) {
    ASSERT_TRUE(imu.poll(truth_at(k / 200.0), out));
    ax.add(out.accel_mps2.x() + 2.0);
    r.add(out.yaw_rate_radps - 0.9);
  }
  expect_noise(ax, 0.0, imu.options().accel_sigma_mps2, "accel x");
  expect_noise(r, 0.0, imu.options().yaw_rate_sigma_radps, "yaw rate");
}

TEST(ImuSim, ZeroNoiseIsTruthPlusBias) {
  ImuSimOptions o;
  o.accel_sigma_mps2 = o.yaw_rate_sigma_radps = 0.0;
  o.accel_bias_mps2 = Eigen::Vector2d(0.5, 0.25);
  o.yaw_rate_bias_radps = -0.125;
  ImuSim imu = ImuSim::create(o, 1).value();
  ImuReading out;
  ASSERT_TRUE(imu.poll(truth_at(0.0), out));
  EXPECT_EQ(out.accel_mps2, Eigen::Vector2d(-1.5, 7.75));
  EXPECT_EQ(out.yaw_rate_radps, 0.9 - 0.125);
}

TEST(ImuSim, SameSeedSameOutputDifferentSeedDifferent) {
  auto sequence = [](std::uint64_t seed) {
    ImuSim imu = ImuSim::create({}, seed).value();
    ImuReading r;
    std::vector<double> v;
    for (int n = 0; n < 1000; ++n)
      if (imu.poll(truth_at(n * 0.001), r)) v.insert(v.end(), {r.t_s, r.accel_mps2.x(), r.accel_mps2.y(), r.yaw_rate_radps});
    return v;
  };
  EXPECT_EQ(sequence(8), sequence(8));
  EXPECT_NE(sequence(8), sequence(9));
}

TEST(ImuSim, InvalidOptionsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  ImuSimOptions o;
  o.accel_sigma_mps2 = -1.0;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("accel_sigma_mps2", 0), 0u) << why;
  o = {};
  o.yaw_rate_sigma_radps = nan;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("yaw_rate_sigma_radps", 0), 0u) << why;
  o = {};
  o.accel_bias_mps2.y() = nan;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("accel_bias_mps2", 0), 0u) << why;
  o = {};
  o.yaw_rate_bias_radps = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("yaw_rate_bias_radps", 0), 0u) << why;
  o = {};
  o.schedule.rate_hz = nan;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("schedule.rate_hz", 0), 0u) << why;
  EXPECT_TRUE(ImuSimOptions{}.valid(&why));
}

}  // namespace
}  // namespace fsd::sim
