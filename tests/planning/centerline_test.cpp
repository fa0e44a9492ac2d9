// SPDX-License-Identifier: MIT
#include "fsd/planning/centerline.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "test_tracks.hpp"

namespace {

using namespace fsd::planning;
using namespace fsd::planning::testing;
using fsd::ConeColor;
using fsd::Coned;
using fsd::Pose2d;

const fsd::Track& epfl() {
  static const fsd::Track t = read_epfl(data_dir() + "/tracks/track_database/fsds_competition_1");
  return t;
}

struct Coverage {
  double covered = 0, mean_err = 0, max_err = 0;
};
// Fraction of the true centerline (densified every 0.25 m) within tol of the path.
Coverage coverage(const std::vector<Eigen::Vector2d>& truth, const std::vector<Eigen::Vector2d>& path,
                  bool closed, double tol) {
  const auto dense = densify(truth, true, 0.25);
  Coverage c;
  std::size_t n_in = 0;
  for (const auto& p : dense) {
    const double d = distance_to_polyline(p, path, closed);
    n_in += d <= tol;
    c.mean_err += d;
    c.max_err = std::max(c.max_err, d);
  }
  c.covered = static_cast<double>(n_in) / static_cast<double>(dense.size());
  c.mean_err /= static_cast<double>(dense.size());
  return c;
}

TEST(Centerline, InfersTheEpflStartPose) {
  const auto s = infer_start_pose(epfl());
  ASSERT_TRUE(s) << s.error().to_string();
  // The start line is between the four big orange cones; the lap runs towards +y.
  EXPECT_NEAR(s->x, -0.274, 0.01);
  EXPECT_NEAR(s->y, 6.222, 0.01);
  EXPECT_NEAR(fsd::angle_diff(s->yaw, M_PI / 2), 0.0, 0.1);
  fsd::Track none;
  EXPECT_FALSE(infer_start_pose(none));
}

TEST(Centerline, EpflFullMapMatchesGroundTruth) {
  for (bool blind : {false, true}) {
    fsd::Track t = epfl();
    if (blind)
      for (auto& v : t.cones)
        for (auto& c : v) c.color = ConeColor::unknown;
    // Colour-blind: the start still comes from the coloured file (start line position).
    CenterlineOptions o;
    if (blind) o.start = StartPoseMode::track;
    if (blind) t.start = *infer_start_pose(epfl());
    const auto cl = compute_track_centerline(t, o);
    ASSERT_TRUE(cl) << cl.error().to_string();
    EXPECT_TRUE(cl->closed) << cl->message;
    const auto truth = centerline_points(t);
    const Coverage gates = coverage(truth, cl->gate_points, true, 0.3);
    const Coverage spline = coverage(truth, cl->points, true, 0.3);
    std::printf("EPFL full map%s: %zu gates, gate polyline covers %.1f %% (mean %.3f m, max %.3f m), "
                "spline %.1f %% (mean %.3f m, max %.3f m)\n",
                blind ? " colour-blind" : "", cl->gate_points.size(), 100 * gates.covered,
                gates.mean_err, gates.max_err, 100 * spline.covered, spline.mean_err, spline.max_err);
    EXPECT_GE(gates.covered, 0.99);
    EXPECT_EQ(boundary_crossings(cl->gate_points, true, t), 0);
  }
}


TEST(Centerline, OtherPublicTracksCloseWithoutCrossingABoundary) {
  const std::string d = data_dir() + "/tracks/";
  struct T {
    const char* name;
    fsd::Track track;
  };
  for (const T& c : {T{"FSG19", read_pacsim(d + "pacsim/FSG19.yaml")},
                     T{"EUFS comp_2021", read_eufs(d + "eufs_sim/comp_2021.csv")}}) {
    const auto cl = compute_track_centerline(c.track);
    ASSERT_TRUE(cl) << c.name << ": " << cl.error().to_string();
    EXPECT_TRUE(cl->closed) << c.name << ": " << cl->message;
    EXPECT_EQ(boundary_crossings(cl->gate_points, true, c.track), 0) << c.name;
    // Against the stand-in midline (midpoints blue cone -> yellow boundary): no
    // ground-truth file exists for these layouts.
    auto mid = midline(c.track);
    const Coverage cov = coverage(mid, cl->gate_points, true, 0.3);
    std::printf("%s full map: %zu gates, covers %.1f %% of the stand-in midline within 0.3 m "
                "(mean %.3f m, max %.3f m), %s\n",
                c.name, cl->gate_points.size(), 100 * cov.covered, cov.mean_err, cov.max_err,
                cl->message.c_str());
    EXPECT_GE(cov.covered, 0.9) << c.name;
  }
}

TEST(Centerline, BadInput) {
  fsd::Track empty;
  EXPECT_FALSE(compute_track_centerline(empty));
  CenterlineOptions o;
  o.spacing_m = -1;
  EXPECT_FALSE(compute_track_centerline(epfl(), o));
  o = {};
  o.start = StartPoseMode::infer;
  fsd::Track no_orange = epfl();
  no_orange.of(ConeColor::orange_big).clear();
  const auto r = compute_track_centerline(no_orange, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("big orange"), std::string::npos);
  // A NaN cone is reported, not planned around silently.
  fsd::Track nan = epfl();
  nan.of(ConeColor::blue)[3].position.x() = std::nan("");
  const auto n = compute_track_centerline(nan);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code(), fsd::StatusCode::invalid_argument);
  // plan_local: bad pose and bad view options.
  auto planner = GateTreePlanner::create();
  std::vector<Coned> scratch;
  const auto cones = all_cones(epfl());
  EXPECT_FALSE(plan_local(cones, Pose2d{std::nan(""), 0, 0}, {}, *planner, &scratch));
  LocalViewOptions v;
  v.fov_rad = 0;
  EXPECT_FALSE(plan_local(cones, Pose2d{}, v, *planner, &scratch));
  // Looking away from every cone: a value with a not-ok outcome.
  const auto away = plan_local(cones, Pose2d{500, 500, 0}, {}, *planner, &scratch);
  ASSERT_TRUE(away);
  EXPECT_EQ(away->outcome, SearchOutcome::no_gate_found);
  EXPECT_EQ(away->cones_in_view, 0u);
}

TEST(Centerline, PlanLocalOnTheEpflStartLine) {
  auto planner = GateTreePlanner::create();
  std::vector<Coned> scratch;
  scratch.reserve(512);
  const auto start = *infer_start_pose(epfl());
  const auto plan = plan_local(all_cones(epfl()), start, {}, *planner, &scratch);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->outcome, SearchOutcome::end_of_gates);
  EXPECT_GE(plan->cones_in_view, 8u);
  ASSERT_GE(plan->points.size(), 4u);
  EXPECT_NEAR((plan->points[0] - Eigen::Vector2d(start.x, start.y)).norm(), 0.0, 1e-12);
  // Global frame, along the true centerline (the first straight runs along +y).
  const auto truth = centerline_points(epfl());
  for (const auto& p : plan->points) EXPECT_LT(distance_to_polyline(p, truth, true), 0.3);
  EXPECT_GT(plan->points.back().y(), start.y + 12.0);
}

}  // namespace
