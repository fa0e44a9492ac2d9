// SPDX-License-Identifier: MIT
// control::LaneBoundsProfile and the lane rows that use it, against independent truth:
// on a ring of cones and on a straight, off-centre, widening lane the bounds are the
// closed-form distances to the cone lines less the car's half width, the cone radius and
// the margin (which gives way where it does not fit); the lane rows' Jacobian matches
// central differences; the solver rejects too few cones and drops the bounds with a new
// spline.
#include "fsd/control/lane_bounds.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/control/linearise.hpp"
#include "fsd/control/ocp.hpp"
#include "fsd/control/rti_solver.hpp"
#include "test_problems.hpp"

namespace fsd::control {
namespace {

using V = Eigen::Vector2d;

std::vector<V> ring(double radius_m, double spacing_m, bool counter_clockwise) {
  std::vector<V> pts;
  const int n = static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius_m / spacing_m));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n * (counter_clockwise ? 1.0 : -1.0);
    pts.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a));
  }
  return pts;
}

TEST(LaneBoundsProfile, OnARingTheyAreTheRadialClearanceOnBothSides) {
  const VehicleParams car;
  planning::RaceLaneOptions o;
  o.margin_m = 0.2;
  const double rho = o.cone_radius_m + 0.5 * car.overall_width_m + o.margin_m;
  for (double centre_radius : {6.0, 9.0, 15.0}) {
    for (bool ccw : {true, false}) {
      const double inner_half = 1.75, outer_half = 2.25;  // the centerline is not in the middle
      const auto spline = planning::CenterlineSpline::fit(ring(centre_radius, 0.5, ccw), true).value();
      const auto inner = ring(centre_radius - inner_half, 0.05, ccw), outer = ring(centre_radius + outer_half, 0.05, ccw);
      const auto p = LaneBoundsProfile::build(spline, ccw ? inner : outer, ccw ? outer : inner, car, o);
      ASSERT_TRUE(p) << p.error().message();
      EXPECT_EQ(p->narrow_samples(), 0);
      for (double s : {0.0, 7.3, 0.5 * spline.length_m()}) {
        const LaneBounds b = p->at(s);
        const double to_inner = ccw ? b.left_m : b.right_m, to_outer = ccw ? b.right_m : b.left_m;
        const std::string at = "R " + std::to_string(centre_radius) + (ccw ? " ccw" : " cw") + " s " + std::to_string(s);
        EXPECT_NEAR(to_inner, inner_half - rho, 0.005) << at;
        EXPECT_NEAR(to_outer, outer_half - rho, 0.005) << at;
      }
    }
  }
}

TEST(LaneBoundsProfile, OnAStraightTheyAreTheDistancesToOffCentreAndSlopingConeLines) {
  const VehicleParams car;
  const planning::RaceLaneOptions o;
  const double rho = o.cone_radius_m + 0.5 * car.overall_width_m + o.margin_m, slope = 0.02;
  std::vector<V> centre, left, right;
  for (int i = 0; i <= 30; ++i) centre.emplace_back(2.0 * i, 0.0);
  for (int i = -2; i <= 34; ++i) {
    left.emplace_back(2.0 * i, 2.0 + slope * 2.0 * i);  // widening to the left
    right.emplace_back(2.0 * i, -1.2);
  }
  const auto spline = planning::CenterlineSpline::fit(centre, false).value();
  const auto p = LaneBoundsProfile::build(spline, left, right, car, o);
  ASSERT_TRUE(p) << p.error().message();
  for (double s : {5.0, 20.25, 41.0}) {
    const LaneBounds b = p->at(s);
    // Distance from (s, e) to y = 2 + slope x is (2 + slope s - e) / sqrt(1 + slope^2).
    EXPECT_NEAR(b.left_m, 2.0 + slope * s - rho * std::sqrt(1.0 + slope * slope), 0.005) << s;
    EXPECT_NEAR(b.right_m, 1.2 - rho, 0.005) << s;
    EXPECT_NEAR(b.dleft_per_m, slope, 0.002) << s;
    EXPECT_NEAR(b.dright_per_m, 0.0, 1e-9) << s;
  }
}

TEST(LaneBoundsProfile, ALaneNarrowerThanTheCarGivesTheOffsetOfTheWidestClearance) {
  const VehicleParams car;
  const planning::RaceLaneOptions o;
  std::vector<V> centre, left, right;
  for (int i = 0; i <= 10; ++i) {
    centre.emplace_back(2.0 * i, 0.0);
    left.emplace_back(2.0 * i, 0.9);  // 1.6 m between the cone centres: the 1.45 m car plus cones does not fit
    right.emplace_back(2.0 * i, -0.7);
  }
  const auto spline = planning::CenterlineSpline::fit(centre, false).value();
  const auto p = LaneBoundsProfile::build(spline, left, right, car, o);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->narrow_samples(), static_cast<int>(p->size()));
  const LaneBounds b = p->at(10.0);
  EXPECT_NEAR(b.left_m, 0.1, 0.03);  // the middle between the lines: the widest clearance
  EXPECT_NEAR(b.left_m + b.right_m, 0.0, 1e-12);
}

