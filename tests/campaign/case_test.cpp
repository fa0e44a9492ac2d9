// SPDX-License-Identifier: MIT
#include "fsd/campaign/case.hpp"

#include <gtest/gtest.h>

#include "fsd/campaign/campaign_file.hpp"

namespace {

using fsd::campaign::expand_cases;
using fsd::campaign::parse_campaign;

std::vector<fsd::campaign::Case> cases_of(const std::string& yaml) {
  auto spec = parse_campaign(yaml, "/tmp/case_test.yaml");
  EXPECT_TRUE(spec) << spec.error().message();
  if (!spec) return {};
  auto cases = expand_cases(*spec);
  EXPECT_TRUE(cases) << cases.error().message();
  return cases ? *cases : std::vector<fsd::campaign::Case>{};
}

TEST(ExpandCases, IsTheCrossProductWithSeedsInnermost) {
  const auto cases = cases_of(R"(layouts:
  - builtin: FSG19
  - generator: random
    seeds: 4-5
missions: [trackdrive, autocross]
sensor_seed_offsets: [0, 100]
sim:
  laps: 2
sweep:
  driver: [stack, oracle]
  config.control.planned_steer_fraction: [0.9, 0.95, 1]
)");
  // 3 layouts x 2 missions x 2 x 3 sweep values x 2 seeds.
  ASSERT_EQ(cases.size(), 3u * 2 * 2 * 3 * 2);
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].index, i);
  EXPECT_EQ(cases[0].id, "FSG19_trackdrive_s1_driver=stack_config.control.planned_steer_fraction=0.9");
  EXPECT_EQ(cases[1].id, "FSG19_trackdrive_s101_driver=stack_config.control.planned_steer_fraction=0.9");
  EXPECT_EQ(cases[1].seed_offset, 100);
  EXPECT_EQ(cases[2].sweep_values[1].value, "0.95");   // the last sweep turns fastest
  EXPECT_EQ(cases[6].sweep_values[0].value, "oracle");
  EXPECT_EQ(cases[12].mission, "autocross");
  // Relative seeds follow each generated track's own seed: random-5 at 5 and 105.
  const auto& r5 = cases[2 * 24 + 1];
  EXPECT_EQ(r5.layout.name, "random-5");
  EXPECT_EQ(r5.seed, 105);
  EXPECT_EQ(r5.layout.seed, 5);
  // fsd-sim flags in fsd-sim's order (laps before driver); --laps only for trackdrive.
  ASSERT_EQ(cases[0].sim.size(), 2u);
  EXPECT_EQ(cases[0].sim[0].key, "laps");
  EXPECT_EQ(cases[0].sim[1].key, "driver");
  ASSERT_EQ(cases[12].sim.size(), 1u);
  EXPECT_EQ(cases[12].sim[0].key, "driver");
  // config.* values go to the profile, without the prefix.
  ASSERT_EQ(cases[0].config.size(), 1u);
  EXPECT_EQ(cases[0].config[0].key, "control.planned_steer_fraction");
  EXPECT_EQ(fsd::campaign::seed_column(cases[1]), "+100");
}

TEST(ExpandCases, AbsoluteSeedsAreTheSameForEveryLayout) {
  const auto cases = cases_of("layouts:\n  - builtin: FSG19\n  - generator: random\n    seeds: 7\nsensor_seeds: 1-3\n");
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[3].layout.name, "random-7");
  EXPECT_EQ(cases[3].seed, 1);
  EXPECT_FALSE(cases[3].seed_offset);
  EXPECT_EQ(fsd::campaign::seed_column(cases[5]), "3");
}

TEST(ExpandCases, ALayoutMayHaveItsOwnMissionsAndSeeds) {
  const auto cases = cases_of(R"(layouts:
  - builtin: FSG19
    sensor_seeds: 1-8
  - handbook: true
    missions: [acceleration, skidpad]
  - generator: random
    seeds: 1-2
)");
  ASSERT_EQ(cases.size(), 8u + 2 + 2);
  EXPECT_EQ(cases[7].seed, 8);
  EXPECT_FALSE(cases[7].seed_offset);
  EXPECT_EQ(cases[8].mission, "acceleration");
  EXPECT_EQ(cases[9].mission, "skidpad");
  EXPECT_EQ(cases[9].id, "handbook_skidpad_s1");
  EXPECT_EQ(cases[11].id, "random-2_trackdrive_s2");  // the campaign's seeds: offset 0
  EXPECT_EQ(cases[11].seed_offset, 0);
}

TEST(ExpandCases, RefusesLayoutsThatDoNotSuitAMission) {
  auto spec = parse_campaign("layouts:\n  - builtin: FSG19\n  - handbook: true\nmissions: [acceleration, trackdrive]\n",
                             "/tmp/x.yaml");
  ASSERT_TRUE(spec);
  auto cases = expand_cases(*spec);
  ASSERT_FALSE(cases);
  EXPECT_EQ(cases.error().message(),
            "/tmp/x.yaml:3: layout 'handbook' does not suit the mission trackdrive (handbook layouts: acceleration and "
            "skidpad; generated: autocross and trackdrive)");
}

TEST(ExpandCases, RefusesSeedsBeyondFsdSimsRange) {
  auto spec = parse_campaign("layouts:\n  - generator: random\n    seeds: 2147483000\nsensor_seed_offsets: [0, 1000]\n",
                             "/tmp/x.yaml");
  ASSERT_TRUE(spec);
  auto cases = expand_cases(*spec);
  ASSERT_FALSE(cases);
  EXPECT_EQ(cases.error().message(),
            "/tmp/x.yaml:2: layout 'random-2147483000' with seed offset 1000 gives seed 2147484000, outside [0, 2^31)");
}

TEST(ExpandCases, RefusesSweepValuesThatWouldShareAFolder) {
  auto spec = parse_campaign("layouts:\n  - builtin: FSG19\nsweep:\n  config.a: [x/y, \"x y\"]\n", "/tmp/x.yaml");
  ASSERT_TRUE(spec);
  auto cases = expand_cases(*spec);
  ASSERT_FALSE(cases);
  EXPECT_NE(cases.error().message().find("cases 0 and 1 would share the id 'FSG19_trackdrive_s1_config.a=x_y'"),
            std::string::npos)
      << cases.error().message();
}

}  // namespace
