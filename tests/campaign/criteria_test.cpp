// SPDX-License-Identifier: MIT
#include "fsd/campaign/criteria.hpp"

#include <gtest/gtest.h>

namespace {

using fsd::campaign::CaseOutcome;
using fsd::campaign::Criteria;
using fsd::campaign::evaluate;

CaseOutcome clean_run() {
  CaseOutcome o;
  o.run = CaseOutcome::Run::ran;
  o.finished = true;
  o.lap_ratios = {1.50, 1.08, 1.10};
  o.mpc_restarts = 0;
  o.map_rmse_m = 0.05;
  return o;
}

std::vector<std::string> reasons(const fsd::campaign::Verdict& v) {
  std::vector<std::string> r;
  for (const auto& f : v.failures) r.push_back(f.reason);
  return r;
}

TEST(Criteria, ACleanRunPassesEveryLimit) {
  Criteria c;
  c.max_lap1_ratio = 1.6;
  c.max_lap_ratio = 1.25;
  c.max_mpc_restarts = 0;
  c.max_map_rmse_m = 0.1;
  const auto v = evaluate(c, clean_run());
  EXPECT_TRUE(v.passed);
  EXPECT_TRUE(v.failures.empty());
}

TEST(Criteria, EachBrokenLimitIsOneFailureWithTheFigure) {
  Criteria c;
  c.max_doo = 1;
  c.max_lap1_ratio = 1.6;
  c.max_lap_ratio = 1.09;
  c.max_mpc_restarts = 0;
  c.max_map_rmse_m = 0.04;
  CaseOutcome o = clean_run();
  o.doo = 2;
  o.off_course = 1;
  o.lap_ratios = {1.62, 1.08, 1.10};
  o.mpc_restarts = 3;
  const auto v = evaluate(c, o);
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(reasons(v), (std::vector<std::string>{"DOO", "off-course", "lap 1 ratio", "lap ratio", "MPC restarts", "map error"}));
  EXPECT_EQ(v.failures[0].detail, "cones hit: 2 (limit 1)");
  EXPECT_EQ(v.failures[1].detail, "off-course: 1 (limit 0)");
  EXPECT_EQ(v.failures[2].detail, "lap 1 1.6200 x (limit 1.600)");
  EXPECT_EQ(v.failures[3].detail, "lap 3 1.1000 x (limit 1.090)");
  EXPECT_EQ(v.failures[4].detail, "restarts: 3 (limit 0)");
  EXPECT_EQ(v.failures[5].detail, "map RMSE 0.0500 m (limit 0.040 m)");
}

TEST(Criteria, LimitsAreInclusiveAndUnsetLimitsAreNotChecked) {
  Criteria c;
  c.max_doo = 2;
  c.max_off_course.reset();
  c.max_lap1_ratio = 1.5;
  CaseOutcome o = clean_run();
  o.doo = 2;
  o.off_course = 9;
  EXPECT_TRUE(evaluate(c, o).passed);
}

TEST(Criteria, ADnfNamesItsReason) {
  CaseOutcome o = clean_run();
  o.finished = false;
  o.dnf_reason = "stuck";
  auto v = evaluate(Criteria{}, o);
  EXPECT_EQ(reasons(v), std::vector<std::string>{"DNF: stuck"});
  o.dnf_reason.clear();
  EXPECT_EQ(reasons(evaluate(Criteria{}, o)), std::vector<std::string>{"DNF: not finished"});
  Criteria lenient;
  lenient.finished = false;
  EXPECT_TRUE(evaluate(lenient, o).passed);
}

TEST(Criteria, MissingFiguresFailTheCriteriaThatNeedThem) {
  Criteria c;
  c.max_mpc_restarts = 1;
  c.max_map_rmse_m = 0.1;
  c.max_lap1_ratio = 1.6;
  CaseOutcome o = clean_run();
  o.mpc_restarts.reset();
  o.map_rmse_m.reset();
  o.lap_ratios.clear();
  const auto v = evaluate(c, o);
  EXPECT_EQ(reasons(v), (std::vector<std::string>{"lap 1 ratio", "MPC restarts", "map error"}));
  EXPECT_EQ(v.failures[0].detail, "no lap completed");
}

TEST(Criteria, CasesWithoutAResultFail) {
  CaseOutcome o;
  EXPECT_EQ(reasons(evaluate(Criteria{}, o)), std::vector<std::string>{"not run"});
  o.run = CaseOutcome::Run::error;
  o.error = "fsd-sim exit 2: bad";
  const auto v = evaluate(Criteria{}, o);
  EXPECT_EQ(reasons(v), std::vector<std::string>{"fsd-sim error"});
  EXPECT_EQ(v.failures[0].detail, "fsd-sim exit 2: bad");
}

TEST(Criteria, InvalidLimitsAreNamed) {
  Criteria c;
  std::string why;
  EXPECT_TRUE(c.valid(&why));
  c.max_doo = -1;
  EXPECT_FALSE(c.valid(&why));
  EXPECT_EQ(why, "max_doo, max_off_course and max_mpc_restarts are counts >= 0");
  c = Criteria{};
  c.max_map_rmse_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.valid(&why));
  EXPECT_EQ(why, "max_map_rmse_m must be > 0 m");
}

TEST(Criteria, TheRacingRatioIsTheSlowestLapAfterTheFirst) {
  CaseOutcome o = clean_run();
  EXPECT_DOUBLE_EQ(fsd::campaign::max_racing_ratio(o), 1.10);
  o.lap_ratios = {1.5};
  EXPECT_DOUBLE_EQ(fsd::campaign::max_racing_ratio(o), 0.0);
}

}  // namespace
