// SPDX-License-Identifier: MIT
// Cone detector simulator: FOV and range limits (vs an independent brute force),
// noise sigma vs range and covariance consistency, colour confusion, misses,
// false positives, occlusion, determinism, validation, zero allocations.
#include "fsd/sim/cone_detector_sim.hpp"

#include <gtest/gtest.h>

#include "noise_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/io/track_io.hpp"

namespace fsd::sim {
namespace {

using fsd::testing::Moments;
/// A world cone with the base radius of its class.
WorldCone wc(const Eigen::Vector2d& p, ConeColor c) {
  return {p, c == ConeColor::orange_big ? kBigConeBaseRadius_m : kSmallConeBaseRadius_m, c};
}

/// Detector options with every random effect switched off.
ConeDetectorSimOptions ideal_options() {
  ConeDetectorSimOptions o;
  o.near_camera.miss_probability = 0.0;
  o.stereo_camera.miss_probability = 0.0;
  o.color_unknown_probability = 0.0;
  o.color_confusion_probability = 0.0;
  o.false_positive_mean_per_frame = 0.0;
  o.occlusion = false;
  return o;
}

TruthSample truth_at(double t, Pose2d pose) {
  TruthSample s;
  s.t_s = t;
  s.pose = pose;
  s.velocity_mps = Eigen::Vector2d(10.0, 0.0);
  return s;
}

/// Independent visibility: earth-frame angles with atan2, camera by camera.
bool visible_brute_force(const ConeCameraOptions& cam, const Pose2d& pose, const Eigen::Vector2d& world) {
  const Eigen::Vector2d mount_world = pose.transform(cam.mount_m);
  const Eigen::Vector2d d = world - mount_world;
  const double range = d.norm();
  const double bearing = std::atan2(d.y(), d.x()) - (pose.yaw + cam.heading_rad);
  const double off_axis = std::abs(std::remainder(bearing, 2.0 * std::numbers::pi));
  return cam.enabled && range >= cam.min_range_m && range <= cam.max_range_m && off_axis <= 0.5 * cam.fov_rad;
}

std::vector<WorldCone> polar_grid(const Pose2d& pose) {
  std::vector<WorldCone> w;
  // Bearings 1, 5, ..., 357 deg and ranges 0.25 + 0.7 k avoid every boundary.
  for (double b = 1.0; b < 360.0; b += 4.0)
    for (double r = 0.25; r < 40.0; r += 0.7)
      w.push_back(wc(pose.transform(Eigen::Vector2d(r * std::cos(deg_to_rad(b)), r * std::sin(deg_to_rad(b)))),
                   ConeColor::blue));
  return w;
}

TEST(ConeDetectorSim, FovAndRangeLimitsMatchBruteForce) {
  const Pose2d pose{12.0, -3.0, 2.2};
  const auto world = polar_grid(pose);
  ConeDetectorSimOptions o = ideal_options();
  ConeDetectorSim det = ConeDetectorSim::create(o, world, 1).value();
  ConeDetection out;
  ASSERT_TRUE(det.poll(truth_at(0.0, pose), out));
  std::set<int> seen;
  for (const DetectedCone& c : out.cones) {
    ASSERT_FALSE(c.false_positive);
    ASSERT_TRUE(seen.insert(c.true_index).second) << "reported twice: " << c.true_index;
  }
  std::size_t expected = 0, near_only = 0, stereo_only = 0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const bool in_near = visible_brute_force(o.near_camera, pose, world[i].position);
    const bool in_stereo = visible_brute_force(o.stereo_camera, pose, world[i].position);
    expected += in_near || in_stereo;
    near_only += in_near && !in_stereo;
    stereo_only += in_stereo && !in_near;
    EXPECT_EQ(seen.count(static_cast<int>(i)) == 1, in_near || in_stereo) << "cone " << i;
  }
  EXPECT_EQ(out.cones.size(), expected);
  EXPECT_GT(near_only, 100u);  // the scene exercises both cameras
  EXPECT_GT(stereo_only, 100u);
}

TEST(ConeDetectorSim, OffsetAndRotatedCamerasMatchBruteForce) {
  const Pose2d pose{-4.0, 7.0, -0.6};
  const auto world = polar_grid(pose);
  ConeDetectorSimOptions o = ideal_options();
  o.near_camera.mount_m = Eigen::Vector2d(0.3, 0.1);
  o.near_camera.fov_rad = deg_to_rad(250.0);  // wider than 180 deg: the other branch of the FOV test
  o.stereo_camera.mount_m = Eigen::Vector2d(-0.2, -0.15);
  o.stereo_camera.heading_rad = deg_to_rad(30.0);
  ConeDetectorSim det = ConeDetectorSim::create(o, world, 1).value();
  ConeDetection out;
  ASSERT_TRUE(det.poll(truth_at(0.0, pose), out));
  std::set<int> seen;
  for (const DetectedCone& c : out.cones) seen.insert(c.true_index);
  for (std::size_t i = 0; i < world.size(); ++i) {
    const bool expected = visible_brute_force(o.near_camera, pose, world[i].position) ||
                          visible_brute_force(o.stereo_camera, pose, world[i].position);
    EXPECT_EQ(seen.count(static_cast<int>(i)) == 1, expected) << "cone " << i;
  }
}

TEST(ConeDetectorSim, SightingsMatchReferenceOnFsg19) {
  const auto track = io::builtin_track("FSG19");
  ASSERT_TRUE(track.has_value()) << track.error().to_string();
  const auto world = world_cones(*track);
  SimRandom rng(77);
  std::vector<ConeSighting> fast, ref;
  for (bool occlusion : {false, true}) {
    ConeDetectorSimOptions o = ideal_options();
    o.occlusion = occlusion;
    ConeDetectorSim det = ConeDetectorSim::create(o, world, 1).value();
    std::size_t total = 0, hidden_total = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const WorldCone& anchor = world[rng.uniform_index(world.size())];
      const Pose2d pose{anchor.position.x() + rng.uniform(-2, 2), anchor.position.y() + rng.uniform(-2, 2),
                        rng.uniform(-3.14, 3.14)};
      det.sightings(pose, fast);
      ref.clear();
      detail::reference_sightings(o, world, pose, ref);
      auto key = [](const std::vector<ConeSighting>& v) {
        std::set<std::pair<int, int>> s;
        for (const auto& x : v) s.insert({static_cast<int>(x.camera), x.index});
        return s;
      };
      ASSERT_EQ(key(fast), key(ref)) << "trial " << trial << " occlusion " << occlusion;
      total += fast.size();
      if (occlusion) {
        ConeDetectorSimOptions no = o;
        no.occlusion = false;
        std::vector<ConeSighting> all;
        detail::reference_sightings(no, world, pose, all);
        hidden_total += all.size() - fast.size();
      }
    }
    EXPECT_GT(total, 200u * 5u);
    if (occlusion) {
      EXPECT_GT(hidden_total, 0u);  // occlusion actually happens on a real track
    }
  }
}

