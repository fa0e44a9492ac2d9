// SPDX-License-Identifier: MIT
#pragma once
// The paper's near-camera set-up, shared by the tests, the simulator's camera perception
// and the examples: a starting point for a team's own calibration file.
#include <Eigen/Core>

#include "fsd/perception/camera_model.hpp"

namespace fsd::perception {

/// One of the two near cameras: 1920×1200, 1371 px focal length (~70° HFOV each), yawed
/// ±27.5° for 125° together, 2° pitch down, entry pupil at (0.5, 0, 1.0) m in the vehicle
/// frame, mild barrel distortion. scale < 1 gives a smaller image with the same field of
/// view.
inline PinholeCamera paper_near_camera(double yaw_rad, double scale = 1.0) {
  PinholeCamera c;
  c.intrinsics.width = static_cast<int>(1920 * scale);
  c.intrinsics.height = static_cast<int>(1200 * scale);
  c.intrinsics.fx = c.intrinsics.fy = 1371.0 * scale;
  c.intrinsics.cx = 0.5 * c.intrinsics.width;
  c.intrinsics.cy = 0.5 * c.intrinsics.height;
  c.intrinsics.k1 = -0.05;
  c.intrinsics.k2 = 0.01;
  c.R_vehicle_camera = camera_to_vehicle_rotation(yaw_rad, 0.02);
  c.t_vehicle_camera = Eigen::Vector3d(0.5, 0.0, 1.0);
  return c;
}

}  // namespace fsd::perception
