// SPDX-License-Identifier: MIT
// GNSS simulator: noise statistics per channel (RTK and degraded), degraded
// intervals, outages, determinism, option validation.
#include "fsd/sim/gnss_sim.hpp"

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
  s.pose = Pose2d{100.0, -20.0, 2.5};
  s.velocity_mps = Eigen::Vector2d(12.0, -0.8);
  s.yaw_rate_radps = 0.7;
  return s;
}

constexpr int kSamples = 100000;

TEST(GnssSim, RtkNoiseMatchesConfiguredSigmas) {
  GnssSimOptions o;
  o.position_sigma_m = 0.02;
  o.yaw_sigma_rad = deg_to_rad(0.2);
  o.velocity_sigma_mps = 0.05;
  GnssSim gnss = GnssSim::create(o, 11).value();
  const TruthSample t0 = truth_at(0.0);
  const double c = std::cos(t0.pose.yaw), s = std::sin(t0.pose.yaw);
  const Eigen::Vector2d v_enu(c * 12.0 + s * 0.8, s * 12.0 - c * 0.8);  // R(yaw) v_body, by hand
  Moments px, py, yaw, vx, vy;
  GnssReading r;
  for (int k = 0; k < kSamples; ++k) {
    ASSERT_TRUE(gnss.poll(truth_at(k / 20.0), r));
    EXPECT_EQ(r.fix, GnssFix::rtk);
    px.add(r.position_m.x() - 100.0);
    py.add(r.position_m.y() + 20.0);
    yaw.add(angle_diff(r.yaw_rad, 2.5));
    ASSERT_GE(r.yaw_rad, -std::numbers::pi);
    ASSERT_LT(r.yaw_rad, std::numbers::pi);
    vx.add(r.velocity_enu_mps.x() - v_enu.x());
    vy.add(r.velocity_enu_mps.y() - v_enu.y());
  }
  expect_noise(px, 0.0, 0.02, "position x");
  expect_noise(py, 0.0, 0.02, "position y");
  expect_noise(yaw, 0.0, deg_to_rad(0.2), "yaw");
  expect_noise(vx, 0.0, 0.05, "velocity east");
  expect_noise(vy, 0.0, 0.05, "velocity north");
  EXPECT_EQ(r.position_sigma_m, 0.02);
  EXPECT_EQ(r.yaw_sigma_rad, deg_to_rad(0.2));
  EXPECT_EQ(r.velocity_sigma_mps, 0.05);
}

TEST(GnssSim, HeadingNoiseWrapsAroundPi) {
  GnssSimOptions o;
  o.yaw_sigma_rad = 0.05;
  GnssSim gnss = GnssSim::create(o, 2).value();
  Moments yaw;
  GnssReading r;
  for (int k = 0; k < kSamples; ++k) {
    TruthSample t = truth_at(k / 20.0);
    t.pose.yaw = std::numbers::pi - 0.01;  // noise crosses the wrap
    ASSERT_TRUE(gnss.poll(t, r));
    ASSERT_GE(r.yaw_rad, -std::numbers::pi);
    ASSERT_LT(r.yaw_rad, std::numbers::pi);
    yaw.add(angle_diff(r.yaw_rad, t.pose.yaw));
  }
  expect_noise(yaw, 0.0, 0.05, "wrapped yaw");
}

TEST(GnssSim, DegradedIntervalsUseDegradedSigmas) {
  GnssSimOptions o;
  o.degraded = {{100.0, 1e9}};  // everything after t = 100 s
  o.degraded_position_sigma_m = 0.7;
  o.degraded_yaw_sigma_rad = 0.02;
  o.degraded_velocity_sigma_mps = 0.15;
  GnssSim gnss = GnssSim::create(o, 3).value();
  Moments px, py, yaw, vx, vy;
  GnssReading r;
  int rtk = 0;
  for (int k = 0; k < kSamples + 2000; ++k) {
    const TruthSample t = truth_at(k / 20.0);
    ASSERT_TRUE(gnss.poll(t, r));
    if (r.t_s < 100.0) {
      EXPECT_EQ(r.fix, GnssFix::rtk);
      ++rtk;
      continue;
    }
    EXPECT_EQ(r.fix, GnssFix::degraded);
    EXPECT_EQ(r.position_sigma_m, 0.7);
    px.add(r.position_m.x() - t.pose.x);
    py.add(r.position_m.y() - t.pose.y);
    yaw.add(angle_diff(r.yaw_rad, t.pose.yaw));
    const double c = std::cos(t.pose.yaw), s = std::sin(t.pose.yaw);
    vx.add(r.velocity_enu_mps.x() - (c * 12.0 + s * 0.8));
    vy.add(r.velocity_enu_mps.y() - (s * 12.0 - c * 0.8));
  }
  EXPECT_EQ(rtk, 2000);
  expect_noise(px, 0.0, 0.7, "degraded position x");
  expect_noise(py, 0.0, 0.7, "degraded position y");
  expect_noise(yaw, 0.0, 0.02, "degraded yaw");
  expect_noise(vx, 0.0, 0.15, "degraded velocity east");
  expect_noise(vy, 0.0, 0.15, "degraded velocity north");
}

