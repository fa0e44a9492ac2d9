// SPDX-License-Identifier: MIT
// The fast backend on its own: it solves, the command is sensible, the QP's KKT residual
// is below its tolerance, bad input and impossible options are reported, no allocation.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "alloc_counter.hpp"
#include "fsd/core/angle.hpp"
#include "test_problems.hpp"

namespace fsd::control {
namespace {

TEST(RtiSolver, RejectsImpossibleOptions) {
  const auto sp = test::oval();
  MpcOptions o;
  o.horizon = 1;
  EXPECT_FALSE(RtiMpcSolver::create(VehicleParams{}, o, sp).has_value());
  o = {};
  o.dt_s = std::nan("");
  EXPECT_FALSE(RtiMpcSolver::create(VehicleParams{}, o, sp).has_value());
  EXPECT_FALSE(RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, planning::CenterlineSpline{}).has_value());
  for (double f : {0.0, -0.5, 1.01, std::nan("")}) {
    o = {};
    o.planned_steer_fraction = f;
    std::string why;
    EXPECT_FALSE(o.valid(&why)) << f;
    EXPECT_NE(why.find("planned_steer_fraction"), std::string::npos) << why;
    EXPECT_FALSE(RtiMpcSolver::create(VehicleParams{}, o, sp).has_value()) << f;
  }
}

// A hairpin of 2.6 m radius needs atan(L / R) = 0.53 rad of the 0.6 rad lock at walking
// pace. With the whole lock the converged plan uses more than 0.8 of it; with
// planned_steer_fraction 0.8 no stage from 2 on steers more than 0.48 rad (a hard bound
// of the QP), while the command (stage 1) may still go beyond it.
TEST(RtiSolver, PlannedSteerFractionBoundsThePlanFromStageTwo) {
  const auto sp = test::oval(30.0, 2.6, 0.5);
  const VehicleParams p;
  struct Plan {
    double max_planned_steer = 0.0;  // stages 2..H
    double command = 0.0;
  };
  auto plan = [&](double fraction) {
    MpcOptions o;
    o.sqp_iterations = 30;
    o.planned_steer_fraction = fraction;
    Plan r;
    auto s = RtiMpcSolver::create(p, o, sp);
    EXPECT_TRUE(s.has_value());
    if (!s) return r;
    // 2 m before the half circle, at 4 m/s, already steering in at 0.5 rad.
    const MpcSolution sol = s->solve(test::state_on(sp, 28.0, 0.0, 0.0, 4.0, 0.5));
    EXPECT_TRUE(sol.usable()) << fraction;
    r.command = sol.steer_cmd_rad;
    const Trajectory& t = s->trajectory();
    for (int k = 2; k <= t.horizon(); ++k) r.max_planned_steer = std::max(r.max_planned_steer, std::abs(t.x[k][sSteer]));
    return r;
  };
  const double full = plan(1.0).max_planned_steer;
  const Plan limited_plan = plan(0.8);
  const double limited = limited_plan.max_planned_steer;
  EXPECT_GT(full, 0.8 * p.max_steer_rad + 0.01);
  EXPECT_LE(full, p.max_steer_rad + 1e-6);
  EXPECT_LE(limited, 0.8 * p.max_steer_rad + 1e-5);
  EXPECT_GT(limited, 0.8 * p.max_steer_rad - 0.01);  // the bound is active: it needs more
  EXPECT_LE(std::abs(limited_plan.command), p.max_steer_rad + 1e-6);
}

// The first solve runs cold_start_sqp_iterations (the same as sqp_iterations = 30 would),
// the following ones sqp_iterations; one iteration from the initial guess leaves a plan
// that breaks the constraints more.
TEST(RtiSolver, ColdStartIteratesOnlyTheFirstSolve) {
  const auto sp = test::oval();
  MpcOptions plain, cold = plain, converging = plain;
  cold.cold_start_sqp_iterations = 30;
  converging.sqp_iterations = 30;
  auto a = RtiMpcSolver::create(VehicleParams{}, plain, sp);
  auto b = RtiMpcSolver::create(VehicleParams{}, cold, sp);
  auto c = RtiMpcSolver::create(VehicleParams{}, converging, sp);
  ASSERT_TRUE(a && b && c);
  const MpcMeasurement m = test::state_on(sp, 70.0, 0.4, 0.1, 12.0);  // in the first half circle
  const MpcSolution sa = a->solve(m), sb = b->solve(m), sc = c->solve(m);
  EXPECT_EQ(sa.iterations, 1);
  EXPECT_GT(sb.iterations, 1);
  EXPECT_EQ(sb.iterations, sc.iterations);
  EXPECT_DOUBLE_EQ(sb.steer_cmd_rad, sc.steer_cmd_rad);
  EXPECT_DOUBLE_EQ(sb.force_cmd_N, sc.force_cmd_N);
  EXPECT_TRUE(sb.usable());
  EXPECT_LT(sb.constraint_violation, sa.constraint_violation);
  EXPECT_EQ(b->solve(m).iterations, 1);  // warm from here on
  cold.cold_start_sqp_iterations = 0;
  EXPECT_FALSE(RtiMpcSolver::create(VehicleParams{}, cold, sp).has_value());
}

// The cold start at speed with some steering and yaw rate (the racing MPC taking over from
// the mapping lap on comp_2021's start straight: 10.7 m/s, 0.05 rad, 0.28 rad/s). The
// initial guess is a rollout of the model (no dynamics defects) that tracks the
// centerline, and 30 SQP iterations from it converge. The old guess held the steering and
// force: it turned off the lane by metres over the 2 s horizon, and 30 full SQP steps from
// there ended far from feasible (on comp_2021: a plan that weaved and braked to a stop).
TEST(RtiSolver, ColdStartGuessTracksTheCenterlineAtSpeed) {
  const auto sp = test::oval();
  const VehicleParams p;
  MpcOptions o;
  o.lane_half_width_m = 0.35;  // the stack's lane
  o.cold_start_sqp_iterations = 30;
  MpcMeasurement m = test::state_on(sp, 10.0, 0.0, 0.0, 10.7, 0.05);
  m.state[kVy] = 0.1;
  m.state[kYawRate] = 0.28;
  const Eigen::Vector2d pos(m.state[kX], m.state[kY]);

  Ocp ocp(p, o, &sp);
  ocp.set_origin(pos);
  const OcpX<double> x0 = ocp_start(ocp, m, sp.project<double>(pos));
  Trajectory guess;
  guess.resize(o.horizon);
  initial_guess(ocp, x0, guess);
  double guess_offset = 0.0, defect = 0.0;
  for (int k = 0; k <= o.horizon; ++k) {
    const OcpX<double>& x = guess.x[k];
    guess_offset = std::max(guess_offset, std::abs(ocp.lateral_offset(x[sX], x[sY], x[sP])));
    if (k < o.horizon) defect = std::max(defect, (ocp.step<double>(x, guess.u[k]) - guess.x[k + 1]).cwiseAbs().maxCoeff());
    if (k >= 2) {
      EXPECT_LE(std::abs(x[sSteer]), ocp.bounds().planned_steer_max + 1e-12) << k;
    }
  }
  EXPECT_EQ(defect, 0.0);
  EXPECT_LT(guess_offset, 0.3);

  // The old guess: steering and force held, progress at the start speed.
  Trajectory held;
  held.resize(o.horizon);
  held.x[0] = x0;
  for (auto& u : held.u) u << 0.0, 0.0, x0[sVx] * o.dt_s, 0.0;
  rollout(ocp, held);
  const OcpX<double>& end = held.x[o.horizon];
  const double held_offset = std::abs(ocp.lateral_offset(end[sX], end[sY], sp.project<double>(
                                                                              Eigen::Vector2d(end[sX], end[sY]) + pos)));
  EXPECT_GT(held_offset, 2.0);

  auto cold = RtiMpcSolver::create(p, o, sp);
  ASSERT_TRUE(cold.has_value());
  const MpcSolution sol = cold->solve(m);
  EXPECT_TRUE(sol.usable());
  EXPECT_LT(sol.constraint_violation, 1e-3);

  MpcOptions thirty = o;
  thirty.sqp_iterations = 30;  // set_guess starts warm: the same 30 iterations from the old guess
  auto from_held = RtiMpcSolver::create(p, thirty, sp);
  ASSERT_TRUE(from_held.has_value());
  from_held->set_guess(held, pos);
  const MpcSolution old = from_held->solve(m);
  std::printf("  guess: max |offset| %.3f m; held guess: %.2f m at the end; 30 iterations: violation %.2e "
              "(tracking guess) vs %.2e (held guess)\n",
              guess_offset, held_offset, sol.constraint_violation, old.constraint_violation);
  EXPECT_GT(old.constraint_violation, 100.0 * std::max(sol.constraint_violation, 1e-6));
}

TEST(RtiSolver, ConvergesOnStraightAndAccelerates) {
  const auto sp = test::oval();
  MpcOptions o;
  o.sqp_iterations = 30;
  auto s = RtiMpcSolver::create(VehicleParams{}, o, sp);
  ASSERT_TRUE(s.has_value());
  const MpcSolution sol = s->solve(test::state_on(sp, 5.0, 0.0, 0.0, 8.0));
  EXPECT_EQ(sol.status, MpcStatus::solved) << sol.iterations << " " << s->last_step();
  EXPECT_LT(sol.kkt_residual, o.qp_tolerance);
  EXPECT_LT(sol.constraint_violation, 1e-5);
  EXPECT_GT(sol.force_cmd_N, 0.0);  // on a straight: drive
  EXPECT_NEAR(sol.steer_cmd_rad, 0.0, 0.05);
}

}  // namespace
}  // namespace fsd::control

