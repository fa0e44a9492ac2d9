// SPDX-License-Identifier: MIT
// Racing lines (issue 39 item 1): the lane from the cones, the box QP, the discrete
// geometry and lap-time gradients against numeric differentiation, the minimum-curvature
// and minimum-time lines against closed forms (a circular lane), the shape a hairpin
// needs (wide - apex - wide), the centerline bound, and the independence of the lap time
// from the curvature estimate. FSG19's minimum-time lap is the issue's 15.85 s within 3 %.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>
#include <random>

#include "fsd/io/track_io.hpp"
#include "fsd/planning/min_time_line.hpp"
#include "fsd/planning/race_lane.hpp"
#include "fsd/sim/paperclip_layout.hpp"
#include "fsd/sim/scenario.hpp"
#include "fsd/sim/track_centerline.hpp"
#include "fsd/sim/track_generator.hpp"

namespace {

using fsd::planning::RaceLane;
using fsd::planning::RaceLine;
using Vec = Eigen::Vector2d;

constexpr double kPi = std::numbers::pi;

fsd::Expected<RaceLane> lane_of(const fsd::Track& t, const fsd::VehicleParams& car = {}) {
  std::vector<Vec> c;
  if (t.centerline) {
    for (const auto& p : *t.centerline) c.emplace_back(p.x, p.y);
  } else {
    auto cl = fsd::sim::centerline_from_cones(t);
    if (!cl) return cl.error();
    for (const auto& p : *cl) c.emplace_back(p.x, p.y);
  }
  return fsd::planning::make_race_lane(c, t.closed, t.positions(fsd::ConeColor::blue),
                                       t.positions(fsd::ConeColor::yellow), car);
}

/// Cones every `spacing` m on circles of radius r_in (left: driving counter-clockwise) and
/// r_out, centred at the origin.
fsd::Track circle_track(double r_in, double r_out, double spacing) {
  fsd::Track t;
  t.closed = true;
  for (double r : {r_in, r_out}) {
    const int n = static_cast<int>(std::ceil(2.0 * kPi * r / spacing));
    for (int k = 0; k < n; ++k) {
      fsd::Coned c;
      c.position = r * Vec(std::cos(2.0 * kPi * k / n), std::sin(2.0 * kPi * k / n));
      c.color = r == r_in ? fsd::ConeColor::blue : fsd::ConeColor::yellow;
      t.add(c);
    }
  }
  std::vector<fsd::CenterlinePoint> cl;
  const double rc = 0.5 * (r_in + r_out);
  for (int k = 0; k < 400; ++k) cl.push_back({rc * std::cos(2.0 * kPi * k / 400), rc * std::sin(2.0 * kPi * k / 400), 0, 0});
  t.centerline = cl;
  t.start = fsd::Pose2d{rc, 0.0, kPi / 2};
  return t;
}

/// Closed-form QSS lap of a circle of radius r: v^2 / r = mu (g + c v^2), T = 2 pi r / v.
double circle_lap_s(double r, const fsd::VehicleParams& p) {
  const fsd::QssGripModel m{p};
  const double v = std::min(35.0, std::sqrt(m.mu() * p.gravity_mps2 * r / (1.0 - m.mu() * m.downforce_per_v2() * r)));
  return 2.0 * kPi * r / v;
}

double radius_of(const std::vector<Vec>& pts, double& spread) {
  double lo = 1e9, hi = 0.0;
  for (const Vec& p : pts) lo = std::min(lo, p.norm()), hi = std::max(hi, p.norm());
  spread = hi - lo;
  return 0.5 * (lo + hi);
}

const double kClearance = 0.114 + 0.5 * fsd::VehicleParams{}.overall_width_m + 0.1;  // cone + half car + margin

TEST(RaceLane, CircleLaneIsTheAnnulusShrunkByTheClearance) {
  const auto lane = lane_of(circle_track(6.0, 10.0, 0.5));
  ASSERT_TRUE(lane) << lane.error().message();
  EXPECT_EQ(lane->narrow_samples, 0);
  for (std::size_t i = 0; i < lane->size(); ++i) {
    const double r = lane->reference[i].norm();
    // The boundary polylines are chords: the outer one lies up to r (1 - cos(pi / n)) inside.
    EXPECT_NEAR(r - lane->left_m[i], 6.0 + kClearance, 0.01) << i;
    EXPECT_NEAR(r + lane->right_m[i], 10.0 - kClearance, 0.01) << i;
  }
}

TEST(RaceLane, BadInputIsRefusedWithAReason) {
  const std::vector<Vec> c{{0, 0}, {1, 0}, {2, 0}}, b{{0, 1}, {2, 1}};
  const fsd::VehicleParams car;
  fsd::planning::RaceLaneOptions o;
  o.spacing_m = std::nan("");
  auto r = fsd::planning::make_race_lane(c, false, b, b, car, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("spacing_m"), std::string::npos);
  r = fsd::planning::make_race_lane(c, false, {{0, 1}}, b, car);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("2 cones"), std::string::npos);
  std::vector<Vec> bad = c;
  bad[1].x() = std::nan("");
  r = fsd::planning::make_race_lane(bad, false, b, b, car);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("not finite"), std::string::npos);
  RaceLane empty;
  EXPECT_FALSE(fsd::planning::min_curvature_line(empty, car));
  EXPECT_FALSE(fsd::planning::min_time_line(empty, car));
}

