// SPDX-License-Identifier: MIT
#pragma once
// ConeFitter: the cone position (x, y, z) in the vehicle frame that minimises the
// paper's three terms (paper, "Perception"):
//   sum_i |L_i (pi(p_i(x, y, z)) - k_i)|^2    keypoint reprojection, L_i^T L_i = Sigma_i^-1
//   lambda1 / x^2 * (x - d)^2                  stereo depth d (x = predicted depth)
//   lambda2 / (x^2 + y^2) * z^2                cone stands on the ground
// solved by Levenberg-Marquardt (ceres::TinySolver, fixed sizes, no allocation) with
// Jacobians by ceres::Jet autodiff. The covariance is the inverse Gauss-Newton Hessian
// (J^T J)^-1 of the whitened residuals at the optimum.
//
// "x" in the depth term is the depth along the camera's optical axis of the body
// surface at half height, which is what the stereo camera measures at the box
// midpoint; for a forward-looking camera it is the paper's x.
//
// Modes: keypoints + depth; mono (keypoints, no depth); depth only (no keypoints: the
// box centre supplies the bearing with a sigma proportional to the box size).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <ceres/jet.h>
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "fsd/core/status.hpp"
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/detection.hpp"
#include "fsd/perception/keypoint_noise.hpp"

namespace fsd::perception {

struct ConeFitterOptions {
  double depth_weight = 2500.0;    ///< lambda1: (1 / relative depth sigma)^2, 2 % -> 2500
  double ground_weight = 4.0e4;    ///< lambda2: (1 / relative height sigma)^2, 0.5 % -> 4e4
  double box_center_sigma = 0.15;  ///< depth-only mode: bearing sigma as a fraction of box height
  int max_iterations = 50;
  double min_depth_m = 0.5;        ///< depths and fits closer than this are rejected
  double max_depth_m = 80.0;       ///< depths and fits further than this are rejected

  bool valid(std::string* why = nullptr) const {
    const auto fail = [&](const char* m) { if (why) *why = m; return false; };
    if (!(depth_weight > 0.0) || !std::isfinite(depth_weight)) return fail("depth_weight must be > 0");
    if (!(ground_weight >= 0.0) || !std::isfinite(ground_weight)) return fail("ground_weight must be >= 0");
    if (!(box_center_sigma > 0.0)) return fail("box_center_sigma must be > 0");
    if (max_iterations < 1) return fail("max_iterations must be >= 1");
    if (!(min_depth_m > 0.0) || !(max_depth_m > min_depth_m)) return fail("need 0 < min_depth_m < max_depth_m");
    return true;
  }
};

enum class ConeFitMode : unsigned char { keypoints_and_depth, mono, depth_only };

struct ConeFit {
  Status status;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     ///< base centre, vehicle frame [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  ConeFitMode mode = ConeFitMode::mono;
  int iterations = 0;
  double final_cost = 0.0;
  std::size_t keypoints_used = 0;
};

namespace detail {

inline constexpr int kConeResiduals = 2 * static_cast<int>(kMaxConeKeypoints) + 2 + 1 + 1;

/// Whitened residuals of one cone; unused slots are zero so the size is fixed.
struct ConeCost {
  const PinholeCamera* camera = nullptr;
  const ConeKeypointModel* model = nullptr;
  std::array<Eigen::Vector2d, kMaxConeKeypoints> keypoints{};
  std::array<Eigen::Matrix2d, kMaxConeKeypoints> sqrt_info{};
  std::array<bool, kMaxConeKeypoints> use{};
  bool use_box = false;
  Eigen::Vector2d box_center = Eigen::Vector2d::Zero();
  double box_sqrt_info = 0.0;
  bool use_depth = false;
  double depth = 0.0, sqrt_lambda1 = 0.0, sqrt_lambda2 = 0.0;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    using std::sqrt;
    const Eigen::Matrix<T, 3, 1> base(p[0], p[1], p[2]);
    const Eigen::Vector3d& eye = camera->t_vehicle_camera;
    // A point behind the camera has no projection: a large constant residual makes
    // Levenberg-Marquardt reject the step instead of following a mirrored image.
    const auto project = [&](const Eigen::Matrix<T, 3, 1>& pv, T* out, const Eigen::Vector2d& target,
                             const Eigen::Matrix2d& L) {
      const Eigen::Matrix<T, 3, 1> pc = camera->to_camera(pv);
      if (pc.z() < T(0.05)) {
        out[0] = T(1e4);
        out[1] = T(1e4);
        return;
      }
      const Eigen::Matrix<T, 2, 1> e = camera->project_camera(pc) - target.cast<T>();
      out[0] = T(L(0, 0)) * e.x() + T(L(0, 1)) * e.y();
      out[1] = T(L(1, 0)) * e.x() + T(L(1, 1)) * e.y();
    };
    int k = 0;
    for (std::size_t i = 0; i < kMaxConeKeypoints; ++i, k += 2) {
      if (use[i]) {
        project(model->keypoint_position(i, base, eye), r + k, keypoints[i], sqrt_info[i]);
      } else {
        r[k] = T(0.0);
        r[k + 1] = T(0.0);
      }
    }
    if (use_box) {
      const Eigen::Matrix<T, 3, 1> centre = base + Eigen::Matrix<T, 3, 1>(T(0.0), T(0.0), T(0.5 * model->geometry.height_m));
      project(centre, r + k, box_center, Eigen::Matrix2d::Identity() * box_sqrt_info);
    } else {
      r[k] = T(0.0);
      r[k + 1] = T(0.0);
    }
    k += 2;
    if (use_depth) {
      const T x = camera->to_camera(model->depth_point(base, eye)).z();
      r[k] = T(sqrt_lambda1) * (x - T(depth)) / x;
    } else {
      r[k] = T(0.0);
    }
    ++k;
    r[k] = T(sqrt_lambda2) * base.z() / sqrt(base.x() * base.x() + base.y() * base.y() + T(1e-6));
    return true;
  }
};

}  // namespace detail

