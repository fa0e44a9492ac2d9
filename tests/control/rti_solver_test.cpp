// The fast backend on its own: it solves, the command is sensible, the QP's KKT residual
// is below its tolerance, bad input and impossible options are reported, no allocation.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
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

// Off the lane (1.5 m, beyond the 0.7 m soft bound) and over the speed limit: the slack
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
  EXPECT_GT(t.u[0][uSlack], 0.5);  // the slack takes the 0.8 m lane violation at stage 0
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
