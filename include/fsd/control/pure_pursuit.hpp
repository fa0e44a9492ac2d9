// SPDX-License-Identifier: MIT
#pragma once
// The pure-pursuit steering law of a kinematic bicycle: the front-wheel angle whose arc
// from the rear axle passes through a target point.
#include <algorithm>
#include <cmath>

namespace fsd::control {

/// Steering angle towards a target `distance_m` away at `alpha_rad` from the heading
/// (left positive), for wheelbase L: atan(2 L sin(alpha) / distance). Not clamped.
inline double pure_pursuit_steer(double wheelbase_m, double alpha_rad, double distance_m) noexcept {
  return std::atan(2.0 * wheelbase_m * std::sin(alpha_rad) / std::max(distance_m, 1e-3));
}

}  // namespace fsd::control