// Noise sigma vs range: radial and tangential errors of cones at known ranges,
// and the reported covariance equals the sample covariance.
TEST(ConeDetectorSim, NoiseSigmaGrowsWithRangeAsConfigured) {
  const ConeDetectorSimOptions o = ideal_options();
  struct Probe {
    double range_m, bearing_deg;
    const ConeCameraOptions* cam;  // camera expected to report it (smaller radial sigma)
  };
  const Probe probes[] = {
      {20.0, 0.0, &o.stereo_camera},  // stereo only: 0.4 m at 20 m
      {28.0, -15.0, &o.stereo_camera},
      {9.0, 10.0, &o.stereo_camera},   // both cameras; stereo's sigma is smaller here
      {6.0, 45.0, &o.near_camera},     // near only
      {1.5, -55.0, &o.near_camera},
  };
  const Pose2d pose{50.0, 20.0, 0.4};
  std::vector<WorldCone> world;
  for (const Probe& p : probes) {
    const double b = deg_to_rad(p.bearing_deg);
    world.push_back(wc(pose.transform(Eigen::Vector2d(p.range_m * std::cos(b), p.range_m * std::sin(b))),
                     ConeColor::yellow));
  }
  EXPECT_NEAR(o.stereo_camera.range_sigma_m(20.0), 0.4, 1e-15);
  ConeDetectorSim det = ConeDetectorSim::create(o, world, 5).value();
  constexpr std::size_t kProbes = std::size(probes);
  std::array<Moments, kProbes> radial, tangential;
  // Sample covariance in the vehicle frame, accumulated as scalars (Debug speed).
  std::array<double, kProbes> cxx{}, cxy{}, cyy{}, ux{}, uy{};
  for (std::size_t i = 0; i < kProbes; ++i) {
    ux[i] = std::cos(deg_to_rad(probes[i].bearing_deg));
    uy[i] = std::sin(deg_to_rad(probes[i].bearing_deg));
  }
  ConeDetection out;
  det.reserve(out);
  const int frames = 100000;
  for (int k = 0; k < frames; ++k) {
    ASSERT_TRUE(det.poll(truth_at(k / 20.0, pose), out));
    ASSERT_EQ(out.cones.size(), kProbes);
    for (const DetectedCone& c : out.cones) {
      const auto i = static_cast<std::size_t>(c.true_index);
      const double ex = c.position_m.x() - probes[i].range_m * ux[i];
      const double ey = c.position_m.y() - probes[i].range_m * uy[i];
      radial[i].add(ex * ux[i] + ey * uy[i]);
      tangential[i].add(-ex * uy[i] + ey * ux[i]);
      cxx[i] += ex * ex / frames;
      cxy[i] += ex * ey / frames;
      cyy[i] += ey * ey / frames;
      if (k == 0) {
        const Probe& p = probes[i];
        const Eigen::Vector2d u(ux[i], uy[i]), n(-uy[i], ux[i]);
        const double sr = p.cam->range_sigma_m(p.range_m), st = p.range_m * p.cam->bearing_sigma_rad;
        const Eigen::Matrix2d expected = sr * sr * u * u.transpose() + st * st * n * n.transpose();
        EXPECT_LT((c.covariance_m2 - expected).norm(), 1e-12 * expected.norm()) << "probe " << i;
      }
    }
  }
  for (std::size_t i = 0; i < kProbes; ++i) {
    const double sr = probes[i].cam->range_sigma_m(probes[i].range_m);
    const double st = probes[i].range_m * probes[i].cam->bearing_sigma_rad;
    EXPECT_NEAR(radial[i].mean, 0.0, 5.0 * sr / std::sqrt(frames)) << "probe " << i;
    EXPECT_NEAR(radial[i].sd(), sr, 0.05 * sr) << "probe " << i;
    EXPECT_NEAR(tangential[i].mean, 0.0, 5.0 * st / std::sqrt(frames)) << "probe " << i;
    EXPECT_NEAR(tangential[i].sd(), st, 0.05 * st) << "probe " << i;
    // The reported covariance (checked above) matches the noise actually applied.
    const Eigen::Vector2d u(ux[i], uy[i]), n(-uy[i], ux[i]);
    const Eigen::Matrix2d reported = sr * sr * u * u.transpose() + st * st * n * n.transpose();
    const double tr = reported.trace();
    EXPECT_NEAR(cxx[i], reported(0, 0), 0.05 * tr) << "probe " << i;
    EXPECT_NEAR(cxy[i], reported(0, 1), 0.05 * tr) << "probe " << i;
    EXPECT_NEAR(cyy[i], reported(1, 1), 0.05 * tr) << "probe " << i;
    EXPECT_NEAR(cxx[i] + cyy[i], tr, 0.05 * tr) << "probe " << i;
  }
  EXPECT_NEAR(radial[0].sd(), 0.4, 0.02);  // the paper's figure, explicitly
}

