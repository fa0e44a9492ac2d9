// SPDX-License-Identifier: MIT
#pragma once
// Angle helpers, generic over double, float and ceres::Jet.
#include <cmath>
#include <numbers>

namespace fsd {

template <typename T>
constexpr T pi_v = T(std::numbers::pi);

/// Wraps an angle to [-pi, pi).
template <typename T>
T wrap_angle(const T& a) {
  using std::floor;
  const T two_pi = T(2.0 * std::numbers::pi);
  return a - two_pi * floor((a + T(std::numbers::pi)) / two_pi);
}

/// Smallest signed difference a - b, in [-pi, pi).
template <typename T>
T angle_diff(const T& a, const T& b) {
  return wrap_angle(T(a - b));
}

constexpr double deg_to_rad(double deg) noexcept { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) noexcept { return rad * 180.0 / std::numbers::pi; }

}  // namespace fsd
