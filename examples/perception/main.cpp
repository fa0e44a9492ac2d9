// SPDX-License-Identifier: MIT
// Fits cones from their keypoints: a camera of the paper's set-up sees blue cones 6-20 m
// ahead; each detection's keypoints get 1.5 px of noise and its stereo depth 2 %. The
// fitter returns the base position and its covariance; the example measures the error
// with and without depth, and whether the covariance tells the truth (NEES: on average
// 2 for a 2-D position whose covariance is right).
#include <cmath>
#include <cstdio>
#include <random>

#include "fsd/perception.hpp"

namespace pc = fsd::perception;

int main() {
  const pc::PinholeCamera camera = pc::paper_near_camera(0.0);  // replace with your calibration
  const auto made = pc::ConeFitter::create(camera, pc::ConeFitterOptions{}, pc::KeypointNoise(1.5));
  if (!made) {  // an invalid calibration or options: the message names the field
    std::fprintf(stderr, "%s\n", made.error().message().c_str());
    return 1;
  }
  const pc::ConeFitter& fitter = *made;
  std::mt19937 rng(38);
  std::normal_distribution<double> unit(0.0, 1.0);

  double sq_depth = 0.0, sq_mono = 0.0, nees = 0.0;
  int fits = 0;
  for (int trial = 0; trial < 20; ++trial) {
    for (double range_m = 6.0; range_m <= 20.0; range_m += 2.0) {
      const Eigen::Vector3d truth(range_m, 0.15 * range_m * std::sin(trial), 0.0);  // base centre
      auto det = pc::project_cone(camera, fsd::ConeColor::blue, truth);
      if (!det) continue;  // outside the image
      for (auto& k : det->keypoints) k += 1.5 * Eigen::Vector2d(unit(rng), unit(rng));
      const double depth = pc::cone_depth(camera, fsd::ConeColor::blue, truth) * (1.0 + 0.02 * unit(rng));
      const pc::ConeFit with_depth = fitter.fit(*det, pc::ConeSize::small, depth);
      const pc::ConeFit mono = fitter.fit(*det, pc::ConeSize::small);
      if (!with_depth.status.ok() || !mono.status.ok()) {
        std::fprintf(stderr, "fit failed: %s\n", with_depth.status.to_string().c_str());
        return 1;
      }
      const Eigen::Vector2d e = (with_depth.position - truth).head<2>();
      sq_depth += e.squaredNorm();
      sq_mono += (mono.position - truth).head<2>().squaredNorm();
      nees += e.dot(with_depth.covariance.topLeftCorner<2, 2>().inverse() * e);
      ++fits;
    }
  }
  const double rms_depth = std::sqrt(sq_depth / fits), rms_mono = std::sqrt(sq_mono / fits);
  std::printf("%d cones fitted at 6-20 m: RMS error %.3f m with stereo depth, %.3f m mono\n", fits, rms_depth,
              rms_mono);
  std::printf("mean NEES with depth %.2f (2 when the covariance is right)\n", nees / fits);
  std::printf("result fits %d\nresult rms_depth_m %.3f\nresult rms_mono_m %.3f\nresult nees %.3f\n", fits,
              rms_depth, rms_mono, nees / fits);
  std::printf("result depth_beats_mono %d\n", rms_depth < rms_mono ? 1 : 0);
  return 0;
}
