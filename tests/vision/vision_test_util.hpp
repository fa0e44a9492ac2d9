#pragma once
#include "fsd/perception/camera_model.hpp"

namespace fsd::vision::test {

/// The paper's near cameras: 1920x1200, ~70 deg HFOV each, yawed +-27.5 deg for 125 deg
/// combined, entry pupils together at (0.5, 0, 1.0). scale < 1 gives a smaller image
/// with the same field of view (unit tests).
inline perception::PinholeCamera near_camera(double yaw_rad, double scale = 1.0) {
  perception::PinholeCamera c;
  c.intrinsics.width = static_cast<int>(1920 * scale);
  c.intrinsics.height = static_cast<int>(1200 * scale);
  c.intrinsics.fx = c.intrinsics.fy = 1371.0 * scale;
  c.intrinsics.cx = 0.5 * c.intrinsics.width;
  c.intrinsics.cy = 0.5 * c.intrinsics.height;
  c.intrinsics.k1 = -0.05;
  c.intrinsics.k2 = 0.01;
  c.R_vehicle_camera = perception::camera_to_vehicle_rotation(yaw_rad, 0.02);
  c.t_vehicle_camera = Eigen::Vector3d(0.5, 0.0, 1.0);
  return c;
}

}  // namespace fsd::vision::test
