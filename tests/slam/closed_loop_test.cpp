// SPDX-License-Identifier: MIT
// FastSLAM in closed loop: the simulator's cone detector and the vehicle EKF
// feed the filter (fsd/closed_loop/slam_driver.hpp) while the oracle drives; lap 1
// maps, then the map is frozen and the filter localises. Figures are printed
// for docs/slam.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "data_path.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/sim.hpp"
#include "fsd/closed_loop/slam_driver.hpp"

namespace {

struct Outcome {
  fsd::sim::RunResult run;
  fsd::closed_loop::SlamErrors err;
  double p95 = 0, median_loc = 0;
  std::size_t touching = 0;  ///< true cones within kTouchingM of another (a layout's doubled cone)
};

// Two cones whose bases nearly touch are one landmark at the detector's noise: the map may
// hold them as one cone, which the score counts as a missed cone.
constexpr double kTouchingM = 0.3;

std::size_t touching_cones(const std::vector<fsd::sim::WorldCone>& cones) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < cones.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if ((cones[i].position - cones[j].position).norm() < kTouchingM) {
        ++n;
        break;
      }
  return n;
}

Outcome drive(const fsd::Track& track, int laps, std::uint64_t seed, bool use_gnss = true, std::size_t particles = 60) {
  fsd::sim::RunOptions opt;
  opt.laps = laps;
  opt.seed = seed;
  auto sc = fsd::sim::make_scenario(track, fsd::sim::Discipline::trackdrive, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  auto oracle = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle).value();
  fsd::closed_loop::SimSlamOptions so;
  so.filter.particles = particles;
  so.filter.seed = seed;
  so.use_gnss_pose = use_gnss;
  so.freeze_after_m = sc->path->length_m() + 5.0;  // lap 1 (the car starts just behind the line)
  fsd::closed_loop::SlamDriver<fsd::sim::OracleDriver> driver(oracle, sc->track, opt.sensors, so);
  Outcome o;
  o.run = fsd::sim::run(*sc, driver, opt);
  o.err = driver.finish();
  o.touching = touching_cones(driver.truth_cones());
  o.p95 = fsd::closed_loop::SlamErrors::percentile(o.err.all_pose_errors(), 0.95);
  o.median_loc = fsd::closed_loop::SlamErrors::percentile(o.err.pose_errors_localisation_m, 0.5);
  double v_sum = 0;
  for (const auto& row : o.run.log) v_sum += row.vx_mps;
  const double v_mean = o.run.log.empty() ? 0.0 : v_sum / static_cast<double>(o.run.log.size());
  const auto& m = o.err.map_at_freeze;
  std::printf("  %s%s (mean %.1f km/h): map RMSE %.3f m, pose p95 %.3f m, localisation median %.3f m, mapped %zu of %zu, "
              "duplicates %zu, missed %zu, false %zu, mis-association %.3f %% (%zu), resets %zu\n",
              track.name.c_str(), use_gnss ? "" : " (no GNSS)", 3.6 * v_mean, m.rmse_m, o.p95, o.median_loc, m.mapped,
              driver.truth_cones().size(), m.duplicates, m.missed, m.false_cones, 100 * o.err.mis_association_rate(),
              o.err.associations, o.err.resets);
  return o;
}

void expect_issue_figures(const Outcome& o, const std::string& what) {
  EXPECT_TRUE(o.run.finished) << what << ": " << o.run.dnf_reason;
  EXPECT_TRUE(o.err.frozen) << what;
  EXPECT_LE(o.err.map_at_freeze.rmse_m, 0.15) << what;
  EXPECT_LE(o.p95, 0.2) << what;
  EXPECT_EQ(o.err.map_at_freeze.duplicates, 0u) << what;
  EXPECT_LE(o.err.map_at_freeze.missed, o.touching) << what;
  EXPECT_LE(o.err.mis_association_rate(), 0.01) << what;
  EXPECT_LE(o.median_loc, 0.1) << what;
}

TEST(SlamClosedLoop, Fsg19) {
  const auto track = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(track);
  expect_issue_figures(drive(*track, 2, 3), "FSG19");
}

TEST(SlamClosedLoop, EufsComp2021) {
  const auto track = fsd::io::read_track(fsd::testing::data_path("tracks/eufs_sim/comp_2021.csv"));
  ASSERT_TRUE(track) << track.error().message();
  expect_issue_figures(drive(*track, 2, 4), "comp_2021");
}

TEST(SlamClosedLoop, GeneratedTracks) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto track = fsd::sim::generate_track(seed);
    ASSERT_TRUE(track);
    expect_issue_figures(drive(*track, 2, seed), "generated seed " + std::to_string(seed));
  }
}

TEST(SlamClosedLoop, Fsg19WithoutGnssPoseWeights) {
  // Pure SLAM on the EKF's velocities (no w_p): printed for docs/slam.md; the
  // map drifts with the integrated velocity error, so only sanity is asserted.
  const auto track = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(track);
  const Outcome o = drive(*track, 2, 3, false);
  EXPECT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_EQ(o.err.resets, 0u);
  EXPECT_GT(o.err.map_at_freeze.mapped, 100u);
}

}  // namespace