/// Fits cones of one camera. Construct once per camera (and again when the ground
/// alignment changes the extrinsics); fit() allocates nothing on the success path
/// (tested), only an error Status's message.
class ConeFitter {
 public:
  /// An invalid camera or options (the error names the field), or a keypoint covariance
  /// that is not finite and positive definite, is an error.
  static Expected<ConeFitter> create(PinholeCamera camera, const ConeFitterOptions& options = {},
                                     const KeypointNoise& small_noise = KeypointNoise{},
                                     const KeypointNoise& big_noise = KeypointNoise{}) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "ConeFitterOptions: " + why);
    if (!camera.valid(&why)) return Status(StatusCode::invalid_argument, "camera: " + why);
    ConeFitter f(std::move(camera), options);
    if (Status s = f.set_keypoint_noise(ConeSize::small, small_noise); !s.ok()) return s;
    if (Status s = f.set_keypoint_noise(ConeSize::big, big_noise); !s.ok()) return s;
    return f;
  }

  const PinholeCamera& camera() const noexcept { return camera_; }
  /// A new camera (the ground alignment changed the extrinsics); an invalid one is an
  /// error and leaves the fitter unchanged.
  Status set_camera(const PinholeCamera& c) {
    std::string why;
    if (!c.valid(&why)) return Status(StatusCode::invalid_argument, "camera: " + why);
    camera_ = c;
    return Status::ok_status();
  }
  const ConeFitterOptions& options() const noexcept { return options_; }

  /// Stores the square-root information L (L^T L = Sigma^-1) of each keypoint. A
  /// covariance that is not finite and positive definite is an error (the fitter's
  /// weights are unchanged).
  Status set_keypoint_noise(ConeSize size, const KeypointNoise& noise) {
    std::array<Eigen::Matrix2d, kMaxConeKeypoints> L;
    for (std::size_t i = 0; i < kMaxConeKeypoints; ++i) {
      const Eigen::Matrix2d& c = noise.covariance_px2[i];
      const Eigen::LLT<Eigen::Matrix2d> cov(c);
      if (!c.allFinite() || cov.info() != Eigen::Success || !(c(0, 1) == c(1, 0)))
        return Status(StatusCode::invalid_argument,
                      "keypoint noise: covariance " + std::to_string(i) + " is not finite and positive definite");
      const Eigen::LLT<Eigen::Matrix2d> llt(c.inverse());
      L[i] = Eigen::Matrix2d(llt.matrixU());
    }
    sqrt_info_[static_cast<std::size_t>(size)] = L;
    return Status::ok_status();
  }

  /// Fits one detection. depth_m: stereo depth of the box (NaN when there is none).
  ConeFit fit(const Detection& det, ConeSize size, double depth_m = NAN) const {
    ConeFit out;
    if (!det.box.finite() || det.box.empty()) return fail(out, StatusCode::invalid_argument, "box is empty or not finite");
    const CameraIntrinsics& K = camera_.intrinsics;
    if (det.box.x1 <= 0.0 || det.box.y1 <= 0.0 || det.box.x0 >= K.width || det.box.y0 >= K.height)
      return fail(out, StatusCode::out_of_range, "box is outside the image");
    const bool has_depth = std::isfinite(depth_m);
    if (has_depth && (depth_m < options_.min_depth_m || depth_m > options_.max_depth_m))
      return fail(out, StatusCode::out_of_range, "depth outside [min_depth_m, max_depth_m]");

    const ConeKeypointModel& model = ConeKeypointModel::of(size);
    detail::ConeCost cost;
    cost.camera = &camera_;
    cost.model = &model;
    for (std::size_t i = 0; i < model.count; ++i) {
      cost.use[i] = det.keypoint_valid[i] && det.keypoints[i].allFinite();
      cost.keypoints[i] = det.keypoints[i];
      cost.sqrt_info[i] = sqrt_info_[static_cast<std::size_t>(size)][i];
      out.keypoints_used += cost.use[i] ? 1u : 0u;
    }
    if (out.keypoints_used < 2 && !has_depth)
      return fail(out, StatusCode::unavailable, "needs at least 2 keypoints or a depth");
    if (out.keypoints_used < 2) {
      cost.use.fill(false);
      out.keypoints_used = 0;
      cost.use_box = true;
      cost.box_center = det.box.center();
      cost.box_sqrt_info = 1.0 / (options_.box_center_sigma * det.box.height());
    }
    cost.use_depth = has_depth;
    cost.depth = has_depth ? depth_m : 0.0;
    cost.sqrt_lambda1 = std::sqrt(options_.depth_weight);
    cost.sqrt_lambda2 = std::sqrt(options_.ground_weight);
    out.mode = !has_depth ? ConeFitMode::mono
                          : (out.keypoints_used > 0 ? ConeFitMode::keypoints_and_depth : ConeFitMode::depth_only);

    // Initial guess: along the box-centre ray at the stereo depth, or (mono) at the
    // range where the cone's height fills the box height.
    const double z0 = has_depth ? depth_m : K.fy * model.geometry.height_m / std::max(det.box.height(), 1.0);
    Eigen::Vector3d start = camera_.unproject(det.box.center(), std::clamp(z0, options_.min_depth_m, options_.max_depth_m));
    start.z() = 0.0;

    using Function = ceres::TinySolverAutoDiffFunction<detail::ConeCost, detail::kConeResiduals, 3>;
    const Function f(cost);
    ceres::TinySolver<Function> solver;
    solver.options.max_num_iterations = options_.max_iterations;
    solver.options.parameter_tolerance = 1e-10;
    solver.options.function_tolerance = 1e-10;
    Eigen::Vector3d x = start;
    const auto& summary = solver.Solve(f, &x);
    out.iterations = summary.iterations;
    out.final_cost = summary.final_cost;
    if (!x.allFinite() || !std::isfinite(summary.final_cost))
      return fail(out, StatusCode::numerical_error, "fit diverged");

    Eigen::Matrix<double, detail::kConeResiduals, 1> r;
    Eigen::Matrix<double, detail::kConeResiduals, 3> J;
    f(x.data(), r.data(), J.data());
    const Eigen::Matrix3d H = J.transpose() * J;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * ldlt.vectorD().maxCoeff()))
      return fail(out, StatusCode::numerical_error, "position not observable (singular Hessian)");
    out.covariance = ldlt.solve(Eigen::Matrix3d::Identity());
    out.position = x;
    const double depth = camera_.to_camera(model.depth_point(x, camera_.t_vehicle_camera)).z();
    if (depth < options_.min_depth_m || depth > options_.max_depth_m)
      return fail(out, StatusCode::out_of_range, "fitted cone outside [min_depth_m, max_depth_m]");
    return out;
  }

 private:
  ConeFitter(PinholeCamera camera, const ConeFitterOptions& options)
      : camera_(std::move(camera)), options_(options) {}

  static ConeFit& fail(ConeFit& f, StatusCode c, const char* m) {
    f.status = Status(c, m);
    return f;
  }
  PinholeCamera camera_;
  ConeFitterOptions options_;
  std::array<std::array<Eigen::Matrix2d, kMaxConeKeypoints>, 2> sqrt_info_{};
};

}  // namespace fsd::perception
