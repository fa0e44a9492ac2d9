// SPDX-License-Identifier: MIT
// End to end on rendered images: two near cameras (125 deg combined, slightly
// overlapping) render a track section with stereo depth; the classical detector,
// depth clustering and the ConeFitter recover the cones, dedup merges the cones in
// the overlap. Each camera is first aligned to the ground plane that RANSAC finds in
// its depth image (the calibrated height is off by 10 cm on purpose). The depth image
// stands for the stereo / flash-LiDAR depth registered to the camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/dedup.hpp"
#include "fsd/perception/depth_cluster.hpp"
#include "fsd/perception/ground_plane.hpp"
#include "fsd/vision/colour_detector.hpp"
#include "fsd/vision/opencv_views.hpp"
#include "fsd/vision/synthetic_camera.hpp"
#include "vision_test_util.hpp"

namespace fsd::vision {
namespace {

using perception::ConeMeasurement;

TEST(EndToEnd, TwoCamerasDetectFitAndDeduplicate) {
  std::vector<SceneCone> cones;
  for (double x = 3.5; x < 21.0; x += 3.0) {
    cones.push_back({ConeColor::blue, {x, 1.6, 0.0}});
    cones.push_back({ConeColor::yellow, {x, -1.6, 0.0}});
  }
  cones.push_back({ConeColor::orange_big, {11.0, 2.8, 0.0}});
  cones.push_back({ConeColor::orange_big, {11.0, -2.8, 0.0}});
  cones.push_back({ConeColor::blue, {6.0, 6.0, 0.0}});  // far to the left: left camera only

  constexpr double kYaw = 27.5 * M_PI / 180.0;
  const std::vector<perception::PinholeCamera> cams{test::near_camera(kYaw), test::near_camera(-kYaw)};
  std::vector<ConeMeasurement> fitted;
  std::vector<std::size_t> fitted_truth;
  std::vector<int> seen_by(cones.size(), 0);
  std::vector<double> rel_err;
  ColourConeDetector detector;
  perception::DepthClusterer clusterer;
  for (int c = 0; c < 2; ++c) {
    SyntheticCameraOptions o;
    o.seed = 100 + static_cast<std::uint32_t>(c);
    SyntheticCamera sc = SyntheticCamera::create(cams[static_cast<std::size_t>(c)], o).value();
    SyntheticFrame frame;
    ASSERT_TRUE(sc.render(cones, frame).ok());
    std::vector<perception::Detection> dets;
    ASSERT_TRUE(detector.detect(frame.image, dets).ok());
    // Ground plane from the depth cloud -> camera pose relative to the ground.
    const perception::PinholeCamera& truth_cam = cams[static_cast<std::size_t>(c)];
    perception::PinholeCamera calibrated = truth_cam;
    calibrated.t_vehicle_camera.z() += 0.1;
    std::vector<Eigen::Vector3d> cloud;
    for (int y = 0; y < frame.depth.rows; y += 6)
      for (int x = 0; x < frame.depth.cols; x += 6) {
        const float z = frame.depth.at<float>(y, x);
        if (std::isfinite(z)) cloud.push_back(calibrated.unproject_camera(Eigen::Vector2d(x, y), z));
      }
    perception::GroundPlaneOptions go;
    go.prior_normal = calibrated.R_vehicle_camera.transpose() * Eigen::Vector3d::UnitZ();
    const auto ground = perception::fit_ground_plane(cloud, go);
    ASSERT_TRUE(ground.status.ok()) << ground.status.to_string();
    const auto aligned = perception::align_camera_to_ground(calibrated, ground.plane, (c == 0 ? 1 : -1) * kYaw);
    ASSERT_TRUE(aligned.has_value());
    EXPECT_NEAR(aligned->t_vehicle_camera.z(), truth_cam.t_vehicle_camera.z(), 0.02);
    const perception::ConeFitter fitter = perception::ConeFitter::create(*aligned).value();
    for (const auto& d : dets) {
      const auto depth = clusterer.estimate(depth_view(frame.depth), d.box, &*aligned);
      ASSERT_TRUE(depth.status.ok()) << depth.status.to_string();
      const auto fit = fitter.fit(d, perception::cone_size(d.colour()), depth.depth_m);
      ASSERT_TRUE(fit.status.ok()) << fit.status.to_string();
      // Nearest truth cone.
      std::size_t best = 0;
      for (std::size_t i = 1; i < cones.size(); ++i)
        if ((cones[i].base - fit.position).head<2>().norm() < (cones[best].base - fit.position).head<2>().norm()) best = i;
      const double range = (cones[best].base - cams[0].t_vehicle_camera).head<2>().norm();
      const double e = (cones[best].base - fit.position).head<2>().norm();
      EXPECT_EQ(d.colour(), cones[best].colour);
      EXPECT_LT(e, 0.05 * range) << "cone " << best << " camera " << c;
      rel_err.push_back(e / range);
      ++seen_by[best];
      fitted.push_back({fit.position.head<2>(), fit.covariance.topLeftCorner<2, 2>(), d.colour(), c, 1});
      fitted_truth.push_back(best);
    }
  }
  std::sort(rel_err.begin(), rel_err.end());
  const double median = rel_err[rel_err.size() / 2];
  std::printf("\n end-to-end: %zu fits, median error %.2f %% of range, max %.2f %%\n", rel_err.size(), 100 * median,
              100 * rel_err.back());
  EXPECT_LE(median, 0.02);
  // Every cone seen, the ones in the overlap twice.
  int overlap = 0;
  for (std::size_t i = 0; i < cones.size(); ++i) {
    EXPECT_GE(seen_by[i], 1) << "cone " << i << " not detected";
    EXPECT_LE(seen_by[i], 2) << "cone " << i;
    overlap += seen_by[i] == 2 ? 1 : 0;
  }
  EXPECT_GE(overlap, 4);
  perception::ConeDeduplicator dedup;
  std::vector<ConeMeasurement> unique;
  ASSERT_TRUE(dedup.deduplicate(fitted, unique).ok());
  EXPECT_EQ(unique.size(), cones.size());
  std::vector<int> matched(cones.size(), 0);
  for (const ConeMeasurement& m : unique) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < cones.size(); ++i)
      if ((cones[i].base.head<2>() - m.position).norm() < (cones[best].base.head<2>() - m.position).norm()) best = i;
    ++matched[best];
    EXPECT_EQ(m.merged, seen_by[best]) << "cone " << best;
  }
  for (std::size_t i = 0; i < cones.size(); ++i) EXPECT_EQ(matched[i], 1) << "cone " << i;
}

}  // namespace
}  // namespace fsd::vision
