// SPDX-License-Identifier: MIT
#pragma once
// Ground plane from a (stereo) point cloud: RANSAC on 3-point hypotheses, scored on
// a fixed random subset, then least-squares refinement on all inliers; and the
// camera pose relative to that plane (paper, "Perception": RANSAC ground, then the
// pose of the stereo camera relative to the ground).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <string>

#include "fsd/core/status.hpp"
#include "fsd/perception/camera_model.hpp"

namespace fsd::perception {

/// Plane n . p + offset = 0 with |n| = 1.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  double distance(const Eigen::Vector3d& p) const noexcept { return normal.dot(p) + offset; }
};

struct GroundPlaneOptions {
  int max_iterations = 100;           ///< RANSAC hypotheses
  double inlier_threshold_m = 0.03;   ///< point-to-plane distance of an inlier
  double min_inlier_fraction = 0.3;   ///< fewer inliers than this fraction -> no plane
  std::size_t min_points = 50;        ///< fewer finite points -> error
  std::size_t score_sample_size = 4096;  ///< hypotheses are scored on this many random points
  int refine_iterations = 2;          ///< least-squares refits (inliers recomputed each time)
  /// Expected up direction in the cloud's frame (zero: no prior). Hypotheses whose
  /// normal deviates more than max_tilt_rad are rejected, so a wall never wins.
  Eigen::Vector3d prior_normal = Eigen::Vector3d::Zero();
  double max_tilt_rad = 0.5;          ///< allowed deviation from prior_normal
  std::uint32_t seed = 1;             ///< RANSAC sampling seed (deterministic)

  bool valid(std::string* why = nullptr) const {
    const auto fail = [&](const char* m) { if (why) *why = m; return false; };
    if (max_iterations < 1) return fail("max_iterations must be >= 1");
    if (!(inlier_threshold_m > 0.0)) return fail("inlier_threshold_m must be > 0");
    if (!(min_inlier_fraction > 0.0 && min_inlier_fraction <= 1.0))
      return fail("min_inlier_fraction must be in (0, 1]");
    if (min_points < 3) return fail("min_points must be >= 3");
    if (score_sample_size < 3) return fail("score_sample_size must be >= 3");
    if (refine_iterations < 0) return fail("refine_iterations must be >= 0");
    if (!prior_normal.allFinite() || !(max_tilt_rad > 0.0)) return fail("bad normal prior");
    return true;
  }
};

struct GroundPlaneResult {
  Status status;
  Plane plane;                  ///< normal oriented towards prior_normal (or the origin side)
  std::size_t inliers = 0;      ///< inliers of the refined plane
  std::size_t finite_points = 0;
  double rms_m = 0.0;           ///< RMS distance of the inliers
};

namespace detail {
/// Least-squares plane through the inliers of `plane`: centroid + smallest eigenvector.
inline bool refit_plane(std::span<const Eigen::Vector3d> points, double threshold, Plane& plane,
                        std::size_t& inliers, double& rms) noexcept {
  // One pass, moments taken about the current plane's foot point so that the
  // E[pp^T] - cc^T subtraction does not cancel catastrophically far from the origin.
  const Eigen::Vector3d anchor = -plane.offset * plane.normal;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite() || std::abs(plane.distance(p)) > threshold) continue;
    const Eigen::Vector3d q = p - anchor;
    sum += q;
    outer.noalias() += q * q.transpose();
    ++n;
  }
  if (n < 3) return false;
  const Eigen::Vector3d cq = sum / static_cast<double>(n);
  const Eigen::Matrix3d cov = outer / static_cast<double>(n) - cq * cq.transpose();
  const Eigen::Vector3d c = cq + anchor;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d normal = es.eigenvectors().col(0);
  if (normal.dot(plane.normal) < 0.0) normal = -normal;
  plane.normal = normal;
  plane.offset = -normal.dot(c);
  inliers = n;
  rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  return true;
}
}  // namespace detail

