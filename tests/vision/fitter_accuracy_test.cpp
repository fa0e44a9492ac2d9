// SPDX-License-Identifier: MIT
// The accuracy-vs-range figure of issue 9: ConeFitter with stereo depth, mono
// ConeFitter, depth-only ConeFitter and cv::solvePnP on the same noisy keypoints.
//   stereo depth sigma = 0.4 m * (z / 20 m)^2, keypoint pixel noise sigma = 1.5 px,
//   near camera 1920 x 1200, fx = 1371 px, 1 m above the ground.
// Prints the table that docs/perception.md quotes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/cone_projection.hpp"
#include "fsd/perception/keypoint_noise.hpp"
#include "fsd/vision/pnp_baseline.hpp"
#include "vision_test_util.hpp"

namespace fsd::vision {
namespace {

using perception::ConeFitter;
using perception::Detection;

constexpr double kKeypointSigmaPx = 1.5;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

Detection add_noise(Detection d, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, kKeypointSigmaPx);
  for (auto& k : d.keypoints) k += Eigen::Vector2d(n(rng), n(rng));
  return d;
}

TEST(FitterAccuracy, MedianErrorVersusRange) {
  const auto cam = test::near_camera(0.0);
  std::mt19937 rng(2021);
  // Keypoint covariance estimated from "annotated vs detected" pairs, as the paper does.
  std::vector<Detection> annotated, detected;
  for (int i = 0; i < 400; ++i) {
    const auto t = perception::project_cone(cam, ConeColor::blue, Eigen::Vector3d(6.0 + 0.03 * i, 0.5, 0.0));
    annotated.push_back(*t);
    detected.push_back(add_noise(*t, rng));
  }
  const auto noise = perception::estimate_keypoint_noise(annotated, detected);
  ASSERT_TRUE(noise.has_value());
  const ConeFitter fitter = ConeFitter::create(cam, {}, *noise, *noise).value();

  std::uniform_real_distribution<double> bearing(-0.45, 0.45);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::printf("\n range_m  fused_med_m (%%)   mono_med_m (%%)   depth_only_med_m (%%)   solvePnP_med_m (%%)\n");
  for (double range : {3.0, 5.0, 7.5, 10.0, 12.5, 15.0, 17.5, 20.0}) {
    std::vector<double> fused, mono, depth_only, pnp;
    for (int i = 0; i < 150; ++i) {
      const double b = bearing(rng);
      const ConeColor colour = i % 5 == 0 ? ConeColor::orange_big : (i % 2 ? ConeColor::blue : ConeColor::yellow);
      const Eigen::Vector3d truth = cam.t_vehicle_camera + range * Eigen::Vector3d(std::cos(b), std::sin(b), 0.0) -
                                    Eigen::Vector3d(0, 0, cam.t_vehicle_camera.z());
      const auto ideal = perception::project_cone(cam, colour, truth);
      ASSERT_TRUE(ideal.has_value());
      const Detection det = add_noise(*ideal, rng);
      const double z = perception::cone_depth(cam, colour, truth);
      const double depth = z + 0.4 * (z / 20.0) * (z / 20.0) * unit(rng);
      const auto size = perception::cone_size(colour);
      const auto err = [&](const Eigen::Vector3d& p) { return (p - truth).head<2>().norm(); };
      const auto f = fitter.fit(det, size, depth);
      ASSERT_TRUE(f.status.ok()) << f.status.to_string();
      fused.push_back(err(f.position));
      const auto m = fitter.fit(det, size);
      ASSERT_TRUE(m.status.ok()) << m.status.to_string();
      mono.push_back(err(m.position));
      Detection box_only = det;
      box_only.keypoint_valid.fill(false);
      const auto d = fitter.fit(box_only, size, depth);
      ASSERT_TRUE(d.status.ok()) << d.status.to_string();
      depth_only.push_back(err(d.position));
      const auto p = solve_pnp_cone(cam, det, size);
      if (p.has_value()) pnp.push_back(err(*p));
    }
    const double mf = median(fused), mm = median(mono), md = median(depth_only), mp = median(pnp);
    std::printf(" %6.1f   %6.3f (%4.2f)     %6.3f (%4.2f)     %6.3f (%4.2f)          %6.3f (%5.2f)  [pnp ok %zu/150]\n",
                range, mf, 100 * mf / range, mm, 100 * mm / range, md, 100 * md / range, mp, 100 * mp / range,
                pnp.size());
    // Issue 9: median error <= 2 % of range, and <= 0.4 m at 20 m, with stereo depth.
    EXPECT_LE(mf, 0.02 * range) << range;
    if (range >= 20.0) {
      EXPECT_LE(mf, 0.4);
    }
    // Mono with the ground constraint: within the 5-6 % the published mono methods reach.
    EXPECT_LE(mm, 0.06 * range) << range;
    // The fitter with depth beats solvePnP on the same keypoints.
    EXPECT_LT(mf, mp) << range;
  }
}

}  // namespace
}  // namespace fsd::vision
