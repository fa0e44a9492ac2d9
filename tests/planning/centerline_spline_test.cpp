// SPDX-License-Identifier: MIT
#include "fsd/planning/centerline_spline.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/core/angle.hpp"

namespace {

using fsd::planning::CenterlineSpline;
using Jet = ceres::Jet<double, 3>;
constexpr double kPi = std::numbers::pi;

std::vector<Eigen::Vector2d> circle_points(double R, int n, const Eigen::Vector2d& c = {3.0, -2.0}) {
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * kPi * k / n;
    p.push_back(c + R * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return p;
}

TEST(CenterlineSpline, StraightIsExact) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 5; ++i) pts.push_back({4.0 * i, 0.0});
  auto s = CenterlineSpline::fit(pts, false);
  ASSERT_TRUE(s) << s.error().to_string();
  EXPECT_NEAR(s->length_m(), 20.0, 1e-9);
  for (double t : {0.0, 1.3, 7.7, 12.0, 19.99}) {
    EXPECT_NEAR(s->position(t).x(), t, 1e-9);
    EXPECT_NEAR(s->position(t).y(), 0.0, 1e-12);
    EXPECT_NEAR(s->heading(t), 0.0, 1e-12);
    EXPECT_NEAR(s->curvature(t), 0.0, 1e-12);
  }
  EXPECT_NEAR(s->project(Eigen::Vector2d(7.3, 1.2)), 7.3, 1e-9);
  EXPECT_NEAR(s->lateral_offset(Eigen::Vector2d(7.3, 1.2), 7.3), 1.2, 1e-9);
  EXPECT_NEAR(s->lateral_offset(Eigen::Vector2d(7.3, -0.5), 7.3), -0.5, 1e-9);
  // Straight continuation beyond the ends, and projection clamps to the ends.
  EXPECT_NEAR(s->position(-2.0).x(), -2.0, 1e-9);
  EXPECT_NEAR(s->position(23.0).x(), 23.0, 1e-9);
  EXPECT_NEAR(s->project(Eigen::Vector2d(-5.0, 1.0)), 0.0, 1e-9);
  EXPECT_NEAR(s->project(Eigen::Vector2d(30.0, 1.0)), 20.0, 1e-9);
}

TEST(CenterlineSpline, ClosedCircleMatchesAnalyticGeometry) {
  const double R = 10.0;
  const Eigen::Vector2d c(3.0, -2.0);
  auto s = CenterlineSpline::fit(circle_points(R, 16, c), true);  // ~3.9 m spacing
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->length_m(), 2.0 * kPi * R, 2e-3 * R);
  for (int i = 0; i < 200; ++i) {
    const double t = s->length_m() * i / 200.0;
    const Eigen::Vector2d p = s->position(t);
    EXPECT_NEAR((p - c).norm(), R, 5e-3) << t;
    const double a = std::atan2(p.y() - c.y(), p.x() - c.x());
    // Counter-clockwise: heading = polar angle + 90 deg; curvature = 1/R.
    EXPECT_NEAR(fsd::angle_diff(s->heading(t), a + kPi / 2), 0.0, 2e-3) << t;
    EXPECT_NEAR(s->curvature(t), 1.0 / R, 0.02 / R) << t;  // spline error ~(h/R)^2/12
    // Arc-length parametrisation: |dP/ds| = 1 and s = R * polar angle.
    EXPECT_NEAR(s->derivative(t).norm(), 1.0, 2e-3);
    EXPECT_NEAR(fsd::angle_diff(a, t / s->length_m() * 2 * kPi), 0.0, 2e-3);
  }
  // Periodic seam and wrapping.
  EXPECT_NEAR((s->position(1e-9) - s->position(s->length_m() - 1e-9)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s->position(5.0) - s->position(5.0 + 3 * s->length_m())).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s->position(5.0) - s->position(5.0 - s->length_m())).norm(), 0.0, 1e-9);
  // Projection of points inside and outside the circle.
  for (double a : {0.3, 1.7, 3.1, 4.4, 6.0}) {
    for (double r : {R - 1.5, R + 2.0}) {
      const Eigen::Vector2d q = c + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      const double t = s->project(q);
      EXPECT_NEAR(fsd::angle_diff(t / s->length_m() * 2 * kPi, a), 0.0, 2e-3);
      EXPECT_NEAR(s->lateral_offset(q, t), R - r, 6e-3);  // left = inside on a CCW circle
    }
  }
  // Windowed projection picks the nearby branch.
  const Eigen::Vector2d q = c + R * Eigen::Vector2d(std::cos(1.0), std::sin(1.0));
  EXPECT_NEAR(s->project(q, 10.0, 3.0), 10.0, 0.05);
}

