// SPDX-License-Identifier: MIT
#pragma once
// What a simulated camera looks at: the true cones around the car's true pose at a
// frame's capture time, in the vehicle frame, as vision::SyntheticCamera renders them.
// Shared by the camera perception in the loop (camera_perception_driver.hpp) and the
// car's rendered cameras (rendered_car_cameras.hpp). fsd::sim and fsd::vision never
// include each other: this module joins them.
#include <cmath>
#include <cstddef>
#include <deque>
#include <vector>

#include "fsd/core/pose2.hpp"
#include "fsd/sim/cone_contact.hpp"
#include "fsd/vision/synthetic_camera.hpp"

namespace fsd::closed_loop {

/// The car's true poses of the last control steps: a frame is rendered where the car was
/// when it was captured (the driver sees it only after the perception latency).
class TruthHistory {
 public:
  void push(double t_s, const Pose2d& pose) {
    poses_.push_back({t_s, pose});
    while (poses_.size() > kKept) poses_.pop_front();
  }
  /// The pose of the step nearest to t_s (the latest one if none was pushed before).
  Pose2d at(double t_s) const {
    if (poses_.empty()) return {};
    const Entry* best = &poses_.back();
    for (const Entry& e : poses_)
      if (std::abs(e.t_s - t_s) < std::abs(best->t_s - t_s)) best = &e;
    return best->pose;
  }

 private:
  static constexpr std::size_t kKept = 200;  ///< 2 s at 100 Hz: far more than any latency
  struct Entry {
    double t_s;
    Pose2d pose;
  };
  std::deque<Entry> poses_;
};

/// The cones ahead of `pose` (x > 0.3 m in the vehicle frame) within max_range_m, as
/// scene cones on the ground; truth_index (if given) gets each one's index in `world`.
inline void cones_around(const std::vector<sim::WorldCone>& world, const Pose2d& pose, double max_range_m,
                         std::vector<vision::SceneCone>& scene, std::vector<std::size_t>* truth_index = nullptr) {
  scene.clear();
  if (truth_index) truth_index->clear();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector2d w = world[i].position - Eigen::Vector2d(pose.x, pose.y);
    const Eigen::Vector2d v(c * w.x() + s * w.y(), -s * w.x() + c * w.y());
    if (v.x() < 0.3 || v.norm() > max_range_m) continue;
    scene.push_back({world[i].color, Eigen::Vector3d(v.x(), v.y(), 0.0)});
    if (truth_index) truth_index->push_back(i);
  }
}

}  // namespace fsd::closed_loop
