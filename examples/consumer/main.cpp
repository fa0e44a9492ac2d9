// SPDX-License-Identifier: MIT
// Reads a track (a file given on the command line, or the built-in FSG19) and
// drives the blended vehicle model straight off the start line for two seconds.
#include <cstdio>

#include "fsd/io.hpp"
#include "fsd/models.hpp"

int main(int argc, char** argv) {
  const auto track = argc > 1 ? fsd::io::read_track(argv[1]) : fsd::io::builtin_track();
  if (!track) {
    std::fprintf(stderr, "%s\n", track.error().message().c_str());
    return 2;
  }
  std::printf("%s: %zu blue, %zu yellow cones, left boundary %.1f m\n", track->name.c_str(),
              track->count(fsd::ConeColor::blue), track->count(fsd::ConeColor::yellow),
              track->left_length_m());

  fsd::VehicleParams car;  // replace with your car's measured values
  std::string why;
  if (!car.valid(&why)) {
    std::fprintf(stderr, "bad vehicle parameters: %s\n", why.c_str());
    return 1;
  }
  const fsd::BlendedModeld model{car};
  fsd::VehicleState<double> x = fsd::VehicleState<double>::Zero();
  x[fsd::kX] = track->start.x;
  x[fsd::kY] = track->start.y;
  x[fsd::kYaw] = track->start.yaw;
  const fsd::VehicleInput<double> full_throttle(0.0, car.max_drive_force_N);
  for (int i = 0; i < 400; ++i) x = fsd::rk4_step(model, x, full_throttle, 0.005);
  std::printf("after 2 s at full drive force: %.1f m/s\n", x[fsd::kVx]);
  return 0;
}
