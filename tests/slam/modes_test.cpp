// SPDX-License-Identifier: MIT
// The prior-map modes (acceleration lane with unknown width, skidpad circles)
// and localisation mode with a kidnapped car.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fsd/slam.hpp"
#include "synthetic_world.hpp"

namespace {
using namespace fsd::slam;
using slam_test::make_filter;

TEST(AccelerationPrior, WidthAndStartPoseSettleWithinTwoSeconds) {
  for (double width : {3.0, 3.5, 4.0, 4.5, 5.0}) {
    std::vector<Eigen::Vector2d> cones;
    std::vector<fsd::ConeColor> colors;
    for (double x = 0.0; x <= 150.0; x += 5.0) {
      cones.emplace_back(x, 0.5 * width);
      colors.push_back(fsd::ConeColor::blue);
      cones.emplace_back(x, -0.5 * width);
      colors.push_back(fsd::ConeColor::yellow);
    }
    FastSlamOptions o = options_for(SlamDiscipline::acceleration);
    o.particles = 1000;
    FastSlam f = make_filter(o);
    // The car stands 0.3 m behind the start line, not exactly centred or aligned.
    const fsd::Pose2d truth0{-0.3, 0.25, 0.03};
    ASSERT_TRUE(f.start_acceleration({-0.3, 0.0, 0.0}, 0.3, 0.05).ok());
    SlamRandom rng(static_cast<std::uint64_t>(width * 10));
    fsd::Pose2d t = truth0;
    double v = 0.0;
    const double dt = 0.05;
    for (int k = 0; k < 40; ++k) {  // 2 s at 20 Hz, accelerating at 5 m/s^2
      v += 5.0 * dt;
      t.x += std::cos(t.yaw) * v * dt;
      t.y += std::sin(t.yaw) * v * dt;
      (void)f.predict(dt, v, 0.0, 0.0);
      const auto z = slam_test::strip(slam_test::observe(cones, colors, t, rng));
      (void)f.update(z);
    }
    const auto e = f.mean_pose();
    std::printf("  width %.1f m: estimated %.3f m, lateral error %.3f m, yaw error %.4f rad\n", width, f.lane_width_m(),
                e.pose.y - t.y, e.pose.yaw - t.yaw);
    EXPECT_NEAR(f.lane_width_m(), width, 0.1);
    EXPECT_NEAR(e.pose.y, t.y, 0.1);
    EXPECT_NEAR(e.pose.yaw, t.yaw, 0.02);
  }
}

TEST(SkidpadPrior, PoseIsAccurateFromTheStart) {
  // Cones on the handbook circles (an arbitrary phase: the prior has none).
  const SkidpadGeometry g;
  std::vector<Eigen::Vector2d> cones;
  std::vector<fsd::ConeColor> colors;
  for (double cy : {-0.5 * g.centre_distance_m, 0.5 * g.centre_distance_m})
    for (double r : {0.5 * g.inner_diameter_m, 0.5 * g.outer_diameter_m}) {
      const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * r / 3.0));
      for (int i = 0; i < n; ++i) {
        const double a = 0.3 + 2 * std::numbers::pi * i / n;
        const Eigen::Vector2d p(r * std::cos(a), cy + r * std::sin(a));
        if (r > 0.5 * g.inner_diameter_m && std::abs(p.y()) < 0.5 * g.lane_width_m + 0.15) continue;
        cones.push_back(p);
        colors.push_back(fsd::ConeColor::blue);
      }
    }
  FastSlamOptions o = options_for(SlamDiscipline::skidpad);
  o.particles = 200;
  FastSlam f = make_filter(o);
  // Drive the right circle (radius d/2 around (0, -d/2), clockwise) from the crossing.
  const double R = 0.5 * g.centre_distance_m, v = 6.0, dt = 0.05;
  ASSERT_TRUE(f.start_skidpad({0.0, 0.0, 0.0}, 0.05, 0.01, g).ok());
  SlamRandom rng(4);
  double worst = 0;
  for (int k = 1; k <= 200; ++k) {
    const double a = std::numbers::pi / 2 - v * dt * k / R;
    const fsd::Pose2d t{R * std::cos(a), -R + R * std::sin(a), a - std::numbers::pi / 2};
    (void)f.predict(dt, v * (1 + rng.normal(0.01)), 0.0, -v / R + rng.normal(0.005));
    (void)f.update(slam_test::strip(slam_test::observe(cones, colors, t, rng)));
    const auto e = f.mean_pose().pose;
    worst = std::max(worst, std::hypot(e.x - t.x, e.y - t.y));
  }
  std::printf("  skidpad: worst pose error over 10 s %.3f m\n", worst);
  EXPECT_LE(worst, 0.15);
}

struct KidnapOutcome {
  int detect_after = -1;   // updates after the jump until the alarm
  int recover_after = -1;  // updates after the jump until error < 0.10 m (and stays)
  double median_error = 0;
};

KidnapOutcome kidnap_run(std::uint64_t seed) {
  const auto w = slam_test::World::loop();
  FastSlamOptions o;
  o.particles = 300;
  o.seed = seed;
  FastSlam f = make_filter(o);
  EXPECT_TRUE(f.reset(w.pose_at(0)).ok());
  EXPECT_TRUE(f.seed_map(w.as_cones(), 0.03).ok());
  f.freeze_map();
  SlamRandom rng(seed + 100);
  const double v = 8.3, dt = 0.05;  // 30 km/h
  fsd::Pose2d prev = w.pose_at(0);
  KidnapOutcome out;
  std::vector<double> errors;
  const int jump_at = 100;
  int good_since = -1;
  for (int k = 1; k <= jump_at + 60; ++k) {
    const fsd::Pose2d t = w.pose_at(v * dt * k);
    const double r = fsd::angle_diff(t.yaw, prev.yaw) / dt;
    prev = t;
    (void)f.predict(dt, v * (1 + rng.normal(0.01)), rng.normal(0.02), r + rng.normal(0.005));
    // The kidnap: every particle jumps 5 m and 90 deg (the odometry does not see the truth move).
    if (k == jump_at) (void)f.predict(1.0, 5.0, 0.0, std::numbers::pi / 2);
    const auto res = f.update(slam_test::strip(slam_test::observe(w.cones, w.colors, t, rng)));
    const auto e = f.mean_pose().pose;
    const double err = std::hypot(e.x - t.x, e.y - t.y);
    if (k < jump_at) errors.push_back(err);
    if (k >= jump_at) {
      if (res.kidnap_alarm && out.detect_after < 0) out.detect_after = k - jump_at + 1;
      if (err < 0.10) {
        if (good_since < 0) good_since = k;
      } else {
        good_since = -1;
      }
    }
  }
  if (good_since >= 0) out.recover_after = good_since - jump_at + 1;
  std::sort(errors.begin(), errors.end());
  out.median_error = errors[errors.size() / 2];
  return out;
}

TEST(Localisation, KidnapIsDetectedAndRecovered) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const KidnapOutcome k = kidnap_run(seed);
    std::printf("  kidnap seed %llu: alarm after %d updates, recovered (< 0.10 m) after %d updates; median "
                "error before %.3f m\n",
                static_cast<unsigned long long>(seed), k.detect_after, k.recover_after, k.median_error);
    EXPECT_GE(k.detect_after, 1) << seed;
    EXPECT_LE(k.detect_after, 5) << seed;
    EXPECT_GE(k.recover_after, 1) << seed;
    EXPECT_LE(k.recover_after, 50) << seed;
    EXPECT_LE(k.median_error, 0.10) << seed;
  }
}

}  // namespace
