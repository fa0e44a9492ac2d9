// SPDX-License-Identifier: MIT
// Writers round-trip (issue 41 item 3): every track the project writes reads
// back through the same reader to the same values, over generated tracks with
// awkward values (colour beliefs, covariances, unknown widths, empty names,
// doubles that do not print short), and a track the reader would refuse is
// refused by the writer with the reason instead of written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "fsd/io/track_io.hpp"
#include "fsd/sim/standard_layouts.hpp"
#include "fsd/sim/track_generator.hpp"

namespace {

using fsd::ConeColor;
using fsd::Track;

bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same(const Track& a, const Track& b, const std::string& what) {
  EXPECT_EQ(a.name, b.name) << what;
  EXPECT_EQ(a.closed, b.closed) << what;
  EXPECT_TRUE(a.start.x == b.start.x && a.start.y == b.start.y && a.start.yaw == b.start.yaw) << what;
  EXPECT_EQ(a.virtual_boundary, b.virtual_boundary) << what;
  ASSERT_EQ(a.timekeeping.size(), b.timekeeping.size()) << what;
  for (std::size_t i = 0; i < a.timekeeping.size(); ++i)
    EXPECT_TRUE(a.timekeeping[i].a == b.timekeeping[i].a && a.timekeeping[i].b == b.timekeeping[i].b) << what;
  for (std::size_t c = 0; c < fsd::kConeColorCount; ++c) {
    ASSERT_EQ(a.cones[c].size(), b.cones[c].size()) << what;
    for (std::size_t i = 0; i < a.cones[c].size(); ++i) {
      const auto &x = a.cones[c][i], &y = b.cones[c][i];
      EXPECT_TRUE(x.position == y.position && x.covariance == y.covariance && x.color == y.color &&
                  x.belief.mass == y.belief.mass)
          << what << ": cone " << i;
    }
  }
  ASSERT_EQ(a.centerline.has_value(), b.centerline.has_value()) << what;
  if (!a.centerline) return;
  ASSERT_EQ(a.centerline->size(), b.centerline->size()) << what;
  for (std::size_t i = 0; i < a.centerline->size(); ++i) {
    const auto &p = (*a.centerline)[i], &q = (*b.centerline)[i];
    EXPECT_TRUE(p.x == q.x && p.y == q.y && same_double(p.width_left_m, q.width_left_m) &&
                same_double(p.width_right_m, q.width_right_m))
        << what << ": centerline " << i;
  }
}

/// A generated track with the values a writer gets wrong most easily.
Track awkward(std::uint64_t seed) {
  Track t = *fsd::sim::generate_track(seed);
  fsd::sim::detail::SplitMix64 rng(seed);
  t.name = seed % 3 == 0 ? "" : "gen " + std::to_string(seed) + ", a/b";
  t.closed = seed % 2 == 0;
  t.start.yaw = 0.1 + 0.2 + rng.uniform(-1e-3, 1e-3);
  for (auto& list : t.cones)
    for (auto& c : list) {
      c.position += Eigen::Vector2d(rng.uniform(-1e-9, 1e-9), 1.0 / 3.0);
      const double sx = rng.uniform(0.0, 0.3), sy = rng.uniform(0.0, 0.3), rho = rng.uniform(-0.9, 0.9);
      c.covariance << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
      if (rng.uniform() < 0.5) c.belief.add(c.color, static_cast<float>(rng.uniform(0.0, 5.0)));
    }
  t.virtual_boundary.emplace_back(rng.uniform(-50, 50), std::nextafter(1.0, 2.0));
  for (std::size_t i = 0; i < t.centerline->size(); i += 7) (*t.centerline)[i].width_left_m = std::nan("");
  return t;
}

TEST(TrackIoRoundTrip, GeneratedTracksReadBackToTheSameValues) {
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const Track t = awkward(seed);
    const auto text = fsd::io::format_track(t);
    ASSERT_TRUE(text) << text.error().message();
    const auto back = fsd::io::parse_track_file(*text, "roundtrip.csv");
    ASSERT_TRUE(back) << back.error().message();
    EXPECT_TRUE(back->warnings.empty()) << back->warnings.front();
    expect_same(t, back->track, "seed " + std::to_string(seed));
    EXPECT_EQ(*fsd::io::format_track(back->track), *text) << "seed " << seed;
  }
}

TEST(TrackIoRoundTrip, StandardLayoutsThroughAFile) {
  const auto dir = std::filesystem::temp_directory_path() / "fsd_roundtrip_test";
  std::filesystem::create_directories(dir);
  int k = 0;
  for (const auto& t : {*fsd::sim::acceleration_layout(), *fsd::sim::skidpad_layout()}) {
    const auto path = dir / ("layout" + std::to_string(k++) + ".csv");
    ASSERT_TRUE(fsd::io::write_track(t, path).ok());
    const auto back = fsd::io::read_track_file(path);
    ASSERT_TRUE(back) << back.error().message();
    expect_same(t, back->track, t.name);
  }
  std::filesystem::remove_all(dir);
}

void expect_refused(const Track& t, const std::string& why) {
  const auto text = fsd::io::format_track(t);
  ASSERT_FALSE(text) << "written: " << why;
  EXPECT_NE(text.error().message().find(why), std::string::npos) << text.error().message();
  EXPECT_NE(text.error().message().find("fsd_csv would not read it back"), std::string::npos);
  EXPECT_FALSE(fsd::io::write_track(t, std::filesystem::temp_directory_path() / "fsd_refused.csv").ok());
}

TEST(TrackIoRoundTrip, WhatTheReaderWouldRefuseIsNotWritten) {
  const Track good = *fsd::sim::generate_track(1);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  Track t = good;
  t.of(ConeColor::blue)[3].position.x() = inf;
  expect_refused(t, "blue cone 3 x is not finite");
  t = good;
  t.of(ConeColor::yellow)[0].covariance(0, 0) = inf;
  expect_refused(t, "yellow cone 0: the covariance is not finite");
  t = good;
  t.of(ConeColor::yellow)[0].covariance(1, 1) = -0.1;
  expect_refused(t, "a variance is negative");
  t = good;
  t.of(ConeColor::yellow)[0].covariance(0, 1) = 0.5;
  expect_refused(t, "not symmetric");
  t = good;
  t.of(ConeColor::blue)[0].belief.mass[1] = nan;
  expect_refused(t, "colour belief");
  t = good;
  t.start.yaw = nan;
  expect_refused(t, "start pose yaw is not finite");
  t = good;
  (*t.centerline)[2].width_right_m = inf;
  expect_refused(t, "centerline point 2: a width is infinite");
  t = good;
  t.timekeeping[0].a.x() = 2e4;
  expect_refused(t, "extent: timekeeping line 0 x = 20000 m");
  t = good;
  t.name = "two\nlines";
  expect_refused(t, "line break");
  t = good;
  t.name = "padded ";
  expect_refused(t, "ends with a space");
}

}  // namespace
