// SPDX-License-Identifier: MIT
#pragma once
// The path the rear axle must follow so that the car's swept band, not the rear axle,
// is centred on a lane. In a corner of radius R (rear axle, kinematic steering) the car
// covers the annulus from R - w/2 (the inner side of the rear axle) to
// sqrt((R + w/2)^2 + F^2) (the outer front corner; F = wheelbase + front overhang).
// Centring that band on a lane centre of radius Rc gives, exactly,
//     R = Rc - F^2 / (4 (Rc + w/2)).
// With the stack's car (w = 1.45 m, F = 2.08 m) that is 0.32 m inward on a 2.7 m lane
// centre (EUFS comp_2021's hairpins, 8-8.7 m outside diameter), 0.10 m at 10 m and 0.05 m
// at 20 m. Pure pursuit on the raw gate midpoints put the rear axle on the lane centre,
// so the outer front corner swept exactly over the outer cones of those hairpins
// (docs/missions.md).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "fsd/core/menger_curvature.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::control {

/// How far inward (towards the corner's centre) the rear axle's path lies from a lane
/// centre of radius `radius_m`: F^2 / (4 (R + w/2)), at most half the radius. 0 for a
/// radius that is not finite and positive (a straight).
inline double swept_path_inset_m(double radius_m, const VehicleParams& car) noexcept {
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) return 0.0;
  const double half_width = 0.5 * car.overall_width_m;
  const double reach = car.wheelbase_m() + car.front_overhang_m;
  return std::min(reach * reach / (4.0 * (radius_m + half_width)), 0.5 * radius_m);
}

/// `out[i]` = `lane[i]` moved inward by `fraction` times swept_path_inset_m of the circle
/// through lane[i-1], lane[i], lane[i+1], along the normal of the chord lane[i+1] -
/// lane[i-1]; the end points and points on a straight stay. Needs out.size() ==
/// lane.size(); otherwise out is left alone. No allocation.
inline void swept_path(std::span<const Eigen::Vector2d> lane, std::span<Eigen::Vector2d> out,
                       const VehicleParams& car, double fraction = 1.0) noexcept {
  if (out.size() != lane.size()) return;
  std::copy(lane.begin(), lane.end(), out.begin());
  for (std::size_t i = 1; i + 1 < lane.size(); ++i) {
    const double kappa = menger_curvature(lane[i - 1], lane[i], lane[i + 1]);  // > 0: turning left
    const Eigen::Vector2d chord = lane[i + 1] - lane[i - 1];
    if (kappa == 0.0 || !(chord.norm() > 1e-9)) continue;
    const Eigen::Vector2d left = Eigen::Vector2d(-chord.y(), chord.x()) / chord.norm();
    out[i] = lane[i] + (kappa > 0.0 ? fraction : -fraction) * swept_path_inset_m(1.0 / std::abs(kappa), car) * left;
  }
}

}  // namespace fsd::control