TEST(CenterlineSpline, JetDerivativesMatchNumericDifferentiation) {
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {4, 0.5}, {8, 2}, {11, 5}, {12, 9}, {11, 13}};
  auto s = CenterlineSpline::fit(pts, false);
  ASSERT_TRUE(s);
  const double h = 1e-6;
  for (double t : {0.5, 3.9, 7.2, 12.5, 15.0}) {
    const Jet js(t, 0);
    const auto p = s->position(js);
    const Eigen::Vector2d num_dp = (s->position(t + h) - s->position(t - h)) / (2 * h);
    EXPECT_NEAR(p.x().v[0], num_dp.x(), 1e-6);
    EXPECT_NEAR(p.y().v[0], num_dp.y(), 1e-6);
    const Jet hd = s->heading(js);
    EXPECT_NEAR(hd.a, s->heading(t), 1e-12);
    // d heading / ds = curvature for an arc-length parametrised curve (approximately).
    EXPECT_NEAR(hd.v[0], (s->heading(t + h) - s->heading(t - h)) / (2 * h), 1e-5);
    EXPECT_NEAR(hd.v[0], s->curvature(t), 0.02 * std::abs(s->curvature(t)) + 1e-3);
    const Jet k = s->curvature(js);
    EXPECT_NEAR(k.v[0], (s->curvature(t + h) - s->curvature(t - h)) / (2 * h), 1e-4);
  }
  // Projection: ds/dq by the implicit function theorem, checked numerically.
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(5.0, 2.5), Eigen::Vector2d(10.0, 9.0)}) {
    const Eigen::Matrix<Jet, 2, 1> qj(Jet(q.x(), 1), Jet(q.y(), 2));
    const Jet sj = s->project(qj);
    EXPECT_NEAR(sj.a, s->project(q), 1e-9);
    const double dx = (s->project(Eigen::Vector2d(q.x() + h, q.y())) -
                       s->project(Eigen::Vector2d(q.x() - h, q.y()))) / (2 * h);
    const double dy = (s->project(Eigen::Vector2d(q.x(), q.y() + h)) -
                       s->project(Eigen::Vector2d(q.x(), q.y() - h))) / (2 * h);
    EXPECT_NEAR(sj.v[1], dx, 1e-5);
    EXPECT_NEAR(sj.v[2], dy, 1e-5);
  }
  // Closed spline with Jets across the seam.
  auto c = CenterlineSpline::fit(circle_points(8.0, 13), true);
  ASSERT_TRUE(c);
  const Jet seam(c->length_m() - 1e-3, 0);
  EXPECT_NEAR(c->heading(seam).v[0], 1.0 / 8.0, 0.03 / 8.0);
  EXPECT_NEAR(c->heading(seam).v[0], c->curvature(seam.a), 1e-3);
}

TEST(CenterlineSpline, EvaluationAllocatesNothing) {
  auto s = CenterlineSpline::fit(circle_points(10.0, 16), true);
  ASSERT_TRUE(s);
  fsd::testing::AllocationCounter counter;
  double acc = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.7 * i;
    acc += s->position(t).x() + s->heading(t) + s->curvature(t);
    acc += s->project(Eigen::Vector2d(3.0 + 0.1 * i, 1.0));
    acc += s->position(Jet(t, 0)).x().v[0];
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(acc));
}

TEST(CenterlineSpline, BadInputIsAClearError) {
  EXPECT_FALSE(CenterlineSpline::fit({}, false));
  EXPECT_FALSE(CenterlineSpline::fit({{0, 0}, {1, 0}}, true));
  auto nan = CenterlineSpline::fit({{0, 0}, {std::nan(""), 0}, {2, 0}}, false);
  ASSERT_FALSE(nan);
  EXPECT_EQ(nan.error().code(), fsd::StatusCode::numerical_error);
  EXPECT_NE(nan.error().message().find("point 1"), std::string::npos);
  auto dup = CenterlineSpline::fit({{0, 0}, {1, 0}, {1, 0}}, false);
  ASSERT_FALSE(dup);
  EXPECT_NE(dup.error().message().find("coincide"), std::string::npos);
  EXPECT_FALSE(CenterlineSpline::fit({{0, 0}, {1, 0}}, false, -1));
  // An empty spline evaluates to NaN rather than crashing.
  CenterlineSpline empty;
  EXPECT_TRUE(std::isnan(empty.position(1.0).x()));
  EXPECT_EQ(empty.project(Eigen::Vector2d(1, 1)), 0.0);
}

TEST(ResamplePolyline, EqualSpacing) {
  std::vector<Eigen::Vector2d> sq = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const auto r = fsd::planning::resample_polyline(sq, true, 4.0);
  ASSERT_EQ(r.size(), 10u);  // 40 m / 4 m
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double d = (r[(i + 1) % r.size()] - r[i]).norm();
    EXPECT_LE(d, 4.0 + 1e-9);
  }
  EXPECT_NEAR((r[3] - Eigen::Vector2d(10, 2)).norm(), 0.0, 1e-9);
  const auto o = fsd::planning::resample_polyline({{0, 0}, {9, 0}}, false, 4.0);
  ASSERT_EQ(o.size(), 3u);  // spacing adjusted to 4.5 m
  EXPECT_NEAR(o[1].x(), 4.5, 1e-12);
  EXPECT_NEAR(o[2].x(), 9.0, 1e-12);
}

}  // namespace