TEST(ConeDetectorSim, ColourConfusionAndUnknownRates) {
  ConeDetectorSimOptions o = ideal_options();
  o.color_unknown_probability = 0.08;
  o.color_confusion_probability = 0.12;
  const Pose2d pose{};
  std::vector<WorldCone> world;
  const ConeColor classes[] = {ConeColor::blue, ConeColor::yellow, ConeColor::orange_small, ConeColor::orange_big};
  for (int i = 0; i < 20; ++i) world.push_back(wc(Eigen::Vector2d(4.0 + 0.5 * i, -4.0 + 0.4 * i), classes[i % 4]));
  world.push_back(wc(Eigen::Vector2d(5.0, 1.0), ConeColor::unknown));  // truth unknown stays unknown
  ConeDetectorSim det = ConeDetectorSim::create(o, world, 6).value();
  ConeDetection out;
  std::array<std::array<double, kConeColorCount>, kConeColorCount> counts{};  // [true][reported]
  double n = 0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_TRUE(det.poll(truth_at(k / 20.0, pose), out));
    ASSERT_EQ(out.cones.size(), world.size());
    for (const DetectedCone& c : out.cones) {
      const ConeColor truth = world[static_cast<std::size_t>(c.true_index)].color;
      if (truth == ConeColor::unknown) {
        EXPECT_EQ(c.color, ConeColor::unknown);
        continue;
      }
      counts[static_cast<std::size_t>(truth)][static_cast<std::size_t>(c.color)] += 1;
      n += 1;
    }
  }
  double unknown = 0, correct = 0;
  for (std::size_t t = 0; t < 4; ++t) {
    unknown += counts[t][4];
    correct += counts[t][t];
    double per_class = 0;
    for (std::size_t r = 0; r < 4; ++r)
      if (r != t) per_class += counts[t][r];
    for (std::size_t r = 0; r < 4; ++r)  // confusion spread evenly over the other classes
      if (r != t) {
        EXPECT_NEAR(counts[t][r] / per_class, 1.0 / 3.0, 0.05) << t << "->" << r;
      }
  }
  const auto tol = [&](double p) { return 4.0 * std::sqrt(p * (1 - p) / n); };
  EXPECT_NEAR(unknown / n, 0.08, tol(0.08));
  EXPECT_NEAR((n - unknown - correct) / n, 0.12, tol(0.12));
  EXPECT_NEAR(correct / n, 0.80, tol(0.80));
}

