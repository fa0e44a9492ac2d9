// SPDX-License-Identifier: MIT
#include "fsd/campaign/prepared_case.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "campaign_test_util.hpp"
#include "data_path.hpp"
#include "fsd/campaign/campaign_file.hpp"
#include "fsd/campaign/case_hash.hpp"

namespace {

namespace fc = fsd::campaign;
using fsd::testing::TempDir;
using fsd::testing::write_file;

std::vector<fc::PreparedCase> prepared(const std::filesystem::path& file, const std::string& sim_hash = "sim-a") {
  auto spec = fc::load_campaign(file);
  EXPECT_TRUE(spec) << spec.error().message();
  auto cases = fc::expand_cases(*spec);
  EXPECT_TRUE(cases) << cases.error().message();
  auto pc = fc::prepare_cases(*cases, sim_hash);
  EXPECT_TRUE(pc) << pc.error().message();
  return pc ? *pc : std::vector<fc::PreparedCase>{};
}

TEST(Fnv1a64, MatchesThePublishedTestVectors) {
  // Reference values of the 64-bit FNV-1a hash (Fowler, Noll, Vo).
  EXPECT_EQ(fc::Fnv1a64().hex(), "cbf29ce484222325");
  EXPECT_EQ(fc::Fnv1a64().add("a").hex(), "af63dc4c8601ec8c");
  EXPECT_EQ(fc::Fnv1a64().add("foobar").hex(), "85944171f73967e8");
  EXPECT_NE(fc::Fnv1a64().field("ab").field("c").hex(), fc::Fnv1a64().field("a").field("bc").hex());
}

TEST(Fnv1a64, HashesAFileAsItsContent) {
  TempDir dir("hash_file");
  write_file(dir / "f.txt", "foobar");
  auto h = fc::file_hash(dir / "f.txt");
  ASSERT_TRUE(h);
  EXPECT_EQ(*h, "85944171f73967e8");
  EXPECT_FALSE(fc::file_hash(dir / "missing.txt"));
}

TEST(PreparedCase, TheHashFollowsEveryInputAndNothingElse) {
  TempDir dir("hash_inputs");
  const std::string track = fsd::testing::read_file(fsd::testing::data_path("tracks/eufs_sim/comp_2021.csv"));
  write_file(dir / "t.csv", track);
  write_file(dir / "p.yaml", "vehicle:\n  friction_scale: 0.6\n");
  const std::string campaign = "layouts:\n  - file: t.csv\nprofiles: [p.yaml]\nsensor_seeds: [1, 2]\n";
  write_file(dir / "c.yaml", campaign);
  const auto base = prepared(dir / "c.yaml");
  ASSERT_EQ(base.size(), 2u);
  EXPECT_EQ(base[0].hash.size(), 16u);
  EXPECT_NE(base[0].hash, base[1].hash);                      // the seed
  EXPECT_EQ(prepared(dir / "c.yaml")[0].hash, base[0].hash);  // deterministic
  EXPECT_NE(prepared(dir / "c.yaml", "sim-b")[0].hash, base[0].hash);  // the simulator binary
  // The same inputs from another folder (another checkout, another output folder): same hash.
  TempDir other("hash_inputs_other");
  write_file(other / "t.csv", track);
  write_file(other / "p.yaml", "vehicle:\n  friction_scale: 0.6\n");
  write_file(other / "c.yaml", campaign);
  EXPECT_EQ(prepared(other / "c.yaml")[0].hash, base[0].hash);
  write_file(dir / "p.yaml", "vehicle:\n  friction_scale: 0.7\n");  // the profile's content
  EXPECT_NE(prepared(dir / "c.yaml")[0].hash, base[0].hash);
  write_file(dir / "p.yaml", "vehicle:\n  friction_scale: 0.6\n");
  write_file(dir / "t.csv", track + "blue,40,40,0,0,0,0\n");  // the track's content
  EXPECT_NE(prepared(dir / "c.yaml")[0].hash, base[0].hash);
}

TEST(PreparedCase, ArgumentsAreFsdSimsCommandLine) {
  TempDir dir("args");
  write_file(dir / "c.yaml", "layouts:\n  - generator: random\n    seeds: 7\nsensor_seed_offsets: [0, 100]\n"
                             "sim:\n  laps: 2\n  driver: oracle\n  slam: off\n");
  const auto pc = prepared(dir / "c.yaml");
  ASSERT_EQ(pc.size(), 2u);
  using V = std::vector<std::string>;
  EXPECT_EQ(fc::fsd_sim_args(pc[0], "/out/x"), (V{"--mission", "trackdrive", "--track", "random", "--seed", "7", "--laps", "2",
                                                  "--driver", "oracle", "--slam", "off", "--out", "/out/x", "--quiet"}));
  // Another sensor seed on the same generated track: the classic family's layout 7.
  EXPECT_EQ(fc::fsd_sim_args(pc[1], "/out/y"),
            (V{"--mission", "trackdrive", "--track", "generated:classic:7", "--seed", "107", "--laps", "2", "--driver",
               "oracle", "--slam", "off", "--out", "/out/y", "--quiet"}));
}

TEST(PreparedCase, ATrackFamilyIsFsdSimsGeneratedArgumentAtAnySensorSeed) {
  TempDir dir("families");
  write_file(dir / "c.yaml", "layouts:\n  - generator: hairpins\n    seeds: 1000-1001\nsensor_seeds: 3\n");
  const auto pc = prepared(dir / "c.yaml");
  ASSERT_EQ(pc.size(), 2u);
  EXPECT_EQ(pc[1].c.layout.name, "hairpins-1001");  // fsd-sim's name of the layout
  using V = std::vector<std::string>;
  EXPECT_EQ(fc::fsd_sim_args(pc[1], "/o"),
            (V{"--mission", "trackdrive", "--track", "generated:hairpins:1001", "--seed", "3", "--out", "/o", "--quiet"}));
}

TEST(PreparedCase, ConfigSweepsWriteADerivedProfile) {
  TempDir dir("derived");
  write_file(dir / "p.yaml", "control:\n  horizon: 40\n  planned_steer_fraction: 1\nvehicle:\n  mass_kg: 230\n");
  write_file(dir / "c.yaml", "layouts:\n  - builtin: FSG19\nprofiles: [p.yaml]\n"
                             "sweep:\n  config.control.planned_steer_fraction: [0.9, 0.95]\n  config.sensors.gnss.rate_hz: [5]\n");
  const auto pc = prepared(dir / "c.yaml");
  ASSERT_EQ(pc.size(), 2u);
  ASSERT_TRUE(pc[1].derived_profile);
  const YAML::Node p = YAML::Load(*pc[1].derived_profile);
  EXPECT_EQ(p["control"]["planned_steer_fraction"].as<double>(), 0.95);
  EXPECT_EQ(p["control"]["horizon"].as<int>(), 40);  // the rest of the profile is kept
  EXPECT_EQ(p["vehicle"]["mass_kg"].as<double>(), 230.0);
  EXPECT_EQ(p["sensors"]["gnss"]["rate_hz"].as<double>(), 5.0);  // groups are created
  EXPECT_NE(pc[0].hash, pc[1].hash);
  const auto args = fc::fsd_sim_args(pc[1], "/out/z");
  const auto at = std::find(args.begin(), args.end(), "--config");
  ASSERT_NE(at, args.end());
  EXPECT_EQ(*(at + 1), "/out/z/profile.yaml");
}

TEST(PreparedCase, AProfileValueCannotReplaceAGroup) {
  auto bad = fc::profile_with("control:\n  horizon: 40\n", {{"control", "3"}});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message(), "config.control: the profile holds a group there, not a value");
  auto through = fc::profile_with("control: 3\n", {{"control.horizon", "40"}});
  ASSERT_FALSE(through);
  EXPECT_EQ(through.error().message(), "config.control.horizon: 'control' is a value in the profile, not a group");
  auto empty = fc::profile_with("", {{"a.b", "1"}});
  ASSERT_TRUE(empty);
  EXPECT_EQ(YAML::Load(*empty)["a"]["b"].as<int>(), 1);
}

}  // namespace
