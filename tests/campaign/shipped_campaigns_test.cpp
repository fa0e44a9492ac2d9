// SPDX-License-Identifier: MIT
// Every campaign file shipped in campaigns/ prepares its cases, and the simulator profile
// each case runs with (the profile file, or the one its config.* sweep derives) is one
// fsd-sim --config accepts: a key the simulator refuses would stop the campaign at its
// first case, after the user has started it.
#include <gtest/gtest.h>

#include <filesystem>

#include "data_path.hpp"
#include "fsd/campaign/campaign_file.hpp"
#include "fsd/campaign/case.hpp"
#include "fsd/campaign/prepared_case.hpp"
#include "fsd/closed_loop/sim_config.hpp"

namespace {

namespace fc = fsd::campaign;

TEST(ShippedCampaigns, EveryCaseRunsWithAProfileTheSimulatorAccepts) {
  const auto dir = std::filesystem::path(fsd::testing::source_dir()) / "campaigns";
  std::size_t files = 0, profiles_checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const auto name = entry.path().filename().string();
    const auto spec = fc::load_campaign(entry.path());
    ASSERT_TRUE(spec.has_value()) << name << ": " << spec.error().message();
    const auto cases = fc::expand_cases(*spec);
    ASSERT_TRUE(cases.has_value()) << name << ": " << cases.error().message();
    const auto prepared = fc::prepare_cases(*cases, "any-simulator");
    ASSERT_TRUE(prepared.has_value()) << name << ": " << prepared.error().message();
    for (const fc::PreparedCase& pc : *prepared) {
      if (pc.derived_profile) {
        const auto c = fsd::closed_loop::parse_sim_config(*pc.derived_profile, name);
        EXPECT_TRUE(c.has_value()) << name << ", case " << pc.c.id << ": " << c.error().message();
        ++profiles_checked;
      } else if (pc.c.profile) {
        const auto c = fsd::closed_loop::load_sim_config(pc.c.profile->file);
        EXPECT_TRUE(c.has_value()) << name << ", case " << pc.c.id << ": " << c.error().message();
        ++profiles_checked;
      }
    }
  }
  EXPECT_GE(files, 10u) << "campaigns/ should hold the shipped campaign files";
  EXPECT_GT(profiles_checked, 0u) << "no shipped campaign uses a profile: the test checks nothing";
}

}  // namespace