TEST(RaceLane, NarrowLaneKeepsTheWidestClearanceOffset) {
  // Cone lines 1.6 m apart: the car (1.45 m + 2 x 0.214 m) does not fit.
  std::vector<Vec> c, l, r;
  for (int k = 0; k <= 20; ++k) c.emplace_back(k, 0.0), l.emplace_back(k, 0.8), r.emplace_back(k, -0.8);
  const auto lane = fsd::planning::make_race_lane(c, false, l, r, fsd::VehicleParams{});
  ASSERT_TRUE(lane);
  EXPECT_EQ(lane->narrow_samples, static_cast<int>(lane->size()));
  for (std::size_t i = 0; i < lane->size(); ++i) {
    EXPECT_NEAR(lane->left_m[i], 0.0, 0.03);
    EXPECT_DOUBLE_EQ(lane->left_m[i], -lane->right_m[i]);
  }
}

TEST(BoxQp, MatchesBruteForceOverActiveSets) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 5;
    Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
    const Eigen::MatrixXd Hd = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd g = 3.0 * Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
    const Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -0.5), hi = Eigen::VectorXd::Constant(n, 0.7);
    // Brute force: every variable at lo, at hi or free; keep the feasible KKT point.
    double best = 1e300;
    Eigen::VectorXd best_x;
    for (int code = 0; code < 243; ++code) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
      std::vector<int> fr;
      for (int i = 0, c = code; i < n; ++i, c /= 3) {
        if (c % 3 == 0) x[i] = lo[i];
        else if (c % 3 == 1) x[i] = hi[i];
        else fr.push_back(i);
      }
      if (!fr.empty()) {
        Eigen::MatrixXd Hf(fr.size(), fr.size());
        Eigen::VectorXd rhs(fr.size());
        for (std::size_t a = 0; a < fr.size(); ++a) {
          rhs[a] = -g[fr[a]];
          for (int j = 0; j < n; ++j)
            if (std::find(fr.begin(), fr.end(), j) == fr.end()) rhs[a] -= Hd(fr[a], j) * x[j];
          for (std::size_t b = 0; b < fr.size(); ++b) Hf(a, b) = Hd(fr[a], fr[b]);
        }
        const Eigen::VectorXd xf = Hf.ldlt().solve(rhs);
        for (std::size_t a = 0; a < fr.size(); ++a) x[fr[a]] = xf[a];
      }
      if ((x.array() < lo.array() - 1e-12).any() || (x.array() > hi.array() + 1e-12).any()) continue;
      const double f = 0.5 * x.dot(Hd * x) + g.dot(x);
      if (f < best) best = f, best_x = x;
    }
    Eigen::SparseMatrix<double> H = Hd.sparseView();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const auto res = fsd::planning::solve_box_qp(H, g, lo, hi, x);
    EXPECT_TRUE(res.converged) << trial;
    EXPECT_LT((x - best_x).cwiseAbs().maxCoeff(), 1e-6) << trial;
  }
}

