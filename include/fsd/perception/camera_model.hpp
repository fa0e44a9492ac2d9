// SPDX-License-Identifier: MIT
#pragma once
// Pinhole camera with OpenCV-compatible distortion (k1, k2, k3, p1, p2) and its
// extrinsics in the vehicle frame (ISO 8855: x forward, y left, z up).
//
// Camera frame is OpenCV's: x right, y down, z along the optical axis. Every
// function is a template on the scalar so the ConeFitter can autodiff through
// the projection with ceres::Jet.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace fsd::perception {

/// Intrinsics in pixels; distortion coefficients in OpenCV's order and meaning.
struct CameraIntrinsics {
  double fx = 1000.0, fy = 1000.0;  ///< focal lengths [px]
  double cx = 960.0, cy = 600.0;    ///< principal point [px]
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;  ///< radial distortion
  double p1 = 0.0, p2 = 0.0;            ///< tangential distortion
  int width = 1920, height = 1200;      ///< image size [px]

  bool valid(std::string* why = nullptr) const {
    const auto fail = [&](const char* m) { if (why) *why = m; return false; };
    if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy))
      return fail("focal lengths must be positive and finite");
    if (!std::isfinite(cx) || !std::isfinite(cy)) return fail("principal point must be finite");
    if (!std::isfinite(k1) || !std::isfinite(k2) || !std::isfinite(k3) || !std::isfinite(p1) ||
        !std::isfinite(p2))
      return fail("distortion coefficients must be finite");
    if (width <= 0 || height <= 0) return fail("image size must be positive");
    return true;
  }
};

/// Rotation that maps camera-frame vectors to the vehicle frame for a camera whose
/// optical axis points along vehicle x after yaw (left positive), pitch (down
/// positive) and roll about the optical axis.
inline Eigen::Matrix3d camera_to_vehicle_rotation(double yaw_rad, double pitch_down_rad = 0.0,
                                                  double roll_rad = 0.0) {
  Eigen::Matrix3d base;  // columns: camera x, y, z axes expressed in the vehicle frame
  base << 0.0, 0.0, 1.0,
         -1.0, 0.0, 0.0,
          0.0, -1.0, 0.0;
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_down_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
             .toRotationMatrix() *
         base;
}

/// A calibrated camera: intrinsics plus pose in the vehicle frame.
struct PinholeCamera {
  CameraIntrinsics intrinsics;
  Eigen::Matrix3d R_vehicle_camera = camera_to_vehicle_rotation(0.0);  ///< camera -> vehicle
  Eigen::Vector3d t_vehicle_camera = Eigen::Vector3d(0.0, 0.0, 1.0);  ///< camera centre [m]

  bool valid(std::string* why = nullptr) const {
    if (!intrinsics.valid(why)) return false;
    const double orth = (R_vehicle_camera.transpose() * R_vehicle_camera -
                         Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orth < 1e-6) || !t_vehicle_camera.allFinite()) {
      if (why) *why = "extrinsic rotation must be orthonormal and the position finite";
      return false;
    }
    return true;
  }

  /// Vehicle-frame point -> camera frame.
  template <typename T>
  Eigen::Matrix<T, 3, 1> to_camera(const Eigen::Matrix<T, 3, 1>& p_vehicle) const {
    const Eigen::Matrix<T, 3, 1> d = p_vehicle - t_vehicle_camera.cast<T>();
    return R_vehicle_camera.transpose().cast<T>() * d;
  }
  /// Camera-frame point -> vehicle frame.
  template <typename T>
  Eigen::Matrix<T, 3, 1> to_vehicle(const Eigen::Matrix<T, 3, 1>& p_camera) const {
    return R_vehicle_camera.cast<T>() * p_camera + t_vehicle_camera.cast<T>();
  }

  /// Applies the OpenCV distortion model to normalised coordinates (x/z, y/z).
  template <typename T>
  Eigen::Matrix<T, 2, 1> distort(const Eigen::Matrix<T, 2, 1>& n) const {
    const CameraIntrinsics& k = intrinsics;
    const T x = n.x(), y = n.y();
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (T(k.k1) + r2 * (T(k.k2) + r2 * T(k.k3)));
    return {x * radial + T(2.0 * k.p1) * x * y + T(k.p2) * (r2 + T(2.0) * x * x),
            y * radial + T(k.p1) * (r2 + T(2.0) * y * y) + T(2.0 * k.p2) * x * y};
  }

  /// Camera-frame point -> pixel. The point must be in front (z > 0); callers check
  /// with in_front() because a Jet-friendly function cannot branch on validity cheaply.
  template <typename T>
  Eigen::Matrix<T, 2, 1> project_camera(const Eigen::Matrix<T, 3, 1>& p_camera) const {
    const Eigen::Matrix<T, 2, 1> n(p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z());
    const Eigen::Matrix<T, 2, 1> d = distort(n);
    return {T(intrinsics.fx) * d.x() + T(intrinsics.cx), T(intrinsics.fy) * d.y() + T(intrinsics.cy)};
  }
  /// Vehicle-frame point -> pixel.
  template <typename T>
  Eigen::Matrix<T, 2, 1> project(const Eigen::Matrix<T, 3, 1>& p_vehicle) const {
    return project_camera(to_camera(p_vehicle));
  }
  bool in_front(const Eigen::Vector3d& p_vehicle, double min_depth_m = 0.05) const {
    return to_camera(p_vehicle).z() > min_depth_m;
  }
  bool in_image(const Eigen::Vector2d& px) const noexcept {
    return px.x() >= 0.0 && px.y() >= 0.0 && px.x() < intrinsics.width && px.y() < intrinsics.height;
  }

  /// Pixel -> normalised undistorted coordinates (x/z, y/z), by the same fixed-point
  /// iteration OpenCV's undistortPoints uses; exact to ~1e-9 for moderate distortion.
  Eigen::Vector2d undistort(const Eigen::Vector2d& px, int iterations = 20) const {
    const CameraIntrinsics& k = intrinsics;
    const Eigen::Vector2d d((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy);
    Eigen::Vector2d n = d;
    for (int i = 0; i < iterations; ++i) {
      const double x = n.x(), y = n.y(), r2 = x * x + y * y;
      const double radial = 1.0 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
      const double dx = 2.0 * k.p1 * x * y + k.p2 * (r2 + 2.0 * x * x);
      const double dy = k.p1 * (r2 + 2.0 * y * y) + 2.0 * k.p2 * x * y;
      n = Eigen::Vector2d((d.x() - dx) / radial, (d.y() - dy) / radial);
    }
    return n;
  }
  /// Pixel + depth along the optical axis -> camera-frame point.
  Eigen::Vector3d unproject_camera(const Eigen::Vector2d& px, double depth_m) const {
    const Eigen::Vector2d n = undistort(px);
    return {n.x() * depth_m, n.y() * depth_m, depth_m};
  }
  /// Pixel + depth along the optical axis -> vehicle-frame point.
  Eigen::Vector3d unproject(const Eigen::Vector2d& px, double depth_m) const {
    return to_vehicle(unproject_camera(px, depth_m));
  }
  /// Unit ray through a pixel, in the vehicle frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& px) const {
    const Eigen::Vector2d n = undistort(px);
    return (R_vehicle_camera * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
  }
};

}  // namespace fsd::perception
