// SPDX-License-Identifier: MIT
#pragma once
#include "fsd/perception/reference_cameras.hpp"

namespace fsd::vision::test {

/// The paper's near cameras (fsd/perception/reference_cameras.hpp).
inline perception::PinholeCamera near_camera(double yaw_rad, double scale = 1.0) {
  return perception::paper_near_camera(yaw_rad, scale);
}

}  // namespace fsd::vision::test