TEST(ConeDetectorSim, BlueYellowSwapRate) {
  ConeDetectorSimOptions o = ideal_options();
  o.color_swap_probability = 0.05;
  std::vector<WorldCone> world;
  const ConeColor classes[] = {ConeColor::blue, ConeColor::yellow, ConeColor::orange_big};
  for (int i = 0; i < 18; ++i) world.push_back(wc(Eigen::Vector2d(4.0 + 0.5 * i, -4.0 + 0.4 * i), classes[i % 3]));
  ConeDetectorSim det = ConeDetectorSim::create(o, world, 11).value();
  ConeDetection out;
  double blue_yellow = 0, swapped = 0;
  for (int k = 0; k < 4000; ++k) {
    ASSERT_TRUE(det.poll(truth_at(k / 20.0, Pose2d{}), out));
    for (const DetectedCone& c : out.cones) {
      const ConeColor truth = world[static_cast<std::size_t>(c.true_index)].color;
      if (truth == ConeColor::orange_big) {
        EXPECT_EQ(c.color, ConeColor::orange_big);  // only blue and yellow are swapped
        continue;
      }
      blue_yellow += 1;
      const ConeColor other = truth == ConeColor::blue ? ConeColor::yellow : ConeColor::blue;
      if (c.color == other) swapped += 1;
      else EXPECT_EQ(c.color, truth);
    }
  }
  EXPECT_NEAR(swapped / blue_yellow, 0.05, 4.0 * std::sqrt(0.05 * 0.95 / blue_yellow));
}

