// SPDX-License-Identifier: MIT
#pragma once
// Planar rigid transform (x, y, yaw). A Pose2 maps points from its local frame to
// the parent frame: p_parent = R(yaw) p_local + t.
#include <Eigen/Core>
#include <cmath>

#include "fsd/core/angle.hpp"

namespace fsd {

template <typename T>
struct Pose2 {
  using Vec2 = Eigen::Matrix<T, 2, 1>;
  T x{0};
  T y{0};
  T yaw{0};

  Vec2 translation() const { return Vec2(x, y); }

  /// Local point -> parent frame.
  Vec2 transform(const Vec2& p) const {
    using std::cos;
    using std::sin;
    const T c = cos(yaw), s = sin(yaw);
    return Vec2(c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y);
  }
  /// Parent point -> local frame.
  Vec2 inverse_transform(const Vec2& p) const {
    using std::cos;
    using std::sin;
    const T c = cos(yaw), s = sin(yaw);
    const T dx = p.x() - x, dy = p.y() - y;
    return Vec2(c * dx + s * dy, -s * dx + c * dy);
  }
  /// (this * other): other expressed in this pose's parent frame.
  Pose2 compose(const Pose2& other) const {
    const Vec2 t = transform(other.translation());
    return {t.x(), t.y(), wrap_angle(T(yaw + other.yaw))};
  }
  Pose2 operator*(const Pose2& other) const { return compose(other); }
  Pose2 inverse() const {
    const Vec2 t = inverse_transform(Vec2(T(0), T(0)));
    return {t.x(), t.y(), wrap_angle(T(-yaw))};
  }
  template <typename U>
  Pose2<U> cast() const {
    return {U(x), U(y), U(yaw)};
  }
};

using Pose2d = Pose2<double>;
using Pose2f = Pose2<float>;

}  // namespace fsd
