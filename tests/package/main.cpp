// Uses the installed headers and libraries; exits non-zero on a wrong result.
#include <cmath>
#include <cstdio>

#include "fsd/core.hpp"
#include "fsd/io.hpp"
#include "fsd/models.hpp"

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
  std::printf("package_test: ok (FSG19 %zu cones, coasted %.3f m)\n", track->cone_count(), x[fsd::kX]);
  return 0;
}