TEST(ConeDetectorSim, MissProbabilityPerCameraAndDedup) {
  ConeDetectorSimOptions o = ideal_options();
  o.near_camera.miss_probability = 0.2;
  o.stereo_camera.miss_probability = 0.3;
  // Cone A: stereo only (25 m ahead); B: both cameras (8 m ahead); C: near only (5 m at 50 deg).
  const std::vector<WorldCone> world = {wc(Eigen::Vector2d(25.0, 0.0), ConeColor::blue),
                                        wc(Eigen::Vector2d(8.0, 0.0), ConeColor::blue),
                                        wc(Eigen::Vector2d(5.0 * std::cos(0.87), 5.0 * std::sin(0.87)), ConeColor::blue)};
  ConeDetectorSim det = ConeDetectorSim::create(o, world, 7).value();
  ConeDetection out;
  std::array<double, 3> hits{};
  const int frames = 40000;
  for (int k = 0; k < frames; ++k) {
    ASSERT_TRUE(det.poll(truth_at(k / 20.0, Pose2d{}), out));
    for (const DetectedCone& c : out.cones) hits[static_cast<std::size_t>(c.true_index)] += 1;
  }
  const auto tol = [&](double p) { return 4.0 * std::sqrt(p * (1 - p) / frames); };
  EXPECT_NEAR(hits[0] / frames, 0.7, tol(0.7));
  EXPECT_NEAR(hits[1] / frames, 1.0 - 0.2 * 0.3, tol(0.94));  // seen if either camera saw it, once
  EXPECT_NEAR(hits[2] / frames, 0.8, tol(0.8));
}

TEST(ConeDetectorSim, FalsePositivesPoissonMeanAndInsideTheFov) {
  ConeDetectorSimOptions o = ideal_options();
  o.false_positive_mean_per_frame = 1.7;
  o.max_false_positives_per_frame = 50;
  ConeDetectorSim det = ConeDetectorSim::create(o, std::vector<WorldCone>{}, 8).value();
  ConeDetection out;
  det.reserve(out);
  Moments count;
  double near_fov = 0, total = 0;
  const int frames = 50000;
  for (int k = 0; k < frames; ++k) {
    ASSERT_TRUE(det.poll(truth_at(k / 20.0, Pose2d{}), out));
    count.add(static_cast<double>(out.cones.size()));
    for (const DetectedCone& c : out.cones) {
      EXPECT_TRUE(c.false_positive);
      EXPECT_EQ(c.true_index, -1);
      const double r = c.position_m.norm();
      const double sigma = std::sqrt(c.covariance_m2.trace());
      EXPECT_LE(r, 30.0 + 6.0 * sigma);
      EXPECT_GE(c.position_m.x(), -6.0 * sigma);  // both FOVs lie in front
      near_fov += r < 12.0 && std::abs(std::atan2(c.position_m.y(), c.position_m.x())) > deg_to_rad(25.0);
      total += 1;
    }
  }
  EXPECT_NEAR(count.mean, 1.7, 4.0 * std::sqrt(1.7 / frames));
  EXPECT_NEAR(count.sd() * count.sd(), 1.7, 0.05 * 1.7);  // Poisson: variance = mean
  // Spread over the FOV areas: near sector outside the stereo cone ~ its share of the area.
  const double a_near = 0.5 * deg_to_rad(125.0) * (144.0 - 0.25), a_stereo = 0.5 * deg_to_rad(45.0) * (900.0 - 4.0);
  const double a_near_outside = 0.5 * deg_to_rad(125.0 - 50.0) * (144.0 - 0.25);
  EXPECT_NEAR(near_fov / total, a_near_outside / (a_near + a_stereo), 0.02);

  // The clamp bounds the output size.
  o.false_positive_mean_per_frame = 20.0;
  o.max_false_positives_per_frame = 3;
  ConeDetectorSim clamped = ConeDetectorSim::create(o, std::vector<WorldCone>{}, 8).value();
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(clamped.poll(truth_at(k / 20.0, Pose2d{}), out));
    EXPECT_LE(out.cones.size(), 3u);
  }
}

