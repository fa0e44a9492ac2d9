#pragma once
// With FSD_PLANNING_FIGURES=DIR (and the apps' OpenCV canvas built), the local-view
// tests draw their first failures to DIR/<track>-frame<N>.png for docs/planning.md:
// true cones grey, the cones the planner got in their reported colour, the path red.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/track.hpp"

#ifdef FSD_HAVE_CANVAS
#include <cstdlib>
#include <filesystem>

#include "canvas.hpp"
#endif

namespace fsd::planning::testing {

/// `cones` in the vehicle frame of `pose`, `path` in the global frame.
inline void draw_view_failure(const Track& track, const Pose2d& pose, const std::vector<Coned>& cones,
                              const std::vector<Eigen::Vector2d>& path, int frame) {
#ifdef FSD_HAVE_CANVAS
  const char* dir = std::getenv("FSD_PLANNING_FIGURES");
  if (!dir) return;
  BoundingBox box;
  const Eigen::Vector2d c(pose.x, pose.y);
  // FSD_PLANNING_FIGURE_HALF_M zooms in (half the box side, default 22 m).
  const char* half_env = std::getenv("FSD_PLANNING_FIGURE_HALF_M");
  const double half = half_env ? std::atof(half_env) : 22.0;
  box.extend(c - Eigen::Vector2d(half, half));
  box.extend(c + Eigen::Vector2d(half, half));
  app::Canvas canvas(box, 700, 40, 40);
  canvas.grid(half < 12.0 ? 1.0 : 5.0);
  for (const auto& cls : track.cones)
    for (const Coned& k : cls)
      if ((k.position - c).norm() < 30) canvas.dot(k.position, 5, app::colors::grey, false);
  for (const Coned& k : cones) canvas.dot(pose.transform(k.position), 4, app::cone_color(k.color), true);
  canvas.polyline(path, app::colors::red, 2);
  for (const auto& p : path) canvas.dot(p, 3, app::colors::red, true);
  canvas.arrow(c, pose.yaw, 3.0, app::colors::dark);
  canvas.scale_bar();
  // Tracks read from a file are named by their path: title them by the file's stem.
  const std::string name = std::filesystem::path(track.name).stem().string();
  canvas.title(name + ", frame " + std::to_string(frame) + ": path leaves the lane");
  canvas.legend({{"true cones", app::colors::grey}, {"cones in view (reported colour)", app::colors::blue},
                 {"planned path", app::colors::red}});
  std::filesystem::create_directories(dir);
  std::string stem = name;
  for (char& ch : stem)
    if (ch == ' ' || ch == '/' || ch == '.') ch = '_';
  canvas.save(std::filesystem::path(dir) / (stem + "-frame" + std::to_string(frame) + ".png"));
#else
  (void)track, (void)pose, (void)cones, (void)path, (void)frame;
#endif
}

}  // namespace fsd::planning::testing
