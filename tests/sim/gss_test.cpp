// SPDX-License-Identifier: MIT
// Ground-speed sensor simulator: lever arm vs closed form, noise statistics,
// wet-track outages, determinism, validation.
#include "fsd/sim/gss_sim.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "noise_stats.hpp"

#include <algorithm>

#include <cmath>
#include <limits>
#include <vector>

namespace fsd::sim {
namespace {

using fsd::testing::Moments;
using fsd::testing::expect_noise;

TruthSample truth(double t, double vx, double vy, double r) {
  TruthSample s;
  s.t_s = t;
  s.pose = Pose2d{0.0, 0.0, 0.7};
  s.velocity_mps = Eigen::Vector2d(vx, vy);
  s.yaw_rate_radps = r;
  return s;
}

TEST(GssSim, LeverArmMatchesRigidBodyKinematics) {
  GssSimOptions o;
  o.velocity_sigma_mps = 0.0;
  o.lever_arm_m = Eigen::Vector2d(-0.6, 0.25);
  GssSim gss = GssSim::create(o, 1).value();
  GssReading out;
  int k = 0;
  for (double vx : {0.0, 5.0, 20.0})
    for (double vy : {-1.0, 0.0, 0.7})
      for (double r : {-1.2, 0.0, 0.8}) {
        ASSERT_TRUE(gss.poll(truth(k++ / 100.0, vx, vy, r), out));
        // Independent closed form: omega = (0, 0, r), v_p = v + omega x p in 3D.
        const Eigen::Vector3d omega(0.0, 0.0, r), p(-0.6, 0.25, 0.0);
        const Eigen::Vector3d v = Eigen::Vector3d(vx, vy, 0.0) + omega.cross(p);
        EXPECT_NEAR(out.velocity_mps.x(), v.x(), 1e-12);
        EXPECT_NEAR(out.velocity_mps.y(), v.y(), 1e-12);
      }
  // Pure rotation about the CG: the point behind the CG moves to the right.
  EXPECT_EQ(gss_velocity(Eigen::Vector2d::Zero(), 1.0, Eigen::Vector2d(-1.0, 0.0)), Eigen::Vector2d(0.0, -1.0));
}

TEST(GssSim, NoiseMatchesConfiguredSigma) {
  GssSimOptions o;
  o.velocity_sigma_mps = 0.03;
  GssSim gss = GssSim::create(o, 31).value();
  Moments vx, vy;
  GssReading out;
  const Eigen::Vector2d expected = gss_velocity(Eigen::Vector2d(15.0, 0.4), 0.6, o.lever_arm_m);
  for (int k = 0; k < 100000; ++k) {
    ASSERT_TRUE(gss.poll(truth(k / 100.0, 15.0, 0.4, 0.6), out));
    vx.add(out.velocity_mps.x() - expected.x());
    vy.add(out.velocity_mps.y() - expected.y());
  }
  expect_noise(vx, 0.0, 0.03, "gss vx");
  expect_noise(vy, 0.0, 0.03, "gss vy");
}

TEST(GssSim, WetTrackOutage) {
  GssSimOptions o;
  o.schedule.outages = {{5.0, 12.0}};
  GssSim gss = GssSim::create(o, 2).value();
  GssReading out;
  std::vector<double> stamps;
  for (int n = 0; n < 20000; ++n)  // 1 kHz, 20 s
    if (gss.poll(truth(n * 0.001, 10.0, 0.0, 0.0), out)) stamps.push_back(out.t_s);
  EXPECT_EQ(stamps.size(), 2000u - 700u);
  for (double t : stamps) EXPECT_FALSE(t >= 5.0 && t < 12.0) << t;
  const auto resumed = std::lower_bound(stamps.begin(), stamps.end(), 5.0);
  ASSERT_NE(resumed, stamps.end());
  EXPECT_EQ(*resumed, 12.0);
  EXPECT_EQ(*(resumed - 1), 499 / 100.0);
}

TEST(GssSim, SameSeedSameOutputDifferentSeedDifferent) {
  auto sequence = [](std::uint64_t seed) {
    GssSim gss = GssSim::create({}, seed).value();
    GssReading r;
    std::vector<double> v;
    for (int k = 0; k < 500; ++k)
      if (gss.poll(truth(k / 100.0, 10.0, 0.1, 0.2), r)) v.insert(v.end(), {r.velocity_mps.x(), r.velocity_mps.y()});
    return v;
  };
  EXPECT_EQ(sequence(1), sequence(1));
  EXPECT_NE(sequence(1), sequence(2));
}

TEST(GssSim, InvalidOptionsNameTheField) {
  std::string why;
  GssSimOptions o;
  o.lever_arm_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("lever_arm_m", 0), 0u) << why;
  o = {};
  o.velocity_sigma_mps = -0.01;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("velocity_sigma_mps", 0), 0u) << why;
  o = {};
  o.schedule.outages = {{std::numeric_limits<double>::quiet_NaN(), 1.0}};
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why.rfind("schedule.outages[0]", 0), 0u) << why;
  const auto refused = GssSim::create(o, 1);  // no sensor, instead of one that never fires
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("GssSimOptions: schedule.outages[0]"), std::string::npos)
      << refused.error().message();
  EXPECT_TRUE(GssSimOptions{}.valid(&why));
}

}  // namespace
}  // namespace fsd::sim