TEST(RaceLineGeometry, MengerGradientMatchesNumericDifferentiation) {
  const Vec a(0.1, -0.2), b(1.0, 0.3), c(2.2, 1.4);
  Vec ga, gb, gc;
  fsd::planning::menger_with_gradient(a, b, c, ga, gb, gc);
  const double h = 1e-7;
  for (int k = 0; k < 2; ++k) {
    Vec e = Vec::Zero();
    e[k] = h;
    Vec d1, d2, d3;
    auto f = [&](const Vec& x, const Vec& y, const Vec& z) { return fsd::planning::menger_with_gradient(x, y, z, d1, d2, d3); };
    EXPECT_NEAR((f(a + e, b, c) - f(a - e, b, c)) / (2 * h), ga[k], 1e-6);
    EXPECT_NEAR((f(a, b + e, c) - f(a, b - e, c)) / (2 * h), gb[k], 1e-6);
    EXPECT_NEAR((f(a, b, c + e) - f(a, b, c - e)) / (2 * h), gc[k], 1e-6);
  }
}

TEST(RaceLineGeometry, LapTimeGradientMatchesNumericDifferentiation) {
  const auto track = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(track);
  const fsd::VehicleParams car;
  const auto lane = lane_of(*track, car);
  ASSERT_TRUE(lane);
  const auto mc = fsd::planning::min_curvature_line(*lane, car);
  ASSERT_TRUE(mc);
  for (double weight : {0.0, 10.0}) {
    fsd::planning::DiscreteLapTime lap(*lane, car, 35.0, weight);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    std::vector<double> x = mc->offset_m, grad;
    for (double& v : x) v += u(rng);
    lap(x, &grad);
    // T is piecewise smooth (the QSS takes minima): the gradient must match the central
    // difference, or at a kink lie between the one-sided differences.
    int bad = 0;
    const double f0 = lap(x, nullptr);
    for (std::size_t i = 0; i < x.size(); ++i) {
      auto xp = x, xm = x;
      const double h = 1e-6;
      xp[i] += h, xm[i] -= h;
      const double fwd = (lap(xp, nullptr) - f0) / h, bwd = (f0 - lap(xm, nullptr)) / h;
      const double tol = 1e-3 * std::max(1e-2, std::abs(fwd) + std::abs(bwd));
      const bool central = std::abs(0.5 * (fwd + bwd) - grad[i]) <= tol;
      const bool one_sided = grad[i] >= std::min(fwd, bwd) - tol && grad[i] <= std::max(fwd, bwd) + tol;
      if (!central && !one_sided) ++bad;
    }
    EXPECT_EQ(bad, 0) << "weight " << weight << ", of " << x.size();
  }
}

TEST(LineLapTime, CircleMatchesTheClosedForm) {
  const fsd::VehicleParams car;
  for (double r : {5.0, 12.0, 30.0}) {
    std::vector<Vec> pts;
    for (int k = 0; k < 200; ++k) pts.push_back(r * Vec(std::cos(2 * kPi * k / 200), std::sin(2 * kPi * k / 200)));
    const auto prof = fsd::planning::evaluate_line(pts, true, car);
    ASSERT_TRUE(prof);
    EXPECT_NEAR(prof->lap_s, circle_lap_s(r, car), 1e-3 * circle_lap_s(r, car)) << r;
    EXPECT_NEAR(prof->curvature[17], 1.0 / r, 1e-4) << r;
  }
}