TEST(ConeDetectorSim, OcclusionHidesTheFarConeInAHandMadeScene) {
  ConeDetectorSimOptions o = ideal_options();
  o.occlusion = true;
  o.near_camera.max_range_m = 15.0;
  // A at 5 m straight ahead. Ray to B passes 0.1 m from A's centre (< 0.114): hidden.
  // Ray to C passes 0.15 m from it: visible. D is left, nothing in front of it.
  const std::vector<WorldCone> world = {wc(Eigen::Vector2d(5.0, 0.0), ConeColor::blue),
                                        wc(Eigen::Vector2d(10.0, 0.2), ConeColor::blue),
                                        wc(Eigen::Vector2d(10.0, -0.3), ConeColor::yellow),
                                        wc(Eigen::Vector2d(10.0, 3.0), ConeColor::yellow),
                                        // a big orange cone hides more: the ray to F passes
                                        // 0.13 m from E's centre (> 0.114, < 0.1425)
                                        wc(Eigen::Vector2d(4.0, 4.0), ConeColor::orange_big),
                                        wc(Eigen::Vector2d(8.0 + 0.26 / std::sqrt(2.0), 8.0 - 0.26 / std::sqrt(2.0)),
                                         ConeColor::blue)};
  auto indices = [&](const ConeDetectorSimOptions& opt) {
    ConeDetectorSim det = ConeDetectorSim::create(opt, world, 9).value();
    ConeDetection out;
    EXPECT_TRUE(det.poll(truth_at(0.0, Pose2d{}), out));
    std::set<int> s;
    for (const auto& c : out.cones) s.insert(c.true_index);
    return s;
  };
  EXPECT_EQ(indices(o), (std::set<int>{0, 2, 3, 4}));
  o.occlusion = false;
  EXPECT_EQ(indices(o), (std::set<int>{0, 1, 2, 3, 4, 5}));
  // Same scene turned and moved: occlusion depends only on the relative geometry.
  o.occlusion = true;
  const Pose2d pose{30.0, -7.0, 1.1};
  std::vector<WorldCone> moved = world;
  for (auto& w : moved) w.position = pose.transform(w.position);
  ConeDetectorSim det = ConeDetectorSim::create(o, moved, 9).value();
  ConeDetection out;
  ASSERT_TRUE(det.poll(truth_at(0.0, pose), out));
  std::set<int> s;
  for (const auto& c : out.cones) s.insert(c.true_index);
  EXPECT_EQ(s, (std::set<int>{0, 2, 3, 4}));
}

TEST(ConeDetectorSim, WorldConeOrderAndTrueIndex) {
  auto cone = [](double x, double y, ConeColor c) {
    Coned k;
    k.position = Eigen::Vector2d(x, y);
    k.color = c;
    return k;
  };
  Track t;
  t.add(cone(10, 1, ConeColor::yellow));
  t.add(cone(5, 2, ConeColor::blue));
  t.add(cone(6, 2.5, ConeColor::blue));
  t.add(cone(7, 0, ConeColor::orange_big));
  t.virtual_boundary.push_back(Eigen::Vector2d(8, 0));  // not a cone
  const auto w = world_cones(t);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0].position, Eigen::Vector2d(5, 2));
  EXPECT_EQ(w[1].position, Eigen::Vector2d(6, 2.5));
  EXPECT_EQ(w[2].color, ConeColor::yellow);
  EXPECT_EQ(w[3].color, ConeColor::orange_big);
  ConeDetectorSim det = ConeDetectorSim::create(ideal_options(), t, 1).value();
  ConeDetection out;
  ASSERT_TRUE(det.poll(truth_at(0.0, Pose2d{}), out));
  ASSERT_EQ(out.cones.size(), 4u);
  for (const auto& c : out.cones) {
    const WorldCone& truth = w[static_cast<std::size_t>(c.true_index)];
    EXPECT_LT((c.position_m - truth.position).norm(), 0.5);  // vehicle frame = world frame here
    EXPECT_EQ(c.color, truth.color);
  }
}