TEST(LaneBoundsProfile, WhereTheMarginDoesNotFitItGivesWayToWhatTheConesLeave) {
  const VehicleParams car;
  planning::RaceLaneOptions o;
  o.margin_m = 0.25;
  std::vector<V> centre, left, right;
  for (int i = 0; i <= 10; ++i) {
    centre.emplace_back(2.0 * i, 0.0);
    left.emplace_back(2.0 * i, 1.0);  // the car plus the cone radius fits, the margin does not
    right.emplace_back(2.0 * i, -1.0);
  }
  const auto spline = planning::CenterlineSpline::fit(centre, false).value();
  const auto p = LaneBoundsProfile::build(spline, left, right, car, o);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->narrow_samples(), static_cast<int>(p->size()));
  const double touching = 1.0 - o.cone_radius_m - 0.5 * car.overall_width_m;
  const LaneBounds b = p->at(10.0);
  EXPECT_NEAR(b.left_m, touching, 0.005);
  EXPECT_NEAR(b.right_m, touching, 0.005);
}

TEST(LaneBoundsProfile, BadInputIsAnErrorNamingIt) {
  const VehicleParams car;
  std::vector<V> centre;
  for (int i = 0; i <= 10; ++i) centre.emplace_back(2.0 * i, 0.0);
  const auto spline = planning::CenterlineSpline::fit(centre, false).value();
  const std::vector<V> line{{0, 1}, {20, 1}}, one{{0, -1}};
  auto p = LaneBoundsProfile::build(spline, line, one, car, {});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message().find("at least 2 cones"), std::string::npos) << p.error().message();
  const std::vector<V> nan{{0, -1}, {std::nan(""), -1}};
  p = LaneBoundsProfile::build(spline, line, nan, car, {});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message().find("not finite"), std::string::npos) << p.error().message();
  planning::RaceLaneOptions bad;
  bad.margin_m = -0.1;
  p = LaneBoundsProfile::build(spline, line, std::vector<V>{{0, -1}, {20, -1}}, car, bad);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message().find("margin_m"), std::string::npos) << p.error().message();
}

/// The straight, widening lane of the test above, as an Ocp's lane rows.
struct WideningLane {
  VehicleParams car;
  planning::CenterlineSpline spline;
  LaneBoundsProfile bounds;
  WideningLane() {
    std::vector<V> centre, left, right;
    for (int i = 0; i <= 30; ++i) centre.emplace_back(2.0 * i, 0.0);
    for (int i = -2; i <= 34; ++i) left.emplace_back(2.0 * i, 2.0 + 0.04 * i), right.emplace_back(2.0 * i, -1.2);
    spline = planning::CenterlineSpline::fit(centre, false).value();
    bounds = LaneBoundsProfile::build(spline, left, right, car, {}).value();
  }
};

TEST(LaneBoundsProfile, TheLaneRowsUseThemWithTheirExactJacobian) {
  const WideningLane lane;
  Ocp ocp(lane.car, MpcOptions{}, &lane.spline);
  ocp.set_lane_bounds(&lane.bounds);
  ocp.set_origin(V(10.0, 0.0));
  OcpX<double> x = OcpX<double>::Zero();
  x[sX] = 3.0, x[sY] = 0.3, x[sYaw] = 0.1, x[sVx] = 8.0, x[sP] = 12.5;
  const OcpU<double> u = OcpU<double>::Zero();
  const OcpC<double> c = ocp.constraints<double>(x, u, 1);
  const LaneBounds b = lane.bounds.at(13.0);
  EXPECT_NEAR(c[11], 0.3 - b.left_m, 1e-6);
  EXPECT_NEAR(c[12], -0.3 - b.right_m, 1e-6);
  // d rows / d(X, Y) by Jets against central differences of the double rows.
  using J = ceres::Jet<double, 2>;
  OcpX<J> xj = x.cast<J>();
  xj[sX].v[0] = 1.0;
  xj[sY].v[1] = 1.0;
  const OcpC<J> cj = ocp.constraints<J>(xj, u.cast<J>(), 1);
  const double h = 1e-5;
  for (int k = 0; k < 2; ++k) {
    OcpX<double> plus = x, minus = x;
    plus[k == 0 ? sX : sY] += h;
    minus[k == 0 ? sX : sY] -= h;
    const OcpC<double> cp = ocp.constraints<double>(plus, u, 1), cm = ocp.constraints<double>(minus, u, 1);
    for (int row : {11, 12}) EXPECT_NEAR(cj[row].v[k], (cp[row] - cm[row]) / (2.0 * h), 1e-6) << "row " << row << " d/d" << (k == 0 ? "X" : "Y");
  }
  // The QP's linearisation of the rows (what the solver uses) is the same Jacobian.
  MpcQpStage st;
  linearise_stage(ocp, x, u, x, 1, st);
  for (int row : {11, 12})
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(st.Gx(row, k == 0 ? sX : sY), cj[row].v[k], 1e-9) << "QP row " << row;
  // Without bounds the rows are the fixed half width, as before.
  ocp.set_lane_bounds(nullptr);
  const OcpC<double> fixed = ocp.constraints<double>(x, u, 1);
  EXPECT_NEAR(fixed[11], 0.3 - MpcOptions{}.lane_half_width_m, 1e-9);
}