TEST(MinCurvatureLine, CircleLaneGivesTheOutermostCircle) {
  // Least squared curvature on a circle is the largest radius that fits.
  const fsd::VehicleParams car;
  const auto lane = lane_of(circle_track(6.0, 10.0, 0.5), car);
  ASSERT_TRUE(lane);
  const auto mc = fsd::planning::min_curvature_line(*lane, car);
  ASSERT_TRUE(mc) << mc.error().message();
  double spread = 0.0;
  EXPECT_NEAR(radius_of(mc->points, spread), 10.0 - kClearance, 0.02);
  EXPECT_LT(spread, 0.03);
}

TEST(MinTimeLine, CircleLaneGivesTheInnermostCircleAndTheClosedFormTime) {
  // T = 2 pi r / v(r) grows with r below 1 / (2 mu c) (51 m for the default car).
  const fsd::VehicleParams car;
  const auto lane = lane_of(circle_track(6.0, 10.0, 0.5), car);
  ASSERT_TRUE(lane);
  const auto mt = fsd::planning::min_time_line(*lane, car);
  ASSERT_TRUE(mt) << mt.error().message();
  double spread = 0.0;
  const double r = 6.0 + kClearance;
  EXPECT_NEAR(radius_of(mt->points, spread), r, 0.01);
  EXPECT_LT(spread, 0.01);
  EXPECT_NEAR(mt->profile.lap_s, circle_lap_s(r, car), 2e-3 * circle_lap_s(r, car));
}

TEST(MinTimeLine, HairpinAfterAStraightIsWideApexWide) {
  const fsd::VehicleParams car;
  for (double width : {3.0, 5.0}) {
    fsd::sim::PaperclipOptions o;
    o.straight_m = 60.0;
    o.lane_width_m = width;
    o.hairpin_outside_diameter_m = std::max(9.0, 2.0 * (width + 1.0));
    const auto track = fsd::sim::paperclip_layout(o);
    ASSERT_TRUE(track);
    const auto lane = lane_of(*track, car);
    ASSERT_TRUE(lane);
    const auto mt = fsd::planning::min_time_line(*lane, car);
    ASSERT_TRUE(mt);
    // Lane samples from the middle of the first straight (s = 0); the first hairpin turns
    // left from s = 30 m over pi rc. Outside is right (negative offsets).
    const double rc = 0.5 * o.hairpin_outside_diameter_m - 0.5 * width, ds = 1.0 * (2 * 60.0 + 2 * kPi * rc) / lane->size();
    auto at = [&](double s) { return static_cast<std::size_t>(std::lround(s / ds)) % lane->size(); };
    const std::size_t entry = at(30.0 - 4.0), apex = at(30.0 + 0.5 * kPi * rc), exit = at(30.0 + kPi * rc + 4.0);
    EXPECT_LT(mt->offset_m[entry], -0.5 * lane->right_m[entry]) << "width " << width << ": entry not wide";
    EXPECT_GT(mt->offset_m[apex], 0.5 * lane->left_m[apex]) << "width " << width << ": no apex";
    EXPECT_LT(mt->offset_m[exit], -0.5 * lane->right_m[exit]) << "width " << width << ": exit not wide";
  }
}

/// Lap of a line on a spline of its own (arc-length cubic of fsd::planning, sampled every
/// 5 cm): another curvature estimate than evaluate_line's chord-length spline.
double lap_on_arc_length_spline(const std::vector<Vec>& pts, const fsd::VehicleParams& car) {
  const auto sp = fsd::planning::CenterlineSpline::fit(pts, true);
  EXPECT_TRUE(sp);
  const double L = sp->length_m();
  const auto n = static_cast<std::size_t>(L / 0.05);
  std::vector<double> k(n), ds(n, L / static_cast<double>(n)), v(n);
  const fsd::QssGripModel m{car};
  for (std::size_t i = 0; i < n; ++i) {
    k[i] = sp->curvature(L * static_cast<double>(i) / static_cast<double>(n));
    v[i] = m.corner_limit(k[i], 35.0);
  }
  fsd::qss_passes(k, ds, m, true, false, 0.0, v);
  return fsd::qss_profile_time(v, ds, true);
}