TEST(ConeDetectorSim, SameSeedSameOutputDifferentSeedDifferent) {
  const auto track = io::builtin_track("FSG19");
  ASSERT_TRUE(track.has_value());
  ConeDetectorSimOptions o;  // defaults: misses, colour errors, false positives
  o.occlusion = true;
  o.false_positive_mean_per_frame = 0.5;
  auto run = [&](std::uint64_t seed) {
    ConeDetectorSim det = ConeDetectorSim::create(o, *track, seed).value();
    ConeDetection out;
    std::vector<double> v;
    for (int n = 0; n < 2000; ++n) {
      const double t = n * 0.001;
      const Pose2d pose{track->start.x + 5.0 * t, track->start.y, track->start.yaw};
      if (!det.poll(truth_at(t, pose), out)) continue;
      for (const auto& c : out.cones)
        v.insert(v.end(), {c.position_m.x(), c.position_m.y(), c.covariance_m2(0, 1), double(c.color),
                           double(c.true_index), double(c.false_positive)});
    }
    return v;
  };
  const auto a = run(3);
  EXPECT_GT(a.size(), 40u * 6u);
  EXPECT_EQ(a, run(3));
  EXPECT_NE(a, run(4));
}

TEST(ConeDetectorSim, PollIsAllocationFreeAfterReserve) {
  const auto track = io::builtin_track("FSG19");
  ASSERT_TRUE(track.has_value());
  ConeDetectorSimOptions o;
  o.occlusion = true;
  o.false_positive_mean_per_frame = 2.0;
  ConeDetectorSim det = ConeDetectorSim::create(o, *track, 3).value();
  ConeDetection out;
  det.reserve(out);
  std::vector<ConeSighting> sightings;
  sightings.reserve(2 * det.world().size());
  std::size_t frames = 0, cones = 0;
  fsd::testing::AllocationCounter counter;
  for (int n = 0; n < 5000; ++n) {
    const double t = n * 0.002;
    const WorldCone& near = det.world()[static_cast<std::size_t>(n / 50) % det.world().size()];
    const Pose2d pose{near.position.x() + 1.0, near.position.y(), 0.01 * n};
    if (det.poll(truth_at(t, pose), out)) {
      ++frames;
      cones += out.cones.size();
    }
    det.sightings(pose, sightings);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(frames, 200u);
  EXPECT_GT(cones, frames * 5);
}

TEST(ConeDetectorSim, InvalidOptionsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*mutate)(ConeDetectorSimOptions&);
    const char* field;
  };
  const Case cases[] = {
      {[](ConeDetectorSimOptions& o) { o.schedule.rate_hz = -5.0; }, "schedule.rate_hz"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.fov_rad = 0.0; }, "near_camera.fov_rad"},
      {[](ConeDetectorSimOptions& o) { o.stereo_camera.fov_rad = 7.0; }, "stereo_camera.fov_rad"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.min_range_m = -1.0; }, "near_camera.min_range_m"},
      {[](ConeDetectorSimOptions& o) { o.stereo_camera.max_range_m = 1.0; }, "stereo_camera.max_range_m"},
      {[](ConeDetectorSimOptions& o) { o.stereo_camera.range_sigma_ref_m = -0.4; }, "stereo_camera.range_sigma_ref_m"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.ref_range_m = 0.0; }, "near_camera.ref_range_m"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.range_sigma_exponent = -1.0; }, "near_camera.range_sigma_exponent"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.range_sigma_min_m = -1.0; }, "near_camera.range_sigma_min_m"},
      {[](ConeDetectorSimOptions& o) { o.stereo_camera.bearing_sigma_rad = -1.0; }, "stereo_camera.bearing_sigma_rad"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.miss_probability = 1.5; }, "near_camera.miss_probability"},
      {[](ConeDetectorSimOptions& o) { o.near_camera.mount_m.x() = std::numeric_limits<double>::infinity(); },
       "near_camera.mount_m"},
      {[](ConeDetectorSimOptions& o) { o.stereo_camera.heading_rad = std::numeric_limits<double>::quiet_NaN(); },
       "stereo_camera.heading_rad"},
      {[](ConeDetectorSimOptions& o) { o.color_unknown_probability = -0.1; }, "color_unknown_probability"},
      {[](ConeDetectorSimOptions& o) { o.color_confusion_probability = 2.0; }, "color_confusion_probability"},
      {[](ConeDetectorSimOptions& o) {
         o.color_unknown_probability = 0.6;
         o.color_confusion_probability = 0.6;
       },
       "color_unknown_probability + color_confusion_probability"},
      {[](ConeDetectorSimOptions& o) { o.color_swap_probability = -0.5; }, "color_swap_probability"},
      {[](ConeDetectorSimOptions& o) {
         o.color_unknown_probability = 0.5;
         o.color_swap_probability = 0.6;
       },
       "color_unknown_probability + color_confusion_probability + color_swap_probability"},
      {[](ConeDetectorSimOptions& o) { o.false_positive_mean_per_frame = -1.0; }, "false_positive_mean_per_frame"},
      {[](ConeDetectorSimOptions& o) { o.max_false_positives_per_frame = 5000; }, "max_false_positives_per_frame"},
  };
  for (const Case& c : cases) {
    ConeDetectorSimOptions o;
    c.mutate(o);
    std::string why;
    EXPECT_FALSE(o.valid(&why)) << c.field;
    EXPECT_EQ(why.rfind(c.field, 0), 0u) << "expected '" << c.field << "' in: " << why;
    // No detector is made from them (it used to be a detector that never fired).
    const auto refused = ConeDetectorSim::create(o, std::vector<WorldCone>{wc(Eigen::Vector2d(5, 0), ConeColor::blue)}, 1);
    ASSERT_FALSE(refused) << c.field;
    EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
    EXPECT_NE(refused.error().message().find(c.field), std::string::npos) << refused.error().message();
  }
  ConeDetectorSimOptions o;
  o.near_camera.miss_probability = nan;
  EXPECT_FALSE(o.valid());
  EXPECT_TRUE(ConeDetectorSimOptions{}.valid());

  // A non-finite world cone is rejected with its index.
  auto bad = ConeDetectorSim::create({}, {wc(Eigen::Vector2d(1, 1), ConeColor::blue), wc(Eigen::Vector2d(nan, 0), ConeColor::blue)}, 1);
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message().find("world cone 1"), std::string::npos) << bad.error().message();
  // Non-finite truth pose: no frame, state unchanged.
  ConeDetectorSim det = ConeDetectorSim::create(ideal_options(), std::vector<WorldCone>{wc(Eigen::Vector2d(5, 0), ConeColor::blue)}, 1).value();
  ConeDetection out;
  EXPECT_FALSE(det.poll(truth_at(0.0, Pose2d{nan, 0.0, 0.0}), out));
  EXPECT_EQ(det.last_error(), PollError::non_finite_input);
  ASSERT_TRUE(det.poll(truth_at(0.0, Pose2d{}), out));
  EXPECT_EQ(out.cones.size(), 1u);
}

}  // namespace
}  // namespace fsd::sim