/// RANSAC + least squares. Allocation-free on the success path (the only allocation
/// is an error Status's message).
inline GroundPlaneResult fit_ground_plane(std::span<const Eigen::Vector3d> points,
                                          const GroundPlaneOptions& options = {}) {
  GroundPlaneResult result;
  std::string why;
  if (!options.valid(&why)) {
    result.status = Status(StatusCode::invalid_argument, why);
    return result;
  }
  for (const Eigen::Vector3d& p : points) result.finite_points += p.allFinite() ? 1u : 0u;
  if (result.finite_points < options.min_points) {
    result.status = Status(StatusCode::invalid_argument, "too few finite points for a ground plane");
    return result;
  }
  const bool use_prior = options.prior_normal.squaredNorm() > 0.0;
  const Eigen::Vector3d prior = use_prior ? options.prior_normal.normalized() : Eigen::Vector3d::Zero();
  const double min_cos_tilt = std::cos(options.max_tilt_rad);

  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  const auto random_finite = [&]() -> const Eigen::Vector3d& {
    for (;;) {
      const Eigen::Vector3d& p = points[pick(rng)];
      if (p.allFinite()) return p;
    }
  };
  // The same random subset scores every hypothesis, so the best one is chosen fairly
  // and the cost is independent of the cloud size.
  const std::size_t sample = std::min(options.score_sample_size, points.size());
  const std::uint32_t subset_seed = static_cast<std::uint32_t>(rng());

  Plane best;
  std::size_t best_score = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Vector3d& a = random_finite();
    const Eigen::Vector3d& b = random_finite();
    const Eigen::Vector3d& c = random_finite();
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (!(norm > 1e-9)) continue;  // degenerate (collinear) sample
    n /= norm;
    if (use_prior) {
      if (n.dot(prior) < 0.0) n = -n;
      if (n.dot(prior) < min_cos_tilt) continue;
    }
    const Plane h{n, -n.dot(a)};
    std::mt19937 sub(subset_seed);
    std::size_t score = 0;
    for (std::size_t i = 0; i < sample; ++i) {
      const Eigen::Vector3d& p = sample == points.size() ? points[i] : points[pick(sub)];
      score += (p.allFinite() && std::abs(h.distance(p)) <= options.inlier_threshold_m) ? 1u : 0u;
    }
    if (score > best_score) {
      best_score = score;
      best = h;
    }
  }
  if (best_score < 3) {
    result.status = Status(StatusCode::not_found, "no plane hypothesis found");
    return result;
  }
  // Orient the normal: towards the prior, else towards the cloud origin (the sensor).
  if (!use_prior && best.offset < 0.0) best = Plane{-best.normal, -best.offset};
  std::size_t inliers = 0;
  double rms = 0.0;
  if (!detail::refit_plane(points, options.inlier_threshold_m, best, inliers, rms)) {
    result.status = Status(StatusCode::not_found, "no plane: too few inliers");
    return result;
  }
  for (int i = 0; i < options.refine_iterations; ++i)
    detail::refit_plane(points, options.inlier_threshold_m, best, inliers, rms);
  result.plane = best;
  result.inliers = inliers;
  result.rms_m = rms;
  if (static_cast<double>(inliers) < options.min_inlier_fraction * static_cast<double>(result.finite_points)) {
    result.status = Status(StatusCode::not_found, "no dominant plane in the cloud");
    return result;
  }
  return result;
}

/// Camera pose relative to the ground: height and the rotation that makes the
/// ground plane z = 0 in the vehicle frame. `ground_in_camera` is the plane fitted
/// in the camera frame; yaw and the horizontal position come from calibration.
/// Returns the camera with R_vehicle_camera and t_vehicle_camera.z() replaced.
inline Expected<PinholeCamera> align_camera_to_ground(const PinholeCamera& camera,
                                                       const Plane& ground_in_camera,
                                                       double yaw_rad) {
  Eigen::Vector3d up = ground_in_camera.normal;
  double height = ground_in_camera.offset;  // distance of the camera centre from the plane
  if (!up.allFinite() || !std::isfinite(height) || std::abs(up.norm() - 1.0) > 1e-6)
    return Status(StatusCode::invalid_argument, "ground plane must have a finite unit normal");
  if (height < 0.0) {
    up = -up;
    height = -height;
  }
  // The optical axis projected onto the ground is the camera's heading.
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d forward = axis - axis.dot(up) * up;
  if (!(forward.norm() > 1e-3)) return Status(StatusCode::invalid_argument, "camera looks straight at the ground");
  forward.normalize();
  const Eigen::Vector3d left = up.cross(forward);
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Eigen::Matrix3d R_camera_vehicle;  // columns: vehicle axes in the camera frame
  R_camera_vehicle.col(0) = c * forward - s * left;
  R_camera_vehicle.col(1) = s * forward + c * left;
  R_camera_vehicle.col(2) = up;
  PinholeCamera out = camera;
  out.R_vehicle_camera = R_camera_vehicle.transpose();
  out.t_vehicle_camera.z() = height;
  return out;
}

}  // namespace fsd::perception