struct LineFigures {
  double centre_bound_s, min_curvature_s, min_time_s, min_time_fine_s, min_time_arc_s, min_time_discrete_s;
};

LineFigures figures(const fsd::Track& track) {
  const fsd::VehicleParams car;
  LineFigures f{};
  const auto lane = lane_of(track, car);
  EXPECT_TRUE(lane) << track.name;
  const auto sc = fsd::sim::make_scenario(track, fsd::sim::Discipline::trackdrive, car);
  EXPECT_TRUE(sc);
  if (!lane || !sc) return f;
  const auto mc = fsd::planning::min_curvature_line(*lane, car);
  const auto mt = fsd::planning::min_time_line(*lane, car, {}, &*mc);
  EXPECT_TRUE(mc && mt) << track.name;
  fsd::planning::LineEvaluationOptions fine;
  fine.sample_spacing_m = 0.02;
  f.centre_bound_s = sc->profile.flying_lap_s;
  f.min_curvature_s = mc->profile.lap_s;
  f.min_time_s = mt->profile.lap_s;
  f.min_time_fine_s = fsd::planning::evaluate_line(mt->points, true, car, fine)->lap_s;
  f.min_time_arc_s = lap_on_arc_length_spline(mt->points, car);
  fsd::planning::DiscreteLapTime discrete(*lane, car, 35.0);
  f.min_time_discrete_s = discrete(mt->offset_m, nullptr);
  std::printf("  %-28s centerline bound %.3f  min curvature %.3f  min time %.3f (0.02 m %.3f, arc-length spline %.3f, "
              "discrete %.3f)\n", track.name.c_str(), f.centre_bound_s, f.min_curvature_s, f.min_time_s,
              f.min_time_fine_s, f.min_time_arc_s, f.min_time_discrete_s);
  return f;
}

void expect_honest_and_fast(const LineFigures& f, const std::string& name) {
  EXPECT_LE(f.min_time_s, f.centre_bound_s) << name;
  EXPECT_LE(f.min_time_s, f.min_curvature_s) << name;
  // The figure does not depend on how the line's curvature is estimated.
  EXPECT_NEAR(f.min_time_fine_s, f.min_time_s, 2e-3 * f.min_time_s) << name;
  EXPECT_NEAR(f.min_time_arc_s, f.min_time_s, 5e-3 * f.min_time_s) << name;
  EXPECT_NEAR(f.min_time_discrete_s, f.min_time_s, 1e-2 * f.min_time_s) << name;
}

TEST(MinTimeLine, Fsg19WithinThreePercentOfTheIssuesReference) {
  const LineFigures f = figures(*fsd::io::builtin_track("FSG19"));
  expect_honest_and_fast(f, "FSG19");
  EXPECT_NEAR(f.min_time_s, 15.85, 0.03 * 15.85);
  EXPECT_LE(f.min_curvature_s, f.centre_bound_s);
}

TEST(MinTimeLine, GeneratedAndPaperclipLayoutsAreNeverSlowerThanTheCenterline) {
  for (int seed = 1; seed <= 6; ++seed) {
    const auto track = fsd::sim::generate_track(static_cast<std::uint64_t>(seed));
    ASSERT_TRUE(track);
    expect_honest_and_fast(figures(*track), track->name);
  }
  for (double straight : {40.0, 80.0}) {
    fsd::sim::PaperclipOptions o;
    o.straight_m = straight;
    const auto track = fsd::sim::paperclip_layout(o);
    ASSERT_TRUE(track);
    expect_honest_and_fast(figures(*track), track->name);
  }
}

}  // namespace
