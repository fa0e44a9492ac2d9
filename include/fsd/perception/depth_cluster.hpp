// SPDX-License-Identifier: MIT
#pragma once
// Depth of a cone from the stereo depth image: the depths inside its bounding box are
// clustered (1-D, split where sorted depths jump), and the estimate is the mean of the
// cluster that contains the depth at the box midpoint (paper, "Perception"), so the
// background seen beside the cone does not bias it. The ground around a cone's base
// has the cone's own depth and grows continuously further up the box, so no depth gap
// separates it: with a ground-aligned camera (align_camera_to_ground), pixels lower
// than min_height_m above the ground are removed first (paper: the ground is
// extracted from the point cloud before the cones are).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::perception {

/// Non-owning view of a float depth image (depth along the optical axis in metres;
/// NaN, inf or <= 0 = no depth). Stride in elements.
struct DepthImageView {
  const float* data = nullptr;
  int width = 0, height = 0;
  std::size_t stride = 0;
  bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
  float at(int x, int y) const noexcept { return data[static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x)]; }
};

struct DepthClusterOptions {
  std::size_t max_samples = 1024;     ///< box pixels are subsampled on a grid to at most this
  double gap_abs_m = 0.15;            ///< sorted depths further apart than gap_abs + gap_rel * d split
  double gap_rel = 0.03;
  int midpoint_search_radius_px = 3;  ///< if the midpoint has no depth, nearest valid within this
  std::size_t min_cluster_size = 3;
  double min_height_m = 0.04;         ///< with a ground camera: samples below this height are ground

  bool valid(std::string* why = nullptr) const {
    const auto fail = [&](const char* m) { if (why) *why = m; return false; };
    if (max_samples < 4) return fail("max_samples must be >= 4");
    if (!(gap_abs_m > 0.0) || !(gap_rel >= 0.0)) return fail("gaps must be positive");
    if (midpoint_search_radius_px < 0) return fail("midpoint_search_radius_px must be >= 0");
    if (min_cluster_size < 1) return fail("min_cluster_size must be >= 1");
    return true;
  }
};

struct DepthEstimate {
  Status status;
  double depth_m = 0.0;        ///< mean depth of the chosen cluster
  double spread_m = 0.0;       ///< standard deviation inside the cluster
  std::size_t cluster_size = 0;
  std::size_t samples = 0;     ///< valid samples in the box
};

