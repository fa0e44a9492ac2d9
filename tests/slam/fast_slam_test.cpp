// SPDX-License-Identifier: MIT
#include "fsd/slam/fast_slam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "alloc_counter.hpp"
#include "synthetic_world.hpp"

namespace {
using namespace fsd::slam;
using slam_test::make_filter;
using slam_test::World;

FastSlamOptions quiet(std::size_t n = 1) {
  FastSlamOptions o;
  o.particles = n;
  o.position_noise_m_per_sqrt_s = o.position_noise_per_speed_per_sqrt_s = 0.0;
  o.yaw_noise_rad_per_sqrt_s = o.yaw_noise_per_yaw_rate_per_sqrt_s = 0.0;
  return o;
}

ConeObservation obs(double x, double y, double sigma) {
  ConeObservation o;
  o.position_m = {x, y};
  o.covariance_m2 = Eigen::Matrix2d::Identity() * sigma * sigma;
  return o;
}

std::vector<fsd::Coned> one_cone(double x, double y) {
  fsd::Coned c;
  c.position = {x, y};
  return {c};
}

TEST(FastSlam, InvalidOptionsAreAnErrorNamingTheField) {
  // Each impossible value is refused by create() with a message naming its field: no
  // filter runs on other options than the ones given.
  auto expect_refused = [](FastSlamOptions o, const char* field) {
    const auto f = FastSlam::create(o);
    ASSERT_FALSE(f) << field;
    EXPECT_EQ(f.error().code(), fsd::StatusCode::invalid_argument) << field;
    EXPECT_NE(f.error().message().find(field), std::string::npos) << f.error().message();
  };
  FastSlamOptions o;
  o.gate_chi2 = -1;
  expect_refused(o, "gate_chi2");
  o = {};
  o.particles = 0;
  expect_refused(o, "particles");
  o = {};
  o.min_quality = std::nan("");
  expect_refused(o, "min_quality");
  o = {};
  o.w_nc = 0.0;
  expect_refused(o, "w_nc");
  o = {};
  o.cell_size_m = 0.1;
  expect_refused(o, "cell_size_m");
  EXPECT_TRUE(FastSlam::create(FastSlamOptions{}));  // the defaults are valid
  FastSlam g = make_filter(quiet());
  EXPECT_EQ(g.reset({0, std::nan(""), 0}).code(), fsd::StatusCode::invalid_argument);
  EXPECT_EQ(g.predict(-0.1, 1, 0, 0), fsd::StatusCode::invalid_argument);
  EXPECT_EQ(g.predict(0.1, std::nan(""), 0, 0), fsd::StatusCode::invalid_argument);
}

TEST(FastSlam, EmptyMapAndEmptyObservations) {
  FastSlam f = make_filter(quiet(20));
  ASSERT_TRUE(f.reset({1, 2, 0.3}).ok());
  const auto r = f.update({});
  EXPECT_EQ(r.status, fsd::StatusCode::ok);
  EXPECT_EQ(f.best_map_size(), 0u);
  EXPECT_NEAR(r.n_eff, 20.0, 1e-9);
  EXPECT_FALSE(r.weights_reset);
  const std::vector<ConeObservation> z{obs(5, 0, 0.1)};
  const auto r2 = f.update(z);
  EXPECT_EQ(r2.new_cones, 1u);
  EXPECT_EQ(f.best_map_size(), 1u);
  const auto e = f.mean_pose();
  EXPECT_NEAR(e.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(e.pose.yaw, 0.3, 1e-12);
}

TEST(FastSlam, MotionNoiseScaleWidensTheSpreadByExactlyThatFactor) {
  // Same seed, same draws: every particle's offset from the noiseless motion is k times
  // as large, so the pose covariance grows by k^2 (the mean's offset by k).
  auto spread = [](double k, double* mean_dx) {
    FastSlamOptions o = quiet(50);
    o.position_noise_m_per_sqrt_s = 0.01;
    o.yaw_noise_rad_per_sqrt_s = 0.003;
    FastSlam f = make_filter(o);
    EXPECT_TRUE(f.reset({0, 0, 0}).ok());
    f.set_motion_noise_scale(k);
    EXPECT_EQ(f.predict(1.0, 2.0, 0.0, 0.0), fsd::StatusCode::ok);
    const auto e = f.mean_pose();
    *mean_dx = e.pose.x - 2.0;
    return e.covariance;
  };
  double m1 = 0, m10 = 0, m_bad = 0;
  const Eigen::Matrix3d c1 = spread(1.0, &m1), c10 = spread(10.0, &m10);
  ASSERT_GT(c1(0, 0), 0.0);
  EXPECT_NEAR(c10(0, 0) / c1(0, 0), 100.0, 1e-6);
  EXPECT_NEAR(c10(2, 2) / c1(2, 2), 100.0, 1e-6);
  EXPECT_NEAR(m10, 10.0 * m1, 1e-9);
  // Below 1 (and NaN) is 1: never narrower than the tuned noise.
  const Eigen::Matrix3d c_bad = spread(std::nan(""), &m_bad);
  EXPECT_NEAR(c_bad(0, 0), c1(0, 0), 1e-15);
  FastSlam f = make_filter(quiet(5));
  f.set_motion_noise_scale(0.2);
  EXPECT_EQ(f.motion_noise_scale(), 1.0);
}

TEST(FastSlam, ObservationTenSigmaFromEveryConeIsANewCone) {
  FastSlam f = make_filter(quiet());
  ASSERT_TRUE(f.reset({}).ok());
  ASSERT_TRUE(f.seed_map(one_cone(5.0, 0.0), 0.05).ok());
  // Summed sigma sqrt(0.05^2 + 0.05^2 + floor) ~ 0.0714 m; 10 sigma is inside
  // the Euclidean gate (1.5 m) but far outside the chi2 gate.
  const double sigma_sum = std::sqrt(2 * 0.05 * 0.05 + 2 * 1e-4);
  const std::vector<ConeObservation> z{obs(5.0 + 10 * sigma_sum, 0.0, 0.05)};
  const auto r = f.update(z);
  EXPECT_EQ(r.matched, 0u);
  EXPECT_EQ(r.new_cones, 1u);
  EXPECT_EQ(f.best_map_size(), 2u);
  // 2 sigma away: matched, the cone moves towards the observation by about half.
  FastSlam g = make_filter(quiet());
  ASSERT_TRUE(g.reset({}).ok());
  ASSERT_TRUE(g.seed_map(one_cone(5.0, 0.0), 0.05).ok());
  const std::vector<ConeObservation> z2{obs(5.0 + 2 * sigma_sum, 0.0, 0.05)};
  EXPECT_EQ(g.update(z2).matched, 1u);
  ASSERT_EQ(g.best_map_size(), 1u);
  g.for_each_best_landmark([&](const Landmark& l) {
    EXPECT_NEAR(l.mean.x(), 5.0 + sigma_sum, 0.01);
    EXPECT_EQ(l.n_seen, 2);
    EXPECT_LT(l.covariance(0, 0), 0.05 * 0.05);
  });
}

TEST(FastSlam, ZeroAndHugeCovariancesNeitherCrashNorFalseMatch) {
  FastSlamOptions o = quiet();
  o.delete_low_quality = false;  // the empty updates below would judge the cones
  FastSlam f = make_filter(o);
  ASSERT_TRUE(f.reset({}).ok());
  ASSERT_TRUE(f.seed_map(one_cone(5.0, 0.0), 1e-6).ok());
  // Zero covariance 0.3 m away: floored variances make it 20+ sigma: a new cone, finite.
  std::vector<ConeObservation> z{obs(5.3, 0.0, 0.0)};
  auto r = f.update(z);
  EXPECT_EQ(r.matched, 0u);
  EXPECT_EQ(r.invalid_observations, 0u);
  // Zero covariance on the cone itself: a match, and the cone stays finite.
  z = {obs(5.0, 0.0, 0.0)};
  r = f.update(z);
  EXPECT_EQ(r.matched, 1u);
  // Huge covariance would be "inside the gate" of everything: rejected, counted.
  z = {obs(5.0, 0.5, 1e6)};
  r = f.update(z);
  EXPECT_EQ(r.invalid_observations, 1u);
  EXPECT_EQ(r.observations_used, 0u);
  // Non-finite and indefinite inputs too.
  ConeObservation bad = obs(std::nan(""), 0, 0.1);
  ConeObservation neg = obs(3, 0, 0.1);
  neg.covariance_m2(0, 0) = -1.0;
  z = {bad, neg};
  r = f.update(z);
  EXPECT_EQ(r.invalid_observations, 2u);
  EXPECT_EQ(f.best_map_size(), 2u);
  f.for_each_best_landmark([](const Landmark& l) {
    EXPECT_TRUE(l.mean.allFinite());
    EXPECT_TRUE(l.covariance.allFinite());
  });
  EXPECT_TRUE(std::isfinite(f.mean_pose().pose.x));
}

TEST(FastSlam, DegenerateWeightsResetWithAFlagNeverNaN) {
  FastSlam f = make_filter(quiet(10));
  ASSERT_TRUE(f.reset({}).ok());
  for (std::size_t i = 0; i < 10; ++i) f.debug_set_log_weight(i, -std::numeric_limits<double>::infinity());
  auto r = f.update({});
  EXPECT_TRUE(r.weights_reset);
  EXPECT_NEAR(r.n_eff, 10.0, 1e-9);
  f.debug_set_log_weight(4, std::nan(""));
  r = f.update({});
  EXPECT_TRUE(r.weights_reset);
  for (double w : f.weights()) EXPECT_DOUBLE_EQ(w, 0.1);
  EXPECT_TRUE(std::isfinite(f.mean_pose().pose.x));
  r = f.update({});
  EXPECT_FALSE(r.weights_reset);
}

TEST(FastSlam, OneGoodParticleDominatesAndResampling) {
  FastSlamOptions o = quiet(50);
  o.exploration_fraction = 0.0;
  FastSlam f = make_filter(o);
  ASSERT_TRUE(f.reset({0, 0, 0}, 0.5, 0.0).ok());
  ASSERT_TRUE(f.seed_map(one_cone(5, 0), 0.02).ok());
  std::vector<ConeObservation> z{obs(5, 0, 0.02)};
  const auto r = f.update(z);
  EXPECT_TRUE(r.resampled);
  EXPECT_LT(r.n_eff, 25.0);
  // Particle 0 sits exactly on the truth: the best and its copies survive.
  EXPECT_NEAR(f.best_pose().x, 0.0, 1e-12);
  EXPECT_NEAR(f.best_pose().y, 0.0, 1e-12);
}

struct MappingRun {
  double mis_association = 0;
  std::size_t associations = 0;
  double map_rmse = 0;
  std::size_t duplicates = 0, missed = 0;
  double max_pose_error = 0;
};

/// Maps the synthetic loop for `laps`, scoring the best particle's associations.
template <typename Slam>
MappingRun map_loop(Slam& f, const World& w, double laps, std::uint64_t seed, double gnss_sigma_m = 0.0) {
  SlamRandom rng(seed);
  EXPECT_TRUE(f.reset(w.pose_at(0)).ok());
  f.reserve_map(2 * w.cones.size());
  const double v = 8.0, dt = 0.05;
  std::map<std::uint32_t, int> tag_truth;  // birth tag -> true cone
  std::map<std::uint32_t, std::vector<int>> truth_of_update;
  std::size_t wrong = 0, total = 0;
  MappingRun out;
  fsd::Pose2d prev = w.pose_at(0);
  for (double d = v * dt; d < laps * w.length; d += v * dt) {
    const fsd::Pose2d t = w.pose_at(d);
    const double r = fsd::angle_diff(t.yaw, prev.yaw) / dt;
    const double vn = 1.0 + rng.normal(0.01);  // odometry scale noise
    (void)f.predict(dt, v * vn, rng.normal(0.02), r + rng.normal(0.005));
    prev = t;
    const auto z = slam_test::observe(w.cones, w.colors, t, rng);
    const auto zs = slam_test::strip(z);
    // w_p: a GNSS pose every other update (paper: when GPS is available).
    if (gnss_sigma_m > 0.0 && f.update_count() % 2 == 0)
      (void)f.update_gnss({t.x + rng.normal(gnss_sigma_m), t.y + rng.normal(gnss_sigma_m), t.yaw + rng.normal(0.01)},
                          gnss_sigma_m, 0.01);
    const auto res = f.update(zs);
    const auto a = f.best_associations();
    const std::uint32_t upd = f.update_count();
    for (std::size_t j = 0; j < z.size() && j < a.size(); ++j) {
      if (a[j] == Slam::kNoAssociation) continue;
      if (a[j] == Slam::birth_tag(upd, j)) {
        tag_truth[a[j]] = z[j].true_index;
        continue;
      }
      // An old tag: its birth observation must be the same true cone.
      const std::uint32_t bu = a[j] / Slam::kMaxObservations, bj = a[j] % Slam::kMaxObservations;
      const auto it = truth_of_update.find(bu);
      if (it == truth_of_update.end() || bj >= it->second.size()) continue;
      ++total;
      if (it->second[bj] != z[j].true_index) ++wrong;
    }
    std::vector<int> truths;
    for (const auto& x : z) truths.push_back(x.true_index);
    truth_of_update[upd] = truths;
    const fsd::Pose2d b = f.best_pose();
    out.max_pose_error = std::max(out.max_pose_error, std::hypot(b.x - t.x, b.y - t.y));
    (void)res;
  }
  out.associations = total;
  out.mis_association = total ? static_cast<double>(wrong) / total : 1.0;
  // Map quality against the truth.
  std::vector<fsd::Coned> map;
  f.copy_best_map(map);
  double se = 0;
  std::vector<int> hit(w.cones.size(), 0);
  for (const auto& c : map) {
    double best = 1e9;
    std::size_t bi = 0;
    for (std::size_t i = 0; i < w.cones.size(); ++i) {
      const double dd = (w.cones[i] - c.position).norm();
      if (dd < best) best = dd, bi = i;
    }
    se += best * best;
    ++hit[bi];
  }
  out.map_rmse = map.empty() ? 1e9 : std::sqrt(se / map.size());
  for (int h : hit) {
    if (h == 0) ++out.missed;
    if (h > 1) out.duplicates += h - 1;
  }
  return out;
}

TEST(FastSlam, MisAssociationBelowOnePercentOnASimulatedTrack) {
  const World w = World::loop();
  FastSlamOptions o;
  o.particles = 50;
  FastSlam f = make_filter(o);
  const MappingRun r = map_loop(f, w, 1.2, 11, 0.05);
  std::printf("  synthetic loop %.0f m, %zu cones: %zu associations, mis-association %.3f %%, map RMSE %.3f m, "
              "duplicates %zu, missed %zu, max pose error %.3f m\n",
              w.length, w.cones.size(), r.associations, 100 * r.mis_association, r.map_rmse, r.duplicates, r.missed,
              r.max_pose_error);
  EXPECT_GT(r.associations, 2000u);
  EXPECT_LE(r.mis_association, 0.01);
  EXPECT_LE(r.map_rmse, 0.15);
  EXPECT_EQ(r.duplicates, 0u);
  EXPECT_EQ(r.missed, 0u);
}

// A cone grid, one exact particle, no observation: every cone in the sensor
// region (range and bearing, checked here with atan2) gets one miss, no other
// cone does, for headings and fields of view on every side. The naive map (no
// cell capacity) takes a dense grid; the shared one at most 4 cones a cell.
template <typename Slam>
void check_negative_evidence(double spacing, int half, int min_checked) {
  std::vector<fsd::Coned> grid;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j) {
      fsd::Coned c;
      c.position = {spacing * i + 0.013 * j, spacing * j - 0.011 * i};
      grid.push_back(c);
    }
  const double pi = std::numbers::pi;
  for (double fov_deg : {110.0, 250.0, 360.0})
    for (double yaw : {0.0, 0.7, pi / 2, 2.5, pi, -2.2, -pi / 2, -0.3}) {
      FastSlamOptions o = quiet();
      o.sensor_fov_rad = fov_deg * pi / 180.0;
      o.delete_low_quality = false;
      Slam f = make_filter<Slam>(o);
      f.reserve_map(grid.size() + 64);
      const fsd::Pose2d pose{0.4, -0.2, yaw};
      ASSERT_TRUE(f.reset(pose, 0.0, 0.0).ok());
      ASSERT_TRUE(f.seed_map(grid, 0.05).ok());
      ASSERT_EQ(f.best_map_size(), grid.size());
      (void)f.update({});
      int checked = 0, missed = 0;
      f.for_each_best_landmark([&](const Landmark& l) {
        const Eigen::Vector2d v = pose.inverse_transform(l.mean);
        const double d = v.norm(), bearing = std::abs(std::atan2(v.y(), v.x()));
        const double h = 0.5 * o.sensor_fov_rad;
        if (std::abs(d - o.sensor_min_range_m) < 1e-6 || std::abs(d - o.sensor_max_range_m) < 1e-6 ||
            std::abs(bearing - h) < 1e-6)
          return;  // on the border: either answer is right
        const bool inside = d >= o.sensor_min_range_m && d <= o.sensor_max_range_m && bearing <= h;
        EXPECT_EQ(l.n_missed, inside ? 1 : 0) << "fov " << fov_deg << " yaw " << yaw << " at " << l.mean.transpose();
        ++checked;
        missed += l.n_missed;
      });
      EXPECT_GE(checked, min_checked);
      EXPECT_GT(missed, 10);
    }
}

TEST(FastSlam, NegativeEvidenceCoversExactlyTheSensorSector) {
  check_negative_evidence<FastSlam>(2.05, 6, 160);
  check_negative_evidence<NaiveFastSlam>(0.5, 26, 2700);
}

TEST(FastSlam, NaiveMapGivesTheSameFilter) {
  // Same seed, same decisions: the storage must not change the result (with
  // maximum likelihood; the sampled choice depends on the candidates' order,
  // which differs between the grid and the vector).
  const World w = World::loop();
  FastSlamOptions o;
  o.particles = 20;
  o.association = AssociationMode::maximum_likelihood;
  FastSlam a = make_filter(o);
  NaiveFastSlam b = make_filter<NaiveFastSlam>(o);
  const MappingRun ra = map_loop(a, w, 0.3, 5);
  const MappingRun rb = map_loop(b, w, 0.3, 5);
  EXPECT_NEAR(ra.map_rmse, rb.map_rmse, 1e-9);
  EXPECT_NEAR(a.best_pose().x, b.best_pose().x, 1e-9);
  EXPECT_EQ(a.best_map_size(), b.best_map_size());
}

TEST(FastSlam, DeterministicForAFixedSeed) {
  const World w = World::loop();
  FastSlamOptions o;
  o.particles = 30;
  FastSlam a = make_filter(o), b = make_filter(o);
  (void)map_loop(a, w, 0.2, 9);
  (void)map_loop(b, w, 0.2, 9);
  EXPECT_EQ(a.best_pose().x, b.best_pose().x);
  EXPECT_EQ(a.best_pose().yaw, b.best_pose().yaw);
  EXPECT_EQ(a.best_map_size(), b.best_map_size());
}

TEST(FastSlam, SteadyStateUpdateAllocatesNothing) {
  const World w = World::loop();
  FastSlamOptions o;
  o.particles = 100;
  FastSlam f = make_filter(o);
  ASSERT_TRUE(f.reset(w.pose_at(0)).ok());
  f.reserve_map(4 * w.cones.size());
  SlamRandom rng(2);
  const double v = 8.0, dt = 0.05;
  auto drive = [&](double from, double to) {
    std::vector<ConeObservation> zs;
    zs.reserve(64);
    fsd::Pose2d prev = w.pose_at(from);
    for (double d = from + v * dt; d < to; d += v * dt) {
      const fsd::Pose2d t = w.pose_at(d);
      (void)f.predict(dt, v, 0.0, fsd::angle_diff(t.yaw, prev.yaw) / dt);
      prev = t;
      const auto z = slam_test::observe(w.cones, w.colors, t, rng);
      zs.clear();
      for (const auto& x : z) zs.push_back(x.obs);
      fsd::testing::AllocationCounter count;  // observation generation is outside
      (void)f.predict(0.0, v, 0.0, 0.0);
      (void)f.update(zs);
      if (from > 0.0) {
        EXPECT_EQ(count.count(), 0u) << "at " << d;
      }
    }
  };
  drive(0.0, 1.3 * w.length);  // lap 1 plus: the pools reach their working size
  drive(1.3 * w.length, 1.6 * w.length);
}

}  // namespace
