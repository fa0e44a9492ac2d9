// SPDX-License-Identifier: MIT
#pragma once
// Synthetic camera for tests and the simulator: renders FS cones (body, stripes, base
// plate) seen by a calibrated camera over a flat grey ground and a sky, plus the
// stereo depth image, with configurable noise.
//
// Cones are drawn as bands between the stripe heights, each band the quadrilateral of
// its silhouette points (ConeKeypointModel, so the rendered stripe corners are the
// model keypoints) far-to-near (painter's algorithm, so nearer cones occlude). The
// base plate is drawn in a darkened body colour (a simplification that makes the
// body/plate junction visible to the classical detector).
//
// Depth noise follows the stereo error model: sigma(z) = sigma_at_20m * (z / 20)^2,
// split into a per-cone offset (stereo matching errors are correlated over an object,
// so averaging a cluster does not remove them) and a per-pixel part.
#include <opencv2/core.hpp>

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::vision {

/// A cone to render: colour and base centre in the vehicle frame.
struct SceneCone {
  ConeColor colour = ConeColor::blue;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
};

struct SyntheticCameraOptions {
  double pixel_noise_sigma = 3.0;       ///< image noise, grey levels
  double depth_sigma_at_20m_m = 0.4;    ///< stereo depth sigma at 20 m (quadratic in range)
  double depth_pixel_fraction = 0.3;    ///< share of the depth sigma that is per-pixel
  double max_depth_m = 60.0;            ///< ground further away gets no depth (sky colour)
  bool render_depth = true;
  std::uint32_t seed = 1;

  bool valid(std::string* why = nullptr) const;
};

/// One rendered frame and its ground truth.
struct SyntheticFrame {
  cv::Mat image;   ///< CV_8UC3, BGR
  cv::Mat depth;   ///< CV_32FC1, depth along the optical axis [m]; NaN = no depth
  std::vector<perception::Detection> truth;  ///< ideal detections of the visible cones
  std::vector<std::size_t> truth_cone;       ///< index into the rendered cone list
};

class SyntheticCamera {
 public:
  /// Precomputes the background (ground, sky) and its depth for this camera. An invalid
  /// camera or options are an error naming the field.
  static Expected<SyntheticCamera> create(const perception::PinholeCamera& camera,
                                          const SyntheticCameraOptions& options = {});

  const perception::PinholeCamera& camera() const noexcept { return camera_; }

  /// Renders the cones; non-finite cone positions -> status.
  Status render(std::span<const SceneCone> cones, SyntheticFrame& frame);

  /// BGR colours the renderer uses (the classical detector's defaults match them).
  static cv::Scalar body_colour(ConeColor c);
  static cv::Scalar stripe_colour(ConeColor c);

 private:
  SyntheticCamera(const perception::PinholeCamera& camera, const SyntheticCameraOptions& options);
  // render(): the cones far to near (each painted with its depth), then the noise.
  // `unit` is the frame's one standard normal distribution (draws in cone order).
  std::vector<std::size_t> far_to_near(std::span<const SceneCone> cones) const;
  void render_cone(const SceneCone& cone, std::size_t idx, cv::Mat& ids, SyntheticFrame& frame,
                   std::normal_distribution<double>& unit);
  void paint_cone_depth(const perception::Detection& det, const cv::Mat& ids, std::uint16_t id, double zc,
                        double offset, double sigma, SyntheticFrame& frame, std::normal_distribution<double>& unit);
  void add_ground_depth_noise(const cv::Mat& ids, SyntheticFrame& frame) const;
  void add_pixel_noise(SyntheticFrame& frame) const;
  static void sort_truth_by_cone(SyntheticFrame& frame);

  perception::PinholeCamera camera_;
  SyntheticCameraOptions options_;
  cv::Mat background_, background_depth_;
  std::mt19937 rng_;
};

}  // namespace fsd::vision
