// SPDX-License-Identifier: MIT
#pragma once
// The ideal detection of a cone: its model keypoints and silhouette box projected into
// a camera. Used as ground truth ("annotation") by tests, by the synthetic camera,
// and by simulations that skip the image stage.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::perception {

/// Projects the cone whose base centre is `base` (vehicle frame). The box bounds the
/// projected silhouette (body and base plate, sampled around the circumference).
/// nullopt when any part is behind the camera or the box does not touch the image.
inline std::optional<Detection> project_cone(const PinholeCamera& camera, ConeColor colour,
                                             const Eigen::Vector3d& base) {
  const ConeKeypointModel& model = ConeKeypointModel::of(cone_size(colour));
  const ConeGeometry& g = model.geometry;
  Detection d;
  d.colour_scores[static_cast<std::size_t>(colour)] = 1.0f;
  d.score = 1.0f;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  const auto extend = [&](const Eigen::Vector3d& p) {
    if (!camera.in_front(p)) return false;
    const Eigen::Vector2d px = camera.project(p);
    x0 = std::min(x0, px.x());
    y0 = std::min(y0, px.y());
    x1 = std::max(x1, px.x());
    y1 = std::max(y1, px.y());
    return true;
  };
  for (std::size_t i = 0; i < model.count; ++i) {
    const Eigen::Vector3d p = model.keypoint_position(i, base, camera.t_vehicle_camera);
    if (!camera.in_front(p)) return std::nullopt;
    d.keypoints[i] = camera.project(p);
    d.keypoint_valid[i] = true;
  }
  // Box: the tip and the base plate's corners, like a human annotator would draw it.
  if (!extend(base + Eigen::Vector3d(0, 0, g.height_m))) return std::nullopt;
  const double h = g.base_half_width_m;
  for (double sx : {-h, h})
    for (double sy : {-h, h})
      if (!extend(base + Eigen::Vector3d(sx, sy, 0.0))) return std::nullopt;
  d.box = {x0, y0, x1, y1};
  const CameraIntrinsics& K = camera.intrinsics;
  if (x1 < 0.0 || y1 < 0.0 || x0 >= K.width || y0 >= K.height) return std::nullopt;
  for (std::size_t i = 0; i < model.count; ++i) d.keypoint_valid[i] = camera.in_image(d.keypoints[i]);
  return d;
}

/// Depth along the optical axis that the stereo camera measures at the box midpoint.
inline double cone_depth(const PinholeCamera& camera, ConeColor colour, const Eigen::Vector3d& base) {
  const ConeKeypointModel& model = ConeKeypointModel::of(cone_size(colour));
  return camera.to_camera(model.depth_point(base, camera.t_vehicle_camera)).z();
}

}  // namespace fsd::perception
