// SPDX-License-Identifier: MIT
// Uses the installed headers and libraries of core, models, io and planning; exits
// non-zero on a wrong result.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fsd/core.hpp"
#include "fsd/io.hpp"
#include "fsd/models.hpp"
#include "fsd/planning.hpp"

int main() {
  const auto track = fsd::io::builtin_track("FSG19");
  if (!track || track->count(fsd::ConeColor::blue) != 82 || track->count(fsd::ConeColor::yellow) != 73) {
    std::fprintf(stderr, "package_test: built-in FSG19 track wrong\n");
    return 1;
  }
  fsd::VehicleState<double> x = fsd::VehicleState<double>::Zero();
  x[fsd::kVx] = 10.0;
  const fsd::BlendedModeld model;
  for (int i = 0; i < 100; ++i) x = fsd::rk4_step(model, x, fsd::VehicleInput<double>(0.0, 0.0), 0.01);
  // 1 s coasting from 10 m/s straight ahead: moved 9-10 m, no lateral motion.
  if (!(x[fsd::kX] > 9.0 && x[fsd::kX] < 10.0) || std::abs(x[fsd::kY]) > 1e-12) {
    std::fprintf(stderr, "package_test: model integration wrong (x = %f)\n", x[fsd::kX]);
    return 1;
  }
  // The centerline of a closed track lies between its boundaries, so its length lies
  // between the two boundary lengths.
  const auto line = fsd::planning::compute_track_centerline(*track);
  const double lo = std::min(track->left_length_m(), track->right_length_m());
  const double hi = std::max(track->left_length_m(), track->right_length_m());
  if (!line || !line->closed || !(line->spline.length_m() > lo && line->spline.length_m() < hi)) {
    std::fprintf(stderr, "package_test: FSG19 centerline wrong (%s)\n",
                 line ? line->message.c_str() : line.error().message().c_str());
    return 1;
  }
  std::printf("package_test: ok (FSG19 %zu cones, coasted %.3f m, centerline %.1f m between %.1f and %.1f m)\n",
              track->cone_count(), x[fsd::kX], line->spline.length_m(), lo, hi);
  return 0;
}
