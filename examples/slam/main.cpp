// SPDX-License-Identifier: MIT
// FastSLAM 1.0 over a lap of cone frames: each frame brings the odometry since the last
// one (predict), an RTK GNSS pose (particle weights) and the cones seen, in the vehicle
// frame (update). At the end the best particle's map is compared with the true cones and
// its pose with the true pose; once with the GNSS weights, once on odometry alone (the
// map then drifts with the integrated odometry error, see docs/slam.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fsd/slam.hpp"

struct Frame {
  double t_s = 0, vx_mps = 0, vy_mps = 0, yaw_rate_radps = 0;
  fsd::Pose2d truth{};
  fsd::Pose2d gnss{};
  std::vector<fsd::slam::ConeObservation> cones;
};

fsd::ConeColor colour_of(const std::string& s) {
  return s == "blue" ? fsd::ConeColor::blue : s == "yellow" ? fsd::ConeColor::yellow : fsd::ConeColor::unknown;
}

struct Result {
  std::size_t cones = 0;
  double rmse_m = 0, worst_m = 0, pose_error_m = 0;
};

// One mapping lap: predict with the odometry, weight by the GNSS pose (when asked),
// update with the cones of each frame; then the best particle against the truth.
Result map_lap(const std::vector<Frame>& frames, const std::vector<Eigen::Vector2d>& true_cones, bool gnss) {
  auto created = fsd::slam::FastSlam::create(fsd::slam::FastSlamOptions{});  // defaults: 200 particles, paper weights
  if (!created) throw std::invalid_argument(created.error().message());
  fsd::slam::FastSlam& slam = *created;
  (void)slam.reset(frames.front().truth);                   // the car starts on its pose
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (k > 0) {
      const Frame& p = frames[k - 1];  // odometry of the step from frame k-1 to k
      slam.predict(frames[k].t_s - p.t_s, p.vx_mps, p.vy_mps, p.yaw_rate_radps);
    }
    if (gnss) slam.update_gnss(frames[k].gnss, 0.02, 0.0035);
    slam.update(frames[k].cones);
  }
  std::vector<fsd::Coned> map;
  slam.copy_best_map(map);  // cones seen at least twice
  Result r;
  r.cones = map.size();
  double sq = 0.0;
  for (const Eigen::Vector2d& truth : true_cones) {  // each true cone's nearest mapped cone
    double best = std::numeric_limits<double>::infinity();
    for (const fsd::Coned& m : map) best = std::min(best, (m.position - truth).norm());
    sq += best * best;
    r.worst_m = std::max(r.worst_m, best);
  }
  r.rmse_m = std::sqrt(sq / static_cast<double>(true_cones.size()));
  const fsd::Pose2d pose = slam.best_pose();
  r.pose_error_m = std::hypot(pose.x - frames.back().truth.x, pose.y - frames.back().truth.y);
  return r;
}

int main() {
  std::ifstream in("frames.csv");
  if (!in) {
    std::fprintf(stderr, "run from the folder that holds frames.csv\n");
    return 2;
  }
  std::vector<Eigen::Vector2d> true_cones;
  std::vector<Frame> frames;
  for (std::string line; std::getline(in, line);) {
    std::stringstream row(line);
    std::string kind, a, b, c, d;
    std::getline(row, kind, ',');
    std::getline(row, a, ',');
    std::getline(row, b, ',');
    std::getline(row, c, ',');
    std::getline(row, d, ',');
    if (kind == "truth_cone") true_cones.emplace_back(std::stod(a), std::stod(b));
    else if (kind == "frame") frames.push_back({std::stod(a), std::stod(b), std::stod(c), std::stod(d), {}, {}, {}});
    else if (kind == "truth_pose") frames.back().truth = {std::stod(a), std::stod(b), std::stod(c)};
    else if (kind == "gnss") frames.back().gnss = {std::stod(a), std::stod(b), std::stod(c)};
    else if (kind == "cone") {
      const double sigma = std::stod(d);
      frames.back().cones.push_back({{std::stod(a), std::stod(b)}, Eigen::Matrix2d::Identity() * sigma * sigma, colour_of(c)});
    }
  }
  if (frames.empty()) return 2;

  const Result with = map_lap(frames, true_cones, true), without = map_lap(frames, true_cones, false);
  std::printf("%zu frames, %zu true cones\n", frames.size(), true_cones.size());
  for (const auto& [name, r] : {std::pair{"with GNSS pose weights", with}, std::pair{"odometry only", without}})
    std::printf("%-23s map: %zu cones, RMS error %.3f m, worst %.3f m; final pose error %.3f m\n", name,
                r.cones, r.rmse_m, r.worst_m, r.pose_error_m);
  // A single look at a cone 7.5 m away (mid range) has a sigma of 0.05 m + 1 % = 0.125 m.
  std::printf("result map_rmse_m %.3f\nresult single_look_sigma_m 0.125\nresult map_worst_m %.3f\n", with.rmse_m,
              with.worst_m);
  std::printf("result extra_cones %zd\nresult pose_error_m %.3f\n",
              static_cast<std::ptrdiff_t>(with.cones) - static_cast<std::ptrdiff_t>(true_cones.size()),
              with.pose_error_m);
  return 0;
}