namespace fsd::control {
namespace {

TEST(RtiSolver, NanStateHoldsTheLastSafeCommand) {
  const auto sp = test::oval();
  auto s = RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, sp);
  ASSERT_TRUE(s.has_value());
  const MpcSolution good = s->solve(test::state_on(sp, 5.0, 0.0, 0.0, 8.0));
  ASSERT_TRUE(good.usable());
  MpcMeasurement bad = test::state_on(sp, 5.4, 0.0, 0.0, 8.0);
  bad.state[kVy] = std::nan("");
  const MpcSolution held = s->solve(bad);
  EXPECT_EQ(held.status, MpcStatus::bad_input);
  EXPECT_EQ(held.steer_cmd_rad, good.steer_cmd_rad);
  EXPECT_EQ(held.force_cmd_N, good.force_cmd_N);
  // And it recovers on the next good state.
  EXPECT_TRUE(s->solve(test::state_on(sp, 5.8, 0.0, 0.0, 8.0)).usable());
}

// Off the lane (1.5 m, beyond the 0.5 m soft bound) and over the speed limit: the slack
// absorbs the violation, the QP converges and the plan stays bounded and brakes/steers back.
TEST(RtiSolver, InfeasibleStartIsAbsorbedBySlack) {
  const auto sp = test::oval();
  MpcOptions o;
  o.sqp_iterations = 20;
  o.max_speed_mps = 10.0;
  auto s = RtiMpcSolver::create(VehicleParams{}, o, sp);
  ASSERT_TRUE(s.has_value());
  const MpcSolution sol = s->solve(test::state_on(sp, 10.0, 1.5, 0.0, 14.0));
  ASSERT_TRUE(sol.usable());
  EXPECT_LT(sol.kkt_residual, o.qp_tolerance);
  const Trajectory& t = s->trajectory();
  EXPECT_GT(t.u[0][uSlack], 0.5);  // the slack takes the 1.0 m lane violation at stage 0
  for (int k = 0; k <= o.horizon; ++k) {
    ASSERT_TRUE(t.x[k].allFinite());
    EXPECT_LT(std::abs(t.x[k][sX]), 100.0);
    EXPECT_LT(std::abs(t.x[k][sY]), 100.0);
    EXPECT_LT(t.x[k][sVx], 15.0);
  }
  EXPECT_LT(sol.force_cmd_N, 0.0);     // brakes towards the limit
  EXPECT_LT(sol.steer_cmd_rad, 0.0);   // steers right, back towards the centerline
  EXPECT_LT(t.x[o.horizon][sVx], 10.5);  // and is at the limit by the end of the horizon
}

// The measured yaw is wrapped to (-pi, pi], the plan's yaw is continuous. Driving along
// heading pi, where the wrapped yaw jumps by 2 pi between solves, must give exactly the
// commands of the same drive with the yaw unwrapped (before the fix, the jump entered the
// QP as a full-turn error, the QP stalled at its cap and its plan was garbage).
TEST(RtiSolver, YawWrapAtHeadingPiDoesNotChangeTheCommand) {
  const auto sp = test::oval();
  auto a = RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, sp);
  auto b = RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, sp);
  ASSERT_TRUE(a.has_value() && b.has_value());
  const double s_top = 130.0;  // on the top straight, driven at heading pi
  ASSERT_NEAR(std::abs(sp.heading(s_top)), std::acos(-1.0), 1e-3);
  for (int i = 0; i < 6; ++i) {
    MpcMeasurement m = test::state_on(sp, s_top + 0.5 * i, 0.1, (i % 2 ? 0.03 : -0.03), 10.0);
    m.state[kYaw] = std::acos(-1.0) + (i % 2 ? 0.03 : -0.03);  // continuous
    MpcMeasurement w = m;
    w.state[kYaw] = wrap_angle(m.state[kYaw]);  // jumps between +pi - 0.03 and -pi + 0.03
    const MpcSolution sa = a->solve(m), sb = b->solve(w);
    ASSERT_TRUE(sa.usable() && sb.usable());
    EXPECT_NEAR(sa.steer_cmd_rad, sb.steer_cmd_rad, 1e-9) << "solve " << i;
    EXPECT_NEAR(sa.force_cmd_N, sb.force_cmd_N, 1e-6) << "solve " << i;
    EXPECT_LT(sb.kkt_residual, 10.0 * MpcOptions{}.qp_tolerance) << "solve " << i;
  }
}

