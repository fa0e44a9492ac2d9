// SPDX-License-Identifier: MIT
// The reference lines of a track (issue 39 item 2): on a circular lane of constant width
// the minimum-time lap is the closed form of the innermost circle the car fits on and the
// minimum-curvature lap that of the outermost one; the minimum-time lap never exceeds the
// minimum-curvature lap nor the centerline's; the boundaries may be listed in any order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "fsd/io/track_io.hpp"
#include "fsd/planning/reference_lines.hpp"
#include "fsd/sim/scenario.hpp"

namespace {

using Vec = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

std::vector<Vec> circle(double r, double spacing) {
  const int n = static_cast<int>(std::ceil(2.0 * kPi * r / spacing));
  std::vector<Vec> p;
  for (int k = 0; k < n; ++k) p.push_back(r * Vec(std::cos(2.0 * kPi * k / n), std::sin(2.0 * kPi * k / n)));
  return p;
}

/// Closed-form QSS lap of a circle of radius r at the grip limit: v^2 / r = mu (g + c v^2).
double circle_lap_s(double r, const fsd::VehicleParams& p) {
  const fsd::QssGripModel m{p};
  const double v = std::min(35.0, std::sqrt(m.mu() * p.gravity_mps2 * r / (1.0 - m.mu() * m.downforce_per_v2() * r)));
  return 2.0 * kPi * r / v;
}

TEST(ReferenceLines, CircleOfConstantWidthMatchesTheClosedForms) {
  const fsd::VehicleParams car;
  const double r_in = 6.0, r_out = 10.0;
  const double clearance = 0.114 + 0.5 * car.overall_width_m + 0.1;  // cone + half car + margin (RaceLaneOptions)
  const auto lines = fsd::planning::reference_lines(circle(0.5 * (r_in + r_out), 0.5), circle(r_in, 0.5),
                                                    circle(r_out, 0.5), car);
  ASSERT_TRUE(lines) << lines.error().message();
  const double inner = circle_lap_s(r_in + clearance, car), outer = circle_lap_s(r_out - clearance, car);
  const double centre = circle_lap_s(0.5 * (r_in + r_out), car);
  EXPECT_NEAR(lines->min_time.profile.lap_s, inner, 0.01 * inner);
  EXPECT_NEAR(lines->min_curvature.profile.lap_s, outer, 0.01 * outer);
  // Below r = 1 / (2 mu c) a larger circle is slower: the minimum-curvature line is the
  // slowest of the three here, the minimum-time line the fastest.
  EXPECT_LE(lines->min_time.profile.lap_s, centre);
  EXPECT_LE(lines->min_time.profile.lap_s, lines->min_curvature.profile.lap_s);
}

TEST(ReferenceLines, Fsg19MinTimeBeatsMinCurvatureBeatsTheCenterline) {
  const fsd::VehicleParams car;
  auto track = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(track);
  const auto sc = fsd::sim::make_scenario(*track, fsd::sim::Discipline::trackdrive, car);
  ASSERT_TRUE(sc);
  const auto blue = sc->track.positions(fsd::ConeColor::blue), yellow = sc->track.positions(fsd::ConeColor::yellow);
  const auto lines = fsd::planning::reference_lines(sc->path->points(), blue, yellow, car);
  ASSERT_TRUE(lines) << lines.error().message();
  const double mt = lines->min_time.profile.lap_s, mc = lines->min_curvature.profile.lap_s;
  std::printf("  FSG19: centerline %.3f s, min curvature %.3f s, min time %.3f s\n", sc->profile.flying_lap_s, mc, mt);
  EXPECT_GT(mt, 0.0);
  EXPECT_LE(mt, mc);
  EXPECT_LE(mc, sc->profile.flying_lap_s);
  // The boundaries in any order give the same lines.
  auto shuffled_blue = blue, shuffled_yellow = yellow;
  std::mt19937 rng(7);
  std::shuffle(shuffled_blue.begin(), shuffled_blue.end(), rng);
  std::shuffle(shuffled_yellow.begin(), shuffled_yellow.end(), rng);
  const auto again = fsd::planning::reference_lines(sc->path->points(), shuffled_blue, shuffled_yellow, car);
  ASSERT_TRUE(again);
  EXPECT_NEAR(again->min_time.profile.lap_s, mt, 1e-9);
  EXPECT_NEAR(again->min_curvature.profile.lap_s, mc, 1e-9);
}

TEST(ReferenceLines, BadInputIsAnErrorNotACrash) {
  const fsd::VehicleParams car;
  EXPECT_FALSE(fsd::planning::reference_lines({{0, 0}, {1, 0}}, circle(6, 0.5), circle(10, 0.5), car));
  EXPECT_FALSE(fsd::planning::reference_lines(circle(8, 0.5), {{6, 0}}, circle(10, 0.5), car));
}

}  // namespace
