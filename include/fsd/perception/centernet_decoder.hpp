// SPDX-License-Identifier: MIT
#pragma once
// Decoding of CenterNet-style detector outputs (paper, "Perception": CenterNet gives
// bounding boxes and keypoints of all cones in one shot) from plain float tensors, so
// it is testable without a network and independent of the inference runtime.
//
// Heads (CHW, output resolution = input / stride):
//   heatmap   C x H x W   per-class centre score (probability, or logit if heatmap_is_logit)
//   size      2 x H x W   box width, height in output pixels
//   offset    2 x H x W   sub-pixel centre offset in output pixels
//   keypoints 2K x H x W  (dx_k, dy_k) of keypoint k from the integer centre, output pixels
// A centre is a local maximum of the class-wise maximum heatmap in its 3x3 window
// (CenterNet's max-pool NMS); the colour scores are all class scores at the peak.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::perception {

/// Non-owning CHW float tensor.
struct TensorView {
  const float* data = nullptr;
  int channels = 0, height = 0, width = 0;
  float at(int c, int y, int x) const noexcept {
    return data[(static_cast<std::size_t>(c) * static_cast<std::size_t>(height) + static_cast<std::size_t>(y)) *
                    static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  bool empty() const noexcept { return data == nullptr || channels <= 0 || height <= 0 || width <= 0; }
};

struct CenterNetHeads {
  TensorView heatmap, size, offset, keypoints;
};

struct CenterNetOptions {
  float score_threshold = 0.3f;   ///< minimum centre score
  std::size_t max_detections = 100;
  double stride = 4.0;            ///< input pixels per output pixel
  bool heatmap_is_logit = false;  ///< apply a sigmoid to the heatmap first
  /// Cone colour of each heatmap channel.
  std::array<ConeColor, kConeColorCount> class_colours{ConeColor::blue, ConeColor::yellow, ConeColor::orange_small,
                                                       ConeColor::orange_big, ConeColor::unknown};

  bool valid(std::string* why = nullptr) const {
    const auto fail = [&](const char* m) { if (why) *why = m; return false; };
    if (!(score_threshold >= 0.0f && score_threshold <= 1.0f)) return fail("score_threshold must be in [0, 1]");
    if (max_detections == 0) return fail("max_detections must be >= 1");
    if (!(stride > 0.0)) return fail("stride must be > 0");
    return true;
  }
};

/// Reusable decoder; candidate storage reserved for max_detections.
class CenterNetDecoder {
 public:
  /// Invalid options are an error naming the field.
  static Expected<CenterNetDecoder> create(const CenterNetOptions& options) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "CenterNetOptions: " + why);
    return CenterNetDecoder(options);
  }
  /// Default options.
  CenterNetDecoder() : CenterNetDecoder(CenterNetOptions{}) {}
  const CenterNetOptions& options() const noexcept { return options_; }

  Status decode(const CenterNetHeads& h, std::vector<Detection>& out) {
    out.clear();
    if (h.heatmap.empty() || h.size.empty() || h.offset.empty())
      return Status(StatusCode::invalid_argument, "heatmap, size and offset heads are required");
    const int H = h.heatmap.height, W = h.heatmap.width;
    const auto same = [&](const TensorView& t) { return t.height == H && t.width == W; };
    if (!same(h.size) || !same(h.offset) || h.size.channels < 2 || h.offset.channels < 2)
      return Status(StatusCode::invalid_argument, "size/offset heads must be 2 x H x W like the heatmap");
    if (!h.keypoints.empty() && (!same(h.keypoints) || h.keypoints.channels % 2 != 0))
      return Status(StatusCode::invalid_argument, "keypoint head must be 2K x H x W");
    if (h.heatmap.channels > static_cast<int>(kConeColorCount))
      return Status(StatusCode::invalid_argument, "more heatmap classes than cone colours");

    candidates_.clear();
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const float s = score(h.heatmap, y, x);
        if (!(s >= options_.score_threshold)) continue;  // also rejects NaN
        bool peak = true;
        for (int dy = -1; dy <= 1 && peak; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int yy = y + dy, xx = x + dx;
            if ((dy == 0 && dx == 0) || yy < 0 || xx < 0 || yy >= H || xx >= W) continue;
            const float n = score(h.heatmap, yy, xx);
            // Ties go to the first pixel in raster order, so a flat peak gives one centre.
            if (n > s || (n == s && (dy < 0 || (dy == 0 && dx < 0)))) {
              peak = false;
              break;
            }
          }
        if (!peak) continue;
        insert({s, x, y});
      }
    out.reserve(candidates_.size());
    const int K = h.keypoints.empty() ? 0 : std::min(h.keypoints.channels / 2, static_cast<int>(kMaxConeKeypoints));
    for (const Candidate& c : candidates_) {
      const double ox = h.offset.at(0, c.y, c.x), oy = h.offset.at(1, c.y, c.x);
      const double bw = h.size.at(0, c.y, c.x), bh = h.size.at(1, c.y, c.x);
      if (!std::isfinite(ox) || !std::isfinite(oy) || !(bw > 0.0) || !(bh > 0.0) || !std::isfinite(bw) || !std::isfinite(bh))
        continue;  // a broken regression output is no detection
      Detection d;
      const double cx = (c.x + ox) * options_.stride, cy = (c.y + oy) * options_.stride;
      d.box = {cx - 0.5 * bw * options_.stride, cy - 0.5 * bh * options_.stride, cx + 0.5 * bw * options_.stride,
               cy + 0.5 * bh * options_.stride};
      d.score = c.score;
      for (int k = 0; k < h.heatmap.channels; ++k)
        d.colour_scores[static_cast<std::size_t>(options_.class_colours[static_cast<std::size_t>(k)])] =
            class_score(h.heatmap, k, c.y, c.x);
      for (int k = 0; k < K; ++k) {
        const double kx = h.keypoints.at(2 * k, c.y, c.x), ky = h.keypoints.at(2 * k + 1, c.y, c.x);
        if (!std::isfinite(kx) || !std::isfinite(ky)) continue;
        d.keypoints[static_cast<std::size_t>(k)] = {(c.x + kx) * options_.stride, (c.y + ky) * options_.stride};
        d.keypoint_valid[static_cast<std::size_t>(k)] = true;
      }
      out.push_back(d);
    }
    return {};
  }

 private:
  explicit CenterNetDecoder(const CenterNetOptions& options) : options_(options) {
    candidates_.reserve(options_.max_detections + 1);
  }

  struct Candidate {
    float score;
    int x, y;
  };
  float class_score(const TensorView& t, int c, int y, int x) const noexcept {
    const float v = t.at(c, y, x);
    return options_.heatmap_is_logit ? 1.0f / (1.0f + std::exp(-v)) : v;
  }
  float score(const TensorView& t, int y, int x) const noexcept {
    float best = class_score(t, 0, y, x);
    for (int c = 1; c < t.channels; ++c) best = std::max(best, class_score(t, c, y, x));
    return best;
  }
  /// Keeps the max_detections best candidates, sorted by descending score.
  void insert(const Candidate& c) {
    if (candidates_.size() == options_.max_detections && !(c.score > candidates_.back().score)) return;
    const auto pos = std::upper_bound(candidates_.begin(), candidates_.end(), c,
                                      [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    candidates_.insert(pos, c);
    if (candidates_.size() > options_.max_detections) candidates_.pop_back();
  }
  CenterNetOptions options_;
  std::vector<Candidate> candidates_;
};

}  // namespace fsd::perception