/// The oval's fitting points with the first `shift` moved to the end: the same closed
/// curve with its arc-length origin moved.
std::vector<Eigen::Vector2d> rotated(const std::vector<Eigen::Vector2d>& pts, std::size_t shift) {
  std::vector<Eigen::Vector2d> r(pts.begin() + static_cast<std::ptrdiff_t>(shift), pts.end());
  r.insert(r.end(), pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(shift));
  return r;
}

// Swapping to the identical curve with another arc-length origin mid-drive: the warm
// start's progress is re-projected, so the commands equal those of never swapping.
TEST(RtiSolver, SetCenterlineWithShiftedOriginGivesTheSameCommand) {
  const auto sp = test::oval();
  const auto shifted = planning::CenterlineSpline::fit(rotated(sp.points(), 11), true).value();
  const double offset = sp.knots()[11];  // progress on sp of shifted's origin
  ASSERT_NEAR((shifted.position(0.0) - sp.position(offset)).norm(), 0.0, 1e-9);
  ASSERT_NEAR(shifted.length_m(), sp.length_m(), 1e-6);
  auto on_loop = [&](double d) { return std::remainder(d, sp.length_m()); };
  auto a = RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, sp);
  auto b = RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, sp);
  ASSERT_TRUE(a.has_value() && b.has_value());
  for (int i = 0; i < 8; ++i) {
    if (i == 3) {
      ASSERT_TRUE(b->set_centerline(shifted).ok());
      for (int k : {0, 1, 20, 40}) {  // same foot points, progress moved by the offset (mod L)
        EXPECT_NEAR(on_loop(b->trajectory().x[k][sP] - a->trajectory().x[k][sP] + offset), 0.0, 1e-6) << k;
      }
    }
    const MpcMeasurement m = test::state_on(sp, 40.0 + 0.5 * i, 0.2, 0.02, 10.0);
    const MpcSolution sa = a->solve(m), sb = b->solve(m);
    ASSERT_TRUE(sa.usable() && sb.usable());
    EXPECT_NEAR(sa.steer_cmd_rad, sb.steer_cmd_rad, 1e-6) << "solve " << i;
    EXPECT_NEAR(sa.force_cmd_N, sb.force_cmd_N, 1e-3) << "solve " << i;
    if (i >= 3) {
      EXPECT_NEAR(on_loop(sb.progress_m - sa.progress_m + offset), 0.0, 1e-6) << "solve " << i;
    }
  }
}

