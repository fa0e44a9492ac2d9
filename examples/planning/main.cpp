// SPDX-License-Identifier: MIT
// Reads a cones file, searches its centerline with the gate tree from the start pose
// and compares it with the true centerline stored in the file (fsd_csv `centerline`
// records): the lengths, and how far the planned line strays from the true one.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

#include "fsd/io.hpp"
#include "fsd/planning.hpp"

// Distance from p to the closed polyline `line` (brute force over its segments).
double distance_to(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Eigen::Vector2d& a = line[i];
    const Eigen::Vector2d& b = line[(i + 1) % line.size()];
    const double t = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (p - (a + t * (b - a))).norm());
  }
  return best;
}

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "track.csv";
  const auto track = fsd::io::read_track(path);
  if (!track) {
    std::fprintf(stderr, "%s\n", track.error().message().c_str());
    return 2;
  }
  if (!track->centerline) {
    std::fprintf(stderr, "%s: the file has no true centerline to compare with\n", path);
    return 2;
  }
  std::vector<Eigen::Vector2d> truth;
  for (const auto& p : *track->centerline) truth.emplace_back(p.x, p.y);
  const double true_length = fsd::polyline_length(truth, true);

  fsd::planning::CenterlineOptions options;  // the defaults: 4 m point spacing
  options.start = fsd::planning::StartPoseMode::track;
  const auto line = fsd::planning::compute_track_centerline(*track, options);
  if (!line) {
    std::fprintf(stderr, "gate tree: %s\n", line.error().message().c_str());
    return 1;
  }
  double max_error = 0.0;
  for (const Eigen::Vector2d& p : line->points) max_error = std::max(max_error, distance_to(p, truth));
  const double length = line->spline.length_m();
  std::printf("%s: %zu cones; gate tree: %s, %zu gates, closed %s\n", track->name.c_str(),
              track->cone_count(), line->message.c_str(), line->gates.size(), line->closed ? "yes" : "no");
  std::printf("centerline %.2f m, true %.2f m (%+.2f %%); farthest point %.3f m from the true line\n",
              length, true_length, 100.0 * (length - true_length) / true_length, max_error);
  std::printf("result closed %d\nresult length_error_percent %.3f\nresult max_offset_m %.3f\n",
              line->closed ? 1 : 0, 100.0 * std::abs(length - true_length) / true_length, max_error);
  return 0;
}
