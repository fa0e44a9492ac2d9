// SPDX-License-Identifier: MIT
#include "fsd/ebs/campaign.hpp"

#include <gtest/gtest.h>

namespace fsd::ebs {
namespace {

// Single faults: every one detected or proven safe, in both start modes.
TEST(EbsCampaign, AllSingleFaultsDetectedOrSafe) {
  CampaignOptions o;
  o.max_faults = 1;
  auto r = run_campaign(o);
  ASSERT_TRUE(r) << r.error().to_string();
  const Coverage& c = r->by_fault_count[1];
  EXPECT_EQ(c.total, 68u);
  EXPECT_EQ(c.undetected_unsafe, 0u);
  EXPECT_DOUBLE_EQ(c.covered_fraction(), 1.0);
  EXPECT_GE(c.detected(), 60u);
  for (const CombinationResult& x : r->results) {
    EXPECT_NE(x.autonomous, Outcome::undetected_unsafe) << to_string(x.faults);
    EXPECT_NE(x.manual, Outcome::undetected_unsafe) << to_string(x.faults);
    if (!is_detected(x.autonomous)) {  // safe means the truth stop really meets the rules
      EXPECT_GE(x.stop_mean_decel_mps2, 10.0) << to_string(x.faults);
      EXPECT_LE(x.stop_reaction_s, 0.2) << to_string(x.faults);
    }
  }
  // Per-component table sums: each single fault involves exactly one component.
  std::size_t sum = 0;
  for (const auto& circ : r->by_component[1])
    for (const Coverage& cc : circ) sum += cc.total;
  EXPECT_EQ(sum, 68u);
}

TEST(EbsCampaign, AllDoubleFaultsDetectedOrSafe) {
  CampaignOptions o;
  o.max_faults = 2;
  o.scenario.drive_s = 5.0;
  o.scenario.manual_drive_s = 0.5;
  std::vector<FaultSet> sets = enumerate_fault_sets(2);
  auto r = run_fault_sets(o, sets);
  ASSERT_TRUE(r) << r.error().to_string();
  const Coverage& c = r->by_fault_count[2];
  EXPECT_EQ(c.total, 2186u);
  EXPECT_EQ(c.undetected_unsafe, 0u);
  for (const CombinationResult& x : r->results)
    EXPECT_NE(x.overall, Outcome::undetected_unsafe) << to_string(x.faults);
}

TEST(EbsCampaign, ResultsDoNotDependOnThreadCount) {
  CampaignOptions o;
  o.max_faults = 1;
  o.threads = 1;
  auto a = run_campaign(o);
  o.threads = 3;
  auto b = run_campaign(o);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->results.size(), b->results.size());
  for (std::size_t i = 0; i < a->results.size(); ++i) {
    EXPECT_EQ(a->results[i].overall, b->results[i].overall);
    EXPECT_EQ(a->results[i].autonomous_step, b->results[i].autonomous_step);
    EXPECT_EQ(a->results[i].autonomous_reason, b->results[i].autonomous_reason);
  }
}

// 1000 nominal start-ups with sensor noise and +-3 % part tolerances: no false alarm in
// the check-up (either mode) nor in a short drive.
TEST(EbsCampaign, NoFalseAlarmsInThousandNominalStartups) {
  CampaignOptions o;
  o.scenario.parameter_spread = 0.03;
  o.scenario.drive_s = 0.5;
  o.scenario.manual_drive_s = 0.5;
  o.scenario.seed = 1000;
  const std::vector<FaultSet> nominal(1000);
  auto r = run_fault_sets(o, nominal);
  ASSERT_TRUE(r) << r.error().to_string();
  for (const CombinationResult& x : r->results) {
    EXPECT_EQ(x.autonomous, Outcome::undetected_safe)
        << "false alarm: " << to_string(x.autonomous_step) << " " << to_string(x.autonomous_reason);
    EXPECT_EQ(x.manual, Outcome::undetected_safe) << to_string(x.manual_reason);
  }
  EXPECT_EQ(r->by_fault_count[0].total, 1000u);
  EXPECT_EQ(r->by_fault_count[0].undetected_safe, 1000u);
}

TEST(EbsCampaign, RejectsBadOptions) {
  CampaignOptions o;
  o.max_faults = 9;
  EXPECT_FALSE(run_campaign(o));
  o = {};
  o.scenario.dt_s = 0.001;  // far above the stable step
  o.scenario.control_period_s = 0.001;
  auto r = run_fault_sets(o, {FaultSet{}});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("stable step"), std::string::npos);
  o = {};
  o.scenario.plant.tank_sensor_fitted = false;
  EXPECT_FALSE(run_fault_sets(o, {*parse_fault_set("front.tank_sensor:constant_low")}));
  o = {};
  o.scenario.control_period_s = 0.0011;  // not a multiple of dt
  EXPECT_FALSE(run_fault_sets(o, {FaultSet{}}));
}

TEST(EbsCampaign, CombineRanksUnsafeFirst) {
  EXPECT_EQ(combine(Outcome::undetected_safe, Outcome::undetected_unsafe, true),
            Outcome::undetected_unsafe);
  EXPECT_EQ(combine(Outcome::undetected_safe, Outcome::undetected_unsafe, false),
            Outcome::undetected_safe);
  EXPECT_EQ(combine(Outcome::undetected_safe, Outcome::detected_checkup, true),
            Outcome::detected_checkup);
  EXPECT_EQ(combine(Outcome::detected_driving, Outcome::undetected_safe, true),
            Outcome::detected_driving);
}

}  // namespace
}  // namespace fsd::ebs
