// SPDX-License-Identifier: MIT
// The mapping lap's tracker against the pure-pursuit law and the speed rules by hand.
#include "fsd/control/mapping_lap_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/models/resistance.hpp"

namespace fsd::control {
namespace {

std::vector<Eigen::Vector2d> straight(double length_m, double spacing_m = 2.0) {
  std::vector<Eigen::Vector2d> p;
  for (double x = 0.0; x <= length_m + 1e-9; x += spacing_m) p.emplace_back(x, 0.0);
  return p;
}

TEST(MappingLapTracker, FollowsAStraightAtTheLapsSpeedLimit) {
  const VehicleParams car;
  MappingLapOptions o;
  auto t = MappingLapTracker::create(car, o, 128);
  ASSERT_TRUE(t);
  t->set_path(straight(100.0));
  // On the path, heading along it: no steering; far from the path's end the lap's limit.
  const auto c = t->command(Pose2d{car.lr_m, 0.0, 0.0}, 10.0, 1e9);
  EXPECT_NEAR(c.steer_rad, 0.0, 1e-12);
  const double want = car.mass_kg * o.speed_gain_per_s * (o.max_speed_mps - 10.0) + resistance_force(car, 10.0);
  EXPECT_DOUBLE_EQ(c.force_N, std::clamp(want, -car.max_brake_force_N, car.max_drive_force_N));
  // Left of the path: steers right, by the pure-pursuit law on the rear axle.
  const auto l = t->command(Pose2d{car.lr_m, 1.0, 0.0}, 0.0, 1e9);
  const double look = o.lookahead_min_m;  // at 0 m/s
  const Eigen::Vector2d target(std::sqrt(look * look - 1.0), 0.0);  // where the path leaves the circle
  const double alpha = std::atan2(-1.0, target.x());
  EXPECT_NEAR(l.steer_rad, std::atan(2.0 * car.wheelbase_m() * std::sin(alpha) / look), 1e-9);
  EXPECT_LT(l.steer_rad, 0.0);
}

TEST(MappingLapTracker, StopsWithinThePathAndHonoursTheCallersLimit) {
  const VehicleParams car;
  MappingLapOptions o;
  auto t = MappingLapTracker::create(car, o, 128);
  ASSERT_TRUE(t);
  t->set_path(straight(10.0));  // 10 m of path: v_stop = sqrt(2 * 12 * 9) = 14.7 m/s
  const double v_stop = std::sqrt(2.0 * o.path_decel_mps2 * (10.0 - o.stop_margin_m));
  auto force_for = [&](double target, double v) {
    return std::clamp(car.mass_kg * o.speed_gain_per_s * (target - v) + resistance_force(car, v),
                      -car.max_brake_force_N, car.max_drive_force_N);
  };
  EXPECT_DOUBLE_EQ(t->command(Pose2d{car.lr_m, 0.0, 0.0}, 14.0, 1e9).force_N, force_for(v_stop, 14.0));
  EXPECT_DOUBLE_EQ(t->command(Pose2d{car.lr_m, 0.0, 0.0}, 4.0, 5.0).force_N, force_for(5.0, 4.0));
  // No path yet: creep straight ahead.
  auto empty = MappingLapTracker::create(car, o, 16);
  const auto c = empty->command(Pose2d{}, 0.0, 1e9);
  EXPECT_EQ(c.steer_rad, 0.0);
  EXPECT_DOUBLE_EQ(c.force_N, force_for(o.creep_speed_mps, 0.0));
}

TEST(MappingLapTracker, SlowsForACornerByItsCurvature) {
  const VehicleParams car;
  MappingLapOptions o;
  o.curve_decel_mps2 = 0.0;  // the tightest corner in view limits at once
  auto t = MappingLapTracker::create(car, o, 256);
  ASSERT_TRUE(t);
  std::vector<Eigen::Vector2d> arc;  // a circle of radius 10 m, points 1 m apart
  const double r = 10.0;
  for (int k = 0; k < 40; ++k) arc.emplace_back(r * std::sin(k * 0.1), r - r * std::cos(k * 0.1));
  t->set_path(arc);
  // Three points of a circle have Menger curvature 1 / r: the corner limit is
  // sqrt(a_lat r), below the lap's limit and the stop within the 39 m path.
  const double v_curve = std::sqrt(o.lateral_accel_mps2 * r);
  ASSERT_LT(v_curve, o.max_speed_mps);
  const auto c = t->command(Pose2d{0.0, 0.0, 0.0}, v_curve, 1e9);
  EXPECT_NEAR(c.force_N, resistance_force(car, v_curve), 1e-6 * car.mass_kg);  // target = the car's speed
  const auto slower = t->command(Pose2d{0.0, 0.0, 0.0}, v_curve - 1.0, 1e9);
  EXPECT_NEAR(slower.force_N, car.mass_kg * o.speed_gain_per_s * 1.0 + resistance_force(car, v_curve - 1.0),
              1e-6 * car.mass_kg);
}

TEST(MappingLapTracker, RefusesBadOptionsByName) {
  MappingLapOptions o;
  o.swept_path_fraction = 1.5;
  auto t = MappingLapTracker::create(VehicleParams{}, o, 16);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message().find("mapping.swept_path_fraction must be in [0, 1]"), std::string::npos)
      << t.error().message();
  o = MappingLapOptions{};
  o.lookahead_max_m = 1.0;  // below lookahead_min_m
  EXPECT_FALSE(MappingLapTracker::create(VehicleParams{}, o, 16));
}

TEST(MappingLapTracker, SetPathAndCommandDoNotAllocate) {
  auto t = MappingLapTracker::create(VehicleParams{}, MappingLapOptions{}, 128);
  ASSERT_TRUE(t);
  const auto path = straight(60.0);
  testing::AllocationCounter count;
  for (int k = 0; k < 100; ++k) {
    t->set_path(path);
    (void)t->command(Pose2d{0.0, 0.3, 0.1}, 8.0, 1e9);
  }
  EXPECT_EQ(count.count(), 0u);
}

}  // namespace
}  // namespace fsd::control
