// SPDX-License-Identifier: MIT
#include "fsd/campaign/campaign_file.hpp"

#include <gtest/gtest.h>

#include "campaign_test_util.hpp"
#include "data_path.hpp"

namespace {

using fsd::campaign::LayoutKind;
using fsd::campaign::load_campaign;
using fsd::campaign::parse_campaign;
using fsd::testing::data_path;
using fsd::testing::TempDir;
using fsd::testing::write_file;

std::string comp_2021() { return data_path("tracks/eufs_sim/comp_2021.csv").string(); }

// The error of a campaign text that must be refused.
std::string error_of(const std::string& yaml, const std::filesystem::path& where = "/tmp/c.yaml") {
  auto spec = parse_campaign(yaml, where);
  EXPECT_FALSE(spec) << "accepted:\n" << yaml;
  return spec ? std::string() : spec.error().message();
}

TEST(CampaignFile, ReadsEveryKindOfLayoutAndEveryKey) {
  TempDir dir("file_every_key");
  write_file(dir / "tracks/a_cones.csv", fsd::testing::read_file(comp_2021()));
  write_file(dir / "tracks/b.csv", fsd::testing::read_file(comp_2021()));
  write_file(dir / "profiles/wet.yaml", "vehicle:\n  friction_scale: 0.6\n");
  write_file(dir / "c.yaml", R"(name: every-key
description: one of each
missions: [trackdrive, autocross]
layouts:
  - file: tracks/b.csv
    name: bee
    seed: 7
  - glob: tracks/*_cones.csv
  - builtin: FSG19
  - generator: random
    seeds: [1-3, 10]
sensor_seed_offsets: [0, 100]
profiles: [profiles/wet.yaml]
sim:
  laps: 2
  driver: stack
sweep:
  perception: [sim]
  config.control.planned_steer_fraction: [0.9, 0.95]
criteria:
  max_doo: 1
  max_off_course: ~
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25
  max_mpc_restarts: 2
  max_map_rmse_m: 0.1
)");
  auto spec = load_campaign(dir / "c.yaml");
  ASSERT_TRUE(spec) << spec.error().message();
  EXPECT_EQ(spec->name, "every-key");
  EXPECT_EQ(spec->description, "one of each");
  EXPECT_EQ(spec->missions, (std::vector<std::string>{"trackdrive", "autocross"}));
  ASSERT_EQ(spec->layouts.size(), 7u);
  EXPECT_EQ(spec->layouts[0].name, "bee");
  EXPECT_EQ(spec->layouts[0].kind, LayoutKind::file);
  EXPECT_EQ(spec->layouts[0].file, dir / "tracks/b.csv");  // relative to the campaign file
  EXPECT_EQ(spec->layouts[0].seed, 7);
  EXPECT_EQ(spec->layouts[1].name, "a");  // the EPFL "_cones" suffix is not part of the name
  EXPECT_EQ(spec->layouts[1].seed, 1);
  EXPECT_EQ(spec->layouts[2].kind, LayoutKind::builtin);
  EXPECT_EQ(spec->layouts[2].source, "FSG19");
  const std::vector<std::int64_t> seeds{1, 2, 3, 10};
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_EQ(spec->layouts[3 + i].kind, LayoutKind::generator);
    EXPECT_EQ(spec->layouts[3 + i].source, "random");
    EXPECT_EQ(spec->layouts[3 + i].seed, seeds[i]);
    EXPECT_EQ(spec->layouts[3 + i].name, "random-" + std::to_string(seeds[i]));
    EXPECT_EQ(spec->layouts[3 + i].line, 10);
  }
  EXPECT_TRUE(spec->seeds.relative);
  EXPECT_EQ(spec->seeds.values, (std::vector<std::int64_t>{0, 100}));
  ASSERT_EQ(spec->profiles.size(), 1u);
  EXPECT_EQ(spec->profiles[0].name, "wet");
  ASSERT_EQ(spec->sim.size(), 2u);
  EXPECT_EQ(spec->sim[0].key, "laps");
  EXPECT_EQ(spec->sim[0].value, "2");
  ASSERT_EQ(spec->sweeps.size(), 2u);
  EXPECT_EQ(spec->sweeps[1].key, "config.control.planned_steer_fraction");
  EXPECT_EQ(spec->sweeps[1].values, (std::vector<std::string>{"0.9", "0.95"}));
  EXPECT_TRUE(spec->criteria.finished);
  EXPECT_EQ(spec->criteria.max_doo, 1);
  EXPECT_FALSE(spec->criteria.max_off_course);  // ~: no limit
  EXPECT_EQ(spec->criteria.max_lap1_ratio, 1.6);
  EXPECT_EQ(spec->criteria.max_mpc_restarts, 2);
  EXPECT_EQ(spec->criteria.max_map_rmse_m, 0.1);
}

TEST(CampaignFile, DefaultsAreTrackdriveAtEachLayoutsOwnSeedWithCleanRuns) {
  auto spec = parse_campaign("layouts:\n  - builtin: FSG19\n", "/tmp/defaults.yaml");
  ASSERT_TRUE(spec) << spec.error().message();
  EXPECT_EQ(spec->name, "defaults");
  EXPECT_EQ(spec->missions, std::vector<std::string>{"trackdrive"});
  EXPECT_TRUE(spec->seeds.relative);
  EXPECT_EQ(spec->seeds.values, std::vector<std::int64_t>{0});
  EXPECT_TRUE(spec->criteria.finished);
  EXPECT_EQ(spec->criteria.max_doo, 0);
  EXPECT_EQ(spec->criteria.max_off_course, 0);
  EXPECT_FALSE(spec->criteria.max_lap1_ratio);
}

TEST(CampaignFile, UnknownKeysAreNamedWithTheirLine) {
  EXPECT_EQ(error_of("name: x\nlayout:\n  - builtin: FSG19\n"),
            "/tmp/c.yaml:2: layout: unknown key (known here: name, description, mission, missions, layouts, sensor_seeds, "
            "sensor_seed_offsets, profiles, sim, sweep, criteria)");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\n    seeds: 3\n"),
            "/tmp/c.yaml:3: layouts[0].seeds: unknown key (known here: builtin, name, seed, missions, sensor_seeds, "
            "sensor_seed_offsets)");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\nsim:\n  lapz: 2\n"),
            "/tmp/c.yaml:4: sim.lapz: unknown key (known here: laps, driver, estimator, slam, perception, camera_scale, "
            "detector, model)");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\ncriteria:\n  max_dooo: 2\n").substr(0, 42),
            "/tmp/c.yaml:4: criteria.max_dooo: unknown ");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\nsweep:\n  speed: [1, 2]\n").substr(0, 52),
            "/tmp/c.yaml:4: sweep.speed: not an fsd-sim option (k");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\nname: a\nname: b\n"), "/tmp/c.yaml:4: campaign.name: given twice");
}

TEST(CampaignFile, MissingLayoutsAreNamedWithTheirLine) {
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\n  - file: nowhere/x.csv\n"),
            "/tmp/c.yaml:3: layouts[1].file: no such track file 'nowhere/x.csv' (/tmp/nowhere/x.csv)");
  EXPECT_EQ(error_of("layouts:\n  - glob: /nonexistent/*.csv\n"),
            "/tmp/c.yaml:2: layouts[0].glob: no file matches '/nonexistent/*.csv' (/nonexistent/*.csv)");
  EXPECT_EQ(error_of("layouts:\n  - builtin: Monza\n"),
            "/tmp/c.yaml:2: layouts[0].builtin: no built-in track 'Monza' (built in: FSG19, acceleration, skidpad)");
  EXPECT_EQ(error_of("layouts:\n  - generator: spiral\n    seeds: 1-3\n"),
            "/tmp/c.yaml:2: layouts[0].generator: unknown generator family 'spiral' (known: random, classic, wide, "
            "sparse, hairpins, timing_ahead, stray_cones, shuffled, mixed)");
  EXPECT_EQ(error_of("layouts:\n  - generator: random\n"),
            "/tmp/c.yaml:2: layouts[0]: a generator needs seeds: (track seeds, e.g. 1-20)");
  EXPECT_EQ(error_of("missions: [trackdrive]\n"), "/tmp/c.yaml:1: layouts: expected a non-empty list of layouts");
}

TEST(CampaignFile, ATrackFileThatDoesNotParseIsRefusedWithTheReadersMessage) {
  TempDir dir("file_broken_track");
  write_file(dir / "broken.csv", "tag,x,y,direction,x_variance,y_variance,xy_covariance\nblue,1,oops,0,0,0,0\n");
  write_file(dir / "c.yaml", "layouts:\n  - file: broken.csv\n");
  auto spec = load_campaign(dir / "c.yaml");
  ASSERT_FALSE(spec);
  const std::string prefix = (dir / "c.yaml").string() + ":2: layouts[0].file: " + (dir / "broken.csv").string() + ":2:";
  EXPECT_EQ(spec.error().message().substr(0, prefix.size()), prefix) << spec.error().message();
}

TEST(CampaignFile, InvalidValuesAreNamedWithTheirLine) {
  const std::string l = "layouts:\n  - builtin: FSG19\n";
  EXPECT_EQ(error_of(l + "sim:\n  laps: 0\n"), "/tmp/c.yaml:4: sim.laps: expected an integer in [1, 1000], got '0'");
  EXPECT_EQ(error_of(l + "sim:\n  driver: human\n"), "/tmp/c.yaml:4: sim.driver: expected stack, oracle or mpc, got 'human'");
  EXPECT_EQ(error_of(l + "sim:\n  camera_scale: 2\n"), "/tmp/c.yaml:4: sim.camera_scale: expected a number in [0.1, 1], got '2'");
  EXPECT_EQ(error_of(l + "sweep:\n  laps: [1, x]\n"), "/tmp/c.yaml:4: sweep.laps: expected an integer in [1, 1000], got 'x'");
  EXPECT_EQ(error_of(l + "sweep:\n  laps: [1, 1]\n"), "/tmp/c.yaml:4: sweep.laps: the value '1' is listed twice");
  EXPECT_EQ(error_of(l + "sweep:\n  laps: []\n"), "/tmp/c.yaml:4: sweep.laps: expected a non-empty list of values");
  EXPECT_EQ(error_of(l + "sim:\n  laps: 2\nsweep:\n  laps: [1, 2]\n"),
            "/tmp/c.yaml:6: sweep.laps: is set in sim: too; sweep it or set it, not both");
  EXPECT_EQ(error_of(l + "sweep:\n  config..x: [1]\n"), "/tmp/c.yaml:4: sweep.config..x: expected config.<key>[.<key>...]");
  EXPECT_EQ(error_of(l + "sensor_seeds: 5-2\n"),
            "/tmp/c.yaml:3: sensor_seeds: the seeds '5-2' must lie in [0, 2147483647] with A <= B");
  EXPECT_EQ(error_of(l + "sensor_seeds: [1, 2-4, 3]\n"), "/tmp/c.yaml:3: sensor_seeds[2]: the seed 3 is listed twice");
  EXPECT_EQ(error_of(l + "sensor_seeds: -1\n"),
            "/tmp/c.yaml:3: sensor_seeds: the seeds '-1' must lie in [0, 2147483647] with A <= B");
  EXPECT_EQ(error_of(l + "sensor_seeds: 1\nsensor_seed_offsets: 0\n"),
            "/tmp/c.yaml:4: sensor_seed_offsets: give sensor_seeds: or sensor_seed_offsets:, not both");
  EXPECT_EQ(error_of(l + "mission: drag\n"),
            "/tmp/c.yaml:3: mission: unknown mission 'drag' (acceleration, skidpad, autocross, trackdrive)");
  EXPECT_EQ(error_of(l + "criteria:\n  max_doo: -1\n"), "/tmp/c.yaml:4: criteria.max_doo: expected an integer in [0, 1000000], got '-1'");
  EXPECT_EQ(error_of(l + "criteria:\n  max_lap_ratio: 0\n"),
            "/tmp/c.yaml:4: criteria: max_lap1_ratio and max_lap_ratio are ratios to the QSS bound > 0");
  EXPECT_EQ(error_of(l + "criteria:\n  finished: maybe\n"), "/tmp/c.yaml:4: criteria.finished: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of(l + "profiles: [nowhere.yaml]\n"),
            "/tmp/c.yaml:3: profiles[0]: cannot read simulator profile 'nowhere.yaml' (/tmp/nowhere.yaml)");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\n  - builtin: FSG19\n"),
            "/tmp/c.yaml:3: layouts: the name 'FSG19' is used twice (lines 2 and 3): give one a name:");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\n    name: a/b\n"),
            "/tmp/c.yaml:3: layouts[0].name: use letters, digits and . _ + - only, got 'a/b'");
  EXPECT_EQ(error_of("layouts:\n  - handbook: false\n"), "/tmp/c.yaml:2: layouts[0].handbook: only 'handbook: true' means something");
  EXPECT_EQ(error_of("layouts:\n  - builtin: FSG19\n    file: x.csv\n"),
            "/tmp/c.yaml:2: layouts[0]: give exactly one of file, glob, builtin, generator, handbook");
}

TEST(CampaignFile, MalformedYamlIsAParseErrorWithItsLine) {
  auto spec = parse_campaign("layouts:\n  - builtin: FSG19\n sim: [\n", "/tmp/c.yaml");
  ASSERT_FALSE(spec);
  EXPECT_EQ(spec.error().code(), fsd::StatusCode::parse_error);
  EXPECT_EQ(spec.error().message().substr(0, 13), "/tmp/c.yaml:3") << spec.error().message();
  auto missing = load_campaign("/nonexistent/c.yaml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message(), "/nonexistent/c.yaml: cannot open the campaign file");
}

TEST(CampaignFile, EveryCampaignInTheRepositoryReads) {
  const auto dir = std::filesystem::path(fsd::testing::source_dir()) / "campaigns";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    auto spec = load_campaign(e.path());
    EXPECT_TRUE(spec) << spec.error().message();
    ++n;
  }
  EXPECT_GE(n, 5);
}

}  // namespace
