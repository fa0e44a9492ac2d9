// SPDX-License-Identifier: MIT
#pragma once
// Test frames for the car's camera pipeline: a straight lane (blue cones at y = +1.6 m,
// yellow at -1.6 m) ahead of a car driving along +x at 3 m/s, rendered by one camera at
// each capture time t0 + i * period (mono: no depth, as the car's frame sources).
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "fsd/perception/camera_model.hpp"
#include "fsd/vision/frame_source.hpp"
#include "fsd/vision/synthetic_camera.hpp"

namespace fsd::testing {

struct LaneDrive {
  int frames = 5;
  double t0_s = 10.0, period_s = 0.05;
  double first_x_m = 4.0, last_x_m = 12.0, spacing_m = 2.0;  ///< cone rows at t0
  std::uint32_t seed = 1;                                     ///< image noise
};

inline std::vector<vision::Frame> render_lane_drive(const perception::PinholeCamera& camera, const LaneDrive& d) {
  vision::SyntheticCameraOptions so;
  so.render_depth = false;
  so.seed = d.seed;
  vision::SyntheticCamera cam = vision::SyntheticCamera::create(camera, so).value();
  std::vector<vision::Frame> frames;
  vision::SyntheticFrame f;
  for (int i = 0; i < d.frames; ++i) {
    const double car_x = 3.0 * d.period_s * i;
    std::vector<vision::SceneCone> scene;
    for (double x = d.first_x_m; x <= d.last_x_m; x += d.spacing_m) {
      scene.push_back({ConeColor::blue, Eigen::Vector3d(x - car_x, 1.6, 0.0)});
      scene.push_back({ConeColor::yellow, Eigen::Vector3d(x - car_x, -1.6, 0.0)});
    }
    EXPECT_TRUE(cam.render(scene, f).ok());
    frames.push_back({f.image.clone(), d.t0_s + d.period_s * i, static_cast<std::uint64_t>(i)});
  }
  return frames;
}

}  // namespace fsd::testing
