// SPDX-License-Identifier: MIT
#pragma once
// With FSD_PLANNING_FIGURES=DIR (and the apps' OpenCV canvas built), the local-view
// tests draw their first failures to DIR/<track>-frame<N>.png for docs/planning.md:
// true cones grey, the true centerline ahead green (where the lane goes), the cones the
// planner got in their reported colour, the path red, all inside a square of
// FSD_PLANNING_FIGURE_HALF_M (default 22 m) around the car. FSD_PLANNING_FIGURE_FRAMES=
// 186,275 draws the failures of those frames (poses) instead of the first ones.
#include <Eigen/Core>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/track.hpp"
#include "fsd/planning/gate_tree.hpp"

#ifdef FSD_HAVE_CANVAS
#include <filesystem>

#include "fsd/plot/canvas.hpp"
#endif

namespace fsd::planning::testing {

/// Should the failure of `frame` be drawn, after `drawn_so_far` failures of this run?
/// The first `first_n`, or the frames FSD_PLANNING_FIGURE_FRAMES lists.
inline bool figure_wanted(int frame, std::size_t drawn_so_far, std::size_t first_n) {
  const char* list = std::getenv("FSD_PLANNING_FIGURE_FRAMES");
  if (!list) return drawn_so_far < first_n;
  const std::string wanted = "," + std::string(list) + ",";
  return wanted.find("," + std::to_string(frame) + ",") != std::string::npos;
}

/// What went wrong, for a failure figure's title: the search outcome when it gave no
/// usable path (no_gate_found, too_short, ...).
inline std::string failure_title(const SearchResult& r) {
  return std::string(r.ok() ? "path leaves the lane" : to_string(r.outcome));
}

/// `cones` in the vehicle frame of `pose`; `path` and `centre_ahead` (the true centerline
/// from the car on) in the global frame; `why` titles the figure (failure_title).
inline void draw_view_failure(const Track& track, const Pose2d& pose, const std::vector<Coned>& cones,
                              const std::vector<Eigen::Vector2d>& path,
                              const std::vector<Eigen::Vector2d>& centre_ahead, std::string_view why,
                              int frame, std::string_view variant = {}) {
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
  auto in_box = [&](const Eigen::Vector2d& p) { return (p - c).cwiseAbs().maxCoeff() <= half; };
  plot::Canvas canvas(box, 700, 60, 40);  // 60 px: room for a two-row legend
  canvas.grid(half < 12.0 ? 1.0 : 5.0);
  for (const auto& cls : track.cones)
    for (const Coned& k : cls)
      if (in_box(k.position)) canvas.dot(k.position, 5, plot::colors::grey, false);
  auto until_out_of_box = [&](const std::vector<Eigen::Vector2d>& line) {
    std::vector<Eigen::Vector2d> kept;
    for (const auto& p : line) {
      if (!in_box(p)) break;
      kept.push_back(p);
    }
    return kept;
  };
  canvas.polyline(until_out_of_box(centre_ahead), plot::colors::green, 1);
  for (const Coned& k : cones) {
    const Eigen::Vector2d p = pose.transform(k.position);
    if (in_box(p)) canvas.dot(p, 4, plot::cone_color(k.color), true);
  }
  canvas.arrow(c, pose.yaw, 3.0, plot::colors::dark);  // under the path: short paths stay visible
  const std::vector<Eigen::Vector2d> shown = until_out_of_box(path);
  canvas.polyline(shown, plot::colors::red, 2);
  for (const auto& p : shown) canvas.dot(p, 3, plot::colors::red, true);
  canvas.scale_bar();
  // Tracks read from a file are named by their path: title them by the file's stem.
  const std::string name = std::filesystem::path(track.name).stem().string();
  canvas.title(name + ", frame " + std::to_string(frame) + ": " + std::string(why));
  // The title has no room for the variant: the legend names the cones' source (a variant
  // is a view of a map, DetectorView.MappedFrames*).
  const std::string cones_label = variant.empty() ? "cones in view (reported colour)" : "mapped cones in view (voted colour)";
  canvas.legend({{"true cones", plot::colors::grey}, {cones_label, plot::colors::blue},
                 {"true centerline", plot::colors::green}, {"planned path", plot::colors::red}});
  std::filesystem::create_directories(dir);
  std::string stem = name;
  for (char& ch : stem)
    if (ch == ' ' || ch == '/' || ch == '.') ch = '_';
  if (!variant.empty()) stem += "-" + std::string(variant);
  canvas.save(std::filesystem::path(dir) / (stem + "-frame" + std::to_string(frame) + ".png"));
#else
  (void)track, (void)pose, (void)cones, (void)path, (void)centre_ahead, (void)why, (void)frame, (void)variant;
#endif
}

}  // namespace fsd::planning::testing
