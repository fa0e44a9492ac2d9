// SPDX-License-Identifier: MIT
#pragma once
// Cone keypoint model: where the easy-to-detect points of an FS cone (the tip, the
// corners of the stripes, the base corners) are in a cone-local frame.
//
// Dimensions from the Formula Student rules: small cone 228 x 228 mm base, 325 mm high; big
// orange 285 x 285 mm base, 505 mm high. Stripe heights and body radii are not in the
// rules; the values below are measured-photo estimates and are Options so a team can
// enter its own measurements.
//
// Corners of a stripe are silhouette points: seen from the camera they lie on the
// left and right edge of the cone body, i.e. at +-r(h) along the horizontal direction
// perpendicular to the viewing ray. So a keypoint is (height, side), side -1 = left in
// the image, 0 = on the axis, +1 = right; its 3D position depends on the viewing
// direction, and keypoint_position() is templated so the fitter can autodiff it.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>

#include "fsd/core/cone.hpp"

namespace fsd::perception {

inline constexpr std::size_t kMaxConeKeypoints = 11;  ///< big cone: tip + 2 stripes x 4 + 2 base

enum class ConeSize : unsigned char { small = 0, big };

constexpr ConeSize cone_size(ConeColor c) noexcept {
  return c == ConeColor::orange_big ? ConeSize::big : ConeSize::small;
}

/// Body of revolution: radius falls linearly from base_radius_m at z = 0 to
/// top_radius_m at z = height_m; stripes are [z0, z1) bands.
struct ConeGeometry {
  double height_m = 0.325;
  double base_half_width_m = 0.114;  ///< half of the square base plate
  double base_plate_height_m = 0.01;
  double base_radius_m = 0.095;      ///< body radius at the base plate
  double top_radius_m = 0.02;        ///< flattened tip
  int stripes = 1;
  std::array<double, 2> stripe_z0_m{0.13, 0.0};
  std::array<double, 2> stripe_z1_m{0.21, 0.0};

  template <typename T>
  T radius_at(T z) const {
    return T(base_radius_m) + (T(top_radius_m) - T(base_radius_m)) * (z / T(height_m));
  }
  static ConeGeometry small() { return {}; }
  static ConeGeometry big() {
    ConeGeometry g;
    g.height_m = 0.505;
    g.base_half_width_m = 0.1425;
    g.base_radius_m = 0.125;
    g.top_radius_m = 0.025;
    g.stripes = 2;
    g.stripe_z0_m = {0.19, 0.32};
    g.stripe_z1_m = {0.27, 0.40};
    return g;
  }
};

/// One keypoint: height on the body and side of the silhouette (-1 left in the image,
/// 0 on the axis, +1 right in the image).
struct KeypointDef {
  double z_m = 0.0;
  int side = 0;
};

/// Keypoints of one cone type, in a fixed order:
/// 0 tip; then per stripe: lower-left, lower-right, upper-left, upper-right; then
/// base-left, base-right (where the body meets the base plate).
struct ConeKeypointModel {
  ConeGeometry geometry;
  std::array<KeypointDef, kMaxConeKeypoints> keypoints{};
  std::size_t count = 0;

  static ConeKeypointModel from_geometry(const ConeGeometry& g) {
    ConeKeypointModel m;
    m.geometry = g;
    m.keypoints[m.count++] = {g.height_m, 0};
    for (int s = 0; s < g.stripes; ++s) {
      m.keypoints[m.count++] = {g.stripe_z0_m[s], -1};
      m.keypoints[m.count++] = {g.stripe_z0_m[s], +1};
      m.keypoints[m.count++] = {g.stripe_z1_m[s], -1};
      m.keypoints[m.count++] = {g.stripe_z1_m[s], +1};
    }
    m.keypoints[m.count++] = {g.base_plate_height_m, -1};
    m.keypoints[m.count++] = {g.base_plate_height_m, +1};
    return m;
  }
  static const ConeKeypointModel& small() {
    static const ConeKeypointModel m = from_geometry(ConeGeometry::small());
    return m;
  }
  static const ConeKeypointModel& big() {
    static const ConeKeypointModel m = from_geometry(ConeGeometry::big());
    return m;
  }
  static const ConeKeypointModel& of(ConeSize s) { return s == ConeSize::big ? big() : small(); }

  /// Horizontal unit vector pointing to the image's right as seen from `eye` looking at
  /// the cone at `base` (vehicle frame, z up): right = view x up.
  template <typename T>
  static Eigen::Matrix<T, 3, 1> lateral_axis(const Eigen::Matrix<T, 3, 1>& base,
                                             const Eigen::Vector3d& eye) {
    using std::sqrt;
    const T vx = base.x() - T(eye.x()), vy = base.y() - T(eye.y());
    const T n = sqrt(vx * vx + vy * vy + T(1e-12));
    return {vy / n, -vx / n, T(0.0)};
  }
  /// Vehicle-frame position of keypoint i of a cone whose base centre is `base`, seen
  /// from a camera at `eye`.
  template <typename T>
  Eigen::Matrix<T, 3, 1> keypoint_position(std::size_t i, const Eigen::Matrix<T, 3, 1>& base,
                                           const Eigen::Vector3d& eye) const {
    const KeypointDef& k = keypoints[i];
    const Eigen::Matrix<T, 3, 1> right = lateral_axis(base, eye);
    const T r = k.side == 0 ? T(0.0) : T(static_cast<double>(k.side)) * geometry.radius_at(T(k.z_m));
    return base + right * r + Eigen::Matrix<T, 3, 1>(T(0.0), T(0.0), T(k.z_m));
  }
  /// The point the stereo depth at the box midpoint sees: the body surface facing the
  /// camera at half height.
  template <typename T>
  Eigen::Matrix<T, 3, 1> depth_point(const Eigen::Matrix<T, 3, 1>& base, const Eigen::Vector3d& eye) const {
    using std::sqrt;
    const T zh = T(0.5 * geometry.height_m);
    const T vx = base.x() - T(eye.x()), vy = base.y() - T(eye.y());
    const T n = sqrt(vx * vx + vy * vy + T(1e-12));
    const T r = geometry.radius_at(zh);
    return {base.x() - r * vx / n, base.y() - r * vy / n, base.z() + zh};
  }
};

}  // namespace fsd::perception