TEST(GnssSim, OutageAndDegradedScheduleTogether) {
  GnssSimOptions o;
  o.schedule.outages = {{1.0, 2.0}};
  o.degraded = {{1.5, 3.0}};
  GnssSim gnss = GnssSim::create(o, 4).value();
  GnssReading r;
  std::vector<double> rtk, degraded;
  for (int n = 0; n < 4000; ++n)  // 1 kHz over 4 s
    if (gnss.poll(truth_at(n * 0.001), r)) (r.fix == GnssFix::rtk ? rtk : degraded).push_back(r.t_s);
  EXPECT_EQ(rtk.size(), 20u + 20u);      // [0, 1) and [3, 4)
  EXPECT_EQ(degraded.size(), 20u);       // [2, 3): [1.5, 2) is inside the outage
  EXPECT_EQ(degraded.front(), 2.0);
  EXPECT_EQ(degraded.back(), 59 / 20.0);
}

TEST(GnssSim, SameSeedSameOutputDifferentSeedDifferent) {
  auto sequence = [](std::uint64_t seed) {
    GnssSim g = GnssSim::create({}, seed).value();
    GnssReading r;
    std::vector<double> v;
    for (int k = 0; k < 200; ++k)
      if (g.poll(truth_at(k / 20.0), r))
        for (double x : {r.position_m.x(), r.position_m.y(), r.yaw_rad, r.velocity_enu_mps.x()}) v.push_back(x);
    return v;
  };
  EXPECT_EQ(sequence(5), sequence(5));
  EXPECT_NE(sequence(5), sequence(6));
}

TEST(GnssSim, ZeroSigmaReproducesTruth) {
  GnssSimOptions o;
  o.position_sigma_m = o.yaw_sigma_rad = o.velocity_sigma_mps = 0.0;
  GnssSim g = GnssSim::create(o, 1).value();
  GnssReading r;
  TruthSample t = truth_at(0.0);
  t.pose.yaw = 0.0;
  ASSERT_TRUE(g.poll(t, r));
  EXPECT_EQ(r.position_m, Eigen::Vector2d(100.0, -20.0));
  EXPECT_EQ(r.yaw_rad, 0.0);
  EXPECT_EQ(r.velocity_enu_mps, Eigen::Vector2d(12.0, -0.8));
}

TEST(GnssSim, InvalidOptionsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*mutate)(GnssSimOptions&);
    const char* field;
  };
  const Case cases[] = {
      {[](GnssSimOptions& o) { o.schedule.rate_hz = 0.0; }, "schedule.rate_hz"},
      {[](GnssSimOptions& o) { o.schedule.latency_s = -1.0; }, "schedule.latency_s"},
      {[](GnssSimOptions& o) { o.schedule.outages = {{2.0, 1.0}}; }, "schedule.outages[0]"},
      {[](GnssSimOptions& o) { o.position_sigma_m = -0.1; }, "position_sigma_m"},
      {[](GnssSimOptions& o) { o.yaw_sigma_rad = std::numeric_limits<double>::infinity(); }, "yaw_sigma_rad"},
      {[](GnssSimOptions& o) { o.velocity_sigma_mps = -1.0; }, "velocity_sigma_mps"},
      {[](GnssSimOptions& o) { o.degraded_position_sigma_m = -1.0; }, "degraded_position_sigma_m"},
      {[](GnssSimOptions& o) { o.degraded_yaw_sigma_rad = -1.0; }, "degraded_yaw_sigma_rad"},
      {[](GnssSimOptions& o) { o.degraded_velocity_sigma_mps = -1.0; }, "degraded_velocity_sigma_mps"},
      {[](GnssSimOptions& o) { o.degraded = {{0.0, 1.0}, {5.0, 5.0}}; }, "degraded[1]"},
  };
  for (const Case& c : cases) {
    GnssSimOptions o;
    c.mutate(o);
    std::string why;
    EXPECT_FALSE(o.valid(&why)) << c.field;
    EXPECT_EQ(why.rfind(c.field, 0), 0u) << "expected '" << c.field << "' in: " << why;
    auto created = GnssSim::create(o, 1);
    ASSERT_FALSE(created.has_value());
    EXPECT_NE(created.error().message().find(c.field), std::string::npos);
  }
  GnssSimOptions o;
  o.position_sigma_m = nan;
  EXPECT_FALSE(o.valid());
  EXPECT_TRUE(GnssSimOptions{}.valid());
}

}  // namespace
}  // namespace fsd::sim
