// SPDX-License-Identifier: MIT
// Plans the centerline of the built-in FSG19 layout with the workspace's fsd and checks
// it: a closed centerline lies between the boundaries, so its length lies between the
// two boundary lengths. Exit 0 when it does.
#include <algorithm>
#include <cstdio>

#include "fsd/io.hpp"
#include "fsd/planning.hpp"

int main() {
  const auto track = fsd::io::builtin_track("FSG19");
  if (!track) {
    std::fprintf(stderr, "%s\n", track.error().message().c_str());
    return 1;
  }
  const auto line = fsd::planning::compute_track_centerline(*track);
  if (!line || !line->closed) {
    std::fprintf(stderr, "no closed centerline\n");
    return 1;
  }
  const double lo = std::min(track->left_length_m(), track->right_length_m());
  const double hi = std::max(track->left_length_m(), track->right_length_m());
  const double length = line->spline.length_m();
  std::printf("fsd_colcon_consumer: FSG19 centerline %.1f m (boundaries %.1f and %.1f m)\n", length, lo, hi);
  return length > lo && length < hi ? 0 : 1;
}