TEST(RtiMpcSolverLaneBounds, AreKeptUntilANewCenterlineAndAnErrorKeepsWhatTheSolverHad) {
  const WideningLane lane;
  auto solver = RtiMpcSolver::create(lane.car, MpcOptions{}, lane.spline).value();
  const std::vector<V> left{{-4, 2}, {64, 3}}, right{{-4, -1.2}, {64, -1.2}};
  ASSERT_TRUE(solver.set_lane_bounds(left, right, {}).ok());
  EXPECT_TRUE(solver.ocp().has_lane_bounds());
  const Status bad = solver.set_lane_bounds(left, std::vector<V>{{0, -1}}, {});
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(solver.ocp().has_lane_bounds());  // the previous bounds stay
  ASSERT_TRUE(solver.set_centerline(lane.spline).ok());
  EXPECT_FALSE(solver.ocp().has_lane_bounds());  // built on the old spline: dropped
}

/// Cone lines `left_m` left and `right_m` right of the spline, a cone every metre.
std::pair<std::vector<V>, std::vector<V>> cone_lines(const planning::CenterlineSpline& sp, double left_m,
                                                     double right_m) {
  std::vector<V> left, right;
  for (double s = 0.0; s < sp.length_m(); s += 1.0) {
    const V d = sp.derivative(s).normalized(), n(-d.y(), d.x());
    left.push_back(sp.position(s) + left_m * n);
    right.push_back(sp.position(s) - right_m * n);
  }
  return {left, right};
}

/// Largest offset (left positive) of any planned stage over 40 steps through the oval's
/// first left turn, the model driving itself (each step measures the plan's stage 1).
double widest_left_offset(RtiMpcSolver& solver, const planning::CenterlineSpline& sp) {
  MpcMeasurement m = test::state_on(sp, 50.0, 0.0, 0.0, 10.0);
  double widest = -1e9;
  for (int step = 0; step < 40; ++step) {
    EXPECT_TRUE(solver.solve(m).usable()) << "step " << step;
    const Trajectory& t = solver.trajectory();
    const V o = solver.ocp().origin();
    if (step >= 5)
      for (const auto& x : t.x) widest = std::max(widest, solver.ocp().lane_offset(x[sX], x[sY], x[sP]));
    const auto& x1 = t.x[1];
    m.state << x1[sX] + o.x(), x1[sY] + o.y(), x1[sYaw], x1[sVx], x1[sVy], x1[sR];
    m.steer_rad = x1[sSteer];
    m.force_N = 1000.0 * x1[sForce];
  }
  return widest;
}

TEST(RtiMpcSolverLaneBounds, PlansKeepTheCarsSideOffANearInnerConeLine) {
  const VehicleParams car;
  const auto sp = test::oval();
  // The inner (left) cones 0.9 m from the centerline: the bounds allow the CG 0.9 - cone
  // radius - w/2 to the left; the fixed 0.5 m half width lets the plan cut the corner past
  // that, onto the cones.
  const auto [left, right] = cone_lines(sp, 0.9, 3.0);
  planning::RaceLaneOptions lane;
  lane.margin_m = 0.0;
  const double allowed = 0.9 - lane.cone_radius_m - 0.5 * car.overall_width_m - lane.margin_m;
  auto fixed = RtiMpcSolver::create(car, MpcOptions{}, sp).value();
  EXPECT_GT(widest_left_offset(fixed, sp), allowed + 0.05);  // it cuts the corner without them
  auto bounded = RtiMpcSolver::create(car, MpcOptions{}, sp).value();
  ASSERT_TRUE(bounded.set_lane_bounds(left, right, lane).ok());
  EXPECT_LT(widest_left_offset(bounded, sp), allowed + 0.02);
}

TEST(RtiMpcSolverLaneBounds, SolvesWithThemDoNotAllocate) {
  const auto sp = test::oval();
  const auto [left, right] = cone_lines(sp, 2.0, 1.5);
  MpcOptions o;
  o.horizon = 20;
  auto s = RtiMpcSolver::create(VehicleParams{}, o, sp).value();
  ASSERT_TRUE(s.set_lane_bounds(left, right, {}).ok());
  (void)s.solve(test::state_on(sp, 5.0, 0.0, 0.0, 8.0));
  testing::AllocationCounter counter;
  for (int i = 1; i <= 5; ++i) (void)s.solve(test::state_on(sp, 5.0 + 0.4 * i, 0.0, 0.0, 8.0));
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fsd::control