/// Reusable clusterer: the sample buffer is reserved once, estimate() allocates nothing
/// on the success path.
class DepthClusterer {
 public:
  /// Invalid options are an error naming the field.
  static Expected<DepthClusterer> create(const DepthClusterOptions& options) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "DepthClusterOptions: " + why);
    return DepthClusterer(options);
  }
  /// Default options.
  DepthClusterer() : DepthClusterer(DepthClusterOptions{}) {}
  const DepthClusterOptions& options() const noexcept { return options_; }

  /// `ground_camera`: the depth image's camera, aligned to the ground (vehicle z = 0),
  /// to drop ground pixels; nullptr keeps every pixel.
  DepthEstimate estimate(const DepthImageView& depth, const BoundingBox& box,
                         const PinholeCamera* ground_camera = nullptr) {
    DepthEstimate out;
    if (depth.empty() || depth.stride < static_cast<std::size_t>(depth.width))
      return fail(out, StatusCode::invalid_argument, "empty depth image");
    if (!box.finite() || box.empty()) return fail(out, StatusCode::invalid_argument, "box is empty or not finite");
    const PixelBox px{std::max(0, static_cast<int>(std::floor(box.x0))),
                      std::max(0, static_cast<int>(std::floor(box.y0))),
                      std::min(depth.width, static_cast<int>(std::ceil(box.x1))),
                      std::min(depth.height, static_cast<int>(std::ceil(box.y1)))};
    if (px.x1 <= px.x0 || px.y1 <= px.y0) return fail(out, StatusCode::out_of_range, "box is outside the depth image");
    const double mid_depth = midpoint_depth(depth, box, px);
    if (!std::isfinite(mid_depth)) return fail(out, StatusCode::unavailable, "no depth at the box midpoint");
    collect_samples(depth, px, ground_camera);
    out.samples = samples_.size();
    std::sort(samples_.begin(), samples_.end());
    const bool found = cluster_at(mid_depth, out);
    if (!found || out.cluster_size < options_.min_cluster_size) {
      // The midpoint sample fell between grid samples of a tiny cluster: use it alone.
      if (!found) {
        out.depth_m = mid_depth;
        out.cluster_size = 1;
      }
      if (out.cluster_size < options_.min_cluster_size)
        return fail(out, StatusCode::unavailable, "depth cluster at the midpoint is too small");
    }
    return out;
  }

 private:
  /// The box's pixels [x0, x1) x [y0, y1), clipped to the image.
  struct PixelBox {
    int x0, y0, x1, y1;
  };

  /// Depth at the box midpoint, or at the nearest usable pixel within the search radius
  /// (the first ring that has one); NaN when there is none.
  double midpoint_depth(const DepthImageView& depth, const BoundingBox& box, const PixelBox& px) const {
    const Eigen::Vector2d mid = box.center();
    const int mx = std::clamp(static_cast<int>(std::lround(mid.x())), px.x0, px.x1 - 1);
    const int my = std::clamp(static_cast<int>(std::lround(mid.y())), px.y0, px.y1 - 1);
    double mid_depth = NAN;
    for (int r = 0; r <= options_.midpoint_search_radius_px && !std::isfinite(mid_depth); ++r) {
      double best = INFINITY;
      for (int y = std::max(px.y0, my - r); y <= std::min(px.y1 - 1, my + r); ++y)
        for (int x = std::max(px.x0, mx - r); x <= std::min(px.x1 - 1, mx + r); ++x) {
          const float d = depth.at(x, y);
          const double dist = std::hypot(x - mx, y - my);
          if (usable(d) && dist < best) {
            best = dist;
            mid_depth = d;
          }
        }
    }
    return mid_depth;
  }

  /// The usable depths of the box into samples_, on a grid that keeps the cost bounded
  /// for big (near) boxes; with a ground camera, without the ground pixels.
  void collect_samples(const DepthImageView& depth, const PixelBox& px, const PinholeCamera* ground_camera) {
    const double area = static_cast<double>(px.x1 - px.x0) * static_cast<double>(px.y1 - px.y0);
    const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / static_cast<double>(options_.max_samples)))));
    samples_.clear();
    for (int y = px.y0; y < px.y1; y += step)
      for (int x = px.x0; x < px.x1 && samples_.size() < samples_.capacity(); x += step) {
        const float d = depth.at(x, y);
        if (!usable(d)) continue;
        if (ground_camera != nullptr) {
          const Eigen::Vector2d n = ground_camera->undistort(Eigen::Vector2d(x, y), 8);
          const Eigen::Vector3d p = ground_camera->to_vehicle(Eigen::Vector3d(n.x() * d, n.y() * d, d));
          if (p.z() < options_.min_height_m) continue;
        }
        samples_.push_back(d);
      }
  }

  /// Walks the sorted depths; the cluster is the run of small gaps around mid_depth. Its
  /// mean, spread and size go into `out`; false when no run contains mid_depth.
  bool cluster_at(double mid_depth, DepthEstimate& out) const {
    std::size_t begin = 0;
    for (std::size_t i = 0; i <= samples_.size(); ++i) {
      const bool split = i == samples_.size() ||
                         (i > 0 && samples_[i] - samples_[i - 1] > options_.gap_abs_m + options_.gap_rel * samples_[i - 1]);
      if (!split) continue;
      if (i > begin && samples_[begin] <= mid_depth + 1e-6 && samples_[i - 1] >= mid_depth - 1e-6) {
        double sum = 0.0, sq = 0.0;
        for (std::size_t k = begin; k < i; ++k) {
          sum += samples_[k];
          sq += static_cast<double>(samples_[k]) * samples_[k];
        }
        const double n = static_cast<double>(i - begin);
        out.depth_m = sum / n;
        out.spread_m = std::sqrt(std::max(0.0, sq / n - out.depth_m * out.depth_m));
        out.cluster_size = i - begin;
        return true;
      }
      begin = i;
    }
    return false;
  }

  explicit DepthClusterer(const DepthClusterOptions& options) : options_(options) {
    samples_.reserve(options_.max_samples + 64);
  }

  static bool usable(float d) noexcept { return std::isfinite(d) && d > 0.0f; }
  static DepthEstimate& fail(DepthEstimate& e, StatusCode c, const char* m) {
    e.status = Status(c, m);
    return e;
  }
  DepthClusterOptions options_;
  std::vector<float> samples_;
};

}  // namespace fsd::perception