TEST(RtiSolver, SetCenterlineAllocatesNothingWithinTheReservedCapacity) {
  const auto sp = test::oval();
  const auto shifted = planning::CenterlineSpline::fit(rotated(sp.points(), 5), true).value();
  const auto denser = test::oval(60.0, 15.0, 2.0);  // about twice the points of sp
  ASSERT_GT(denser.points().size(), sp.points().size());
  auto s = RtiMpcSolver::create(VehicleParams{}, MpcOptions{}, sp);
  ASSERT_TRUE(s.has_value());
  ASSERT_TRUE(s->reserve_centerline(denser.points().size()).ok());
  EXPECT_EQ(s->centerline().points().size(), sp.points().size());  // still drives sp
  (void)s->solve(test::state_on(sp, 5.0, 0.0, 0.0, 8.0));
  testing::AllocationCounter counter;
  ASSERT_TRUE(s->set_centerline(shifted).ok());
  (void)s->solve(test::state_on(sp, 5.4, 0.0, 0.0, 8.0));
  ASSERT_TRUE(s->set_centerline(denser).ok());
  const MpcSolution sol = s->solve(test::state_on(sp, 5.8, 0.0, 0.0, 8.0));
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(sol.usable());
  EXPECT_EQ(s->centerline().points().size(), denser.points().size());
  // An empty spline is refused and the current one kept.
  EXPECT_FALSE(s->set_centerline(planning::CenterlineSpline{}).ok());
  EXPECT_EQ(s->centerline().points().size(), denser.points().size());
}

TEST(RtiSolver, SolveDoesNotAllocate) {
  const auto sp = test::oval();
  MpcOptions o;
  o.horizon = 20;
  auto s = RtiMpcSolver::create(VehicleParams{}, o, sp);
  ASSERT_TRUE(s.has_value());
  (void)s->solve(test::state_on(sp, 5.0, 0.0, 0.0, 8.0));
  testing::AllocationCounter counter;
  for (int i = 1; i <= 5; ++i) (void)s->solve(test::state_on(sp, 5.0 + 0.4 * i, 0.0, 0.0, 8.0));
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fsd::control
