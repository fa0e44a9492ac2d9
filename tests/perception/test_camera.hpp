// SPDX-License-Identifier: MIT
#pragma once
// Camera set-up shared by the perception tests: a 1920x1200 camera with ~70 deg HFOV
// at 1 m height looking forward (one of the two near cameras of the paper).
#include "fsd/perception/camera_model.hpp"

namespace fsd::perception::test {

inline PinholeCamera forward_camera(double yaw_rad = 0.0, double pitch_rad = 0.0) {
  PinholeCamera c;
  c.intrinsics.fx = c.intrinsics.fy = 1371.0;
  c.intrinsics.cx = 960.0;
  c.intrinsics.cy = 600.0;
  c.intrinsics.k1 = -0.05;
  c.intrinsics.k2 = 0.01;
  c.intrinsics.p1 = 0.0005;
  c.intrinsics.p2 = -0.0003;
  c.R_vehicle_camera = camera_to_vehicle_rotation(yaw_rad, pitch_rad);
  c.t_vehicle_camera = Eigen::Vector3d(0.5, 0.0, 1.0);
  return c;
}

}  // namespace fsd::perception::test
