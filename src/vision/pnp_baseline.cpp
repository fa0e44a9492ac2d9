// SPDX-License-Identifier: MIT
#include "fsd/vision/pnp_baseline.hpp"

#include <opencv2/calib3d.hpp>

#include <vector>

namespace fsd::vision {

Expected<Eigen::Vector3d> solve_pnp_cone(const perception::PinholeCamera& camera, const perception::Detection& det,
                                         perception::ConeSize size) {
  const perception::ConeKeypointModel& model = perception::ConeKeypointModel::of(size);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  // Cone-local plane: X to the image's right, Y down (along -z), origin at the base centre.
  for (std::size_t i = 0; i < model.count; ++i) {
    if (!det.keypoint_valid[i] || !det.keypoints[i].allFinite()) continue;
    const perception::KeypointDef& k = model.keypoints[i];
    object.emplace_back(k.side * model.geometry.radius_at(k.z_m), -k.z_m, 0.0);
    image.emplace_back(det.keypoints[i].x(), det.keypoints[i].y());
  }
  if (object.size() < 4) return Status(StatusCode::unavailable, "solvePnP needs at least 4 keypoints");
  const perception::CameraIntrinsics& k = camera.intrinsics;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << k.k1, k.k2, k.p1, k.p2, k.k3);
  cv::Mat rvec, tvec;
  bool ok = false;
  try {
    ok = cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception& e) {
    return Status(StatusCode::numerical_error, std::string("solvePnP: ") + e.what());
  }
  if (!ok) return Status(StatusCode::numerical_error, "solvePnP failed");
  const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  if (!t.allFinite() || t.z() <= 0.0) return Status(StatusCode::numerical_error, "solvePnP: cone behind the camera");
  return camera.to_vehicle(t);
}

}  // namespace fsd::vision
