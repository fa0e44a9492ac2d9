// SPDX-License-Identifier: MIT
#pragma once
// Multi-camera deduplication: the two near cameras overlap slightly (paper, "Camera and
// LiDAR system"), so a cone in the overlap is fitted twice. Pairs from different
// cameras whose Mahalanobis distance is inside the gate are merged, closest pairs
// first, each cone at most once, with the information-form fused estimate.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"

namespace fsd::perception {

/// A fitted cone on the ground plane (vehicle frame).
struct ConeMeasurement {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  ConeColor colour = ConeColor::unknown;
  int camera = 0;
  int merged = 1;  ///< how many measurements were fused into this one
};

struct DedupOptions {
  double gate_chi2 = 9.21;           ///< chi-square gate, 2 dof (99 %)
  bool require_same_colour = true;   ///< a blue and a yellow cone are never merged
  bool across_cameras_only = true;   ///< one camera never sees the same cone twice

  bool valid(std::string* why = nullptr) const {
    if (!(gate_chi2 > 0.0) || !std::isfinite(gate_chi2)) {
      if (why) *why = "gate_chi2 must be > 0";
      return false;
    }
    return true;
  }
};

/// Reusable deduplicator; buffers are reserved for `capacity` cones, so dedup of up to
/// that many allocates nothing.
class ConeDeduplicator {
 public:
  /// Invalid options are an error naming the field.
  static Expected<ConeDeduplicator> create(const DedupOptions& options, std::size_t capacity = 128) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "DedupOptions: " + why);
    return ConeDeduplicator(options, capacity);
  }
  /// Default options, buffers for 128 cones.
  ConeDeduplicator() : ConeDeduplicator(DedupOptions{}, 128) {}

  /// Writes the deduplicated cones to `out` (cleared first). Measurements with a
  /// non-finite position or a non-positive-definite covariance are dropped and counted
  /// in the returned Status (invalid_argument) while the rest are still processed.
  Status deduplicate(std::span<const ConeMeasurement> in, std::vector<ConeMeasurement>& out) {
    out.clear();
    taken_.assign(in.size(), 0);
    std::size_t bad = 0;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (!usable(in[i])) {
        taken_[i] = 1;
        ++bad;
      }
    pairs_.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (taken_[i]) continue;
      for (std::size_t j = i + 1; j < in.size(); ++j) {
        if (taken_[j]) continue;
        if (options_.across_cameras_only && in[i].camera == in[j].camera) continue;
        if (options_.require_same_colour && in[i].colour != in[j].colour) continue;
        const Eigen::Vector2d d = in[i].position - in[j].position;
        const double m2 = d.dot((in[i].covariance + in[j].covariance).ldlt().solve(d));
        if (m2 <= options_.gate_chi2) pairs_.push_back({m2, i, j});
      }
    }
    std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) { return a.m2 < b.m2; });
    for (const Pair& p : pairs_) {
      if (taken_[p.i] || taken_[p.j]) continue;
      taken_[p.i] = taken_[p.j] = 1;
      out.push_back(fuse(in[p.i], in[p.j]));
    }
    for (std::size_t i = 0; i < in.size(); ++i)
      if (!taken_[i]) out.push_back(in[i]);
    if (bad > 0) return Status(StatusCode::invalid_argument, std::to_string(bad) + " measurement(s) with NaN or bad covariance dropped");
    return {};
  }

  /// Information-form fusion of two independent Gaussian estimates.
  static ConeMeasurement fuse(const ConeMeasurement& a, const ConeMeasurement& b) {
    const Eigen::Matrix2d Ia = a.covariance.inverse(), Ib = b.covariance.inverse();
    ConeMeasurement f = a;
    f.covariance = (Ia + Ib).inverse();
    f.position = f.covariance * (Ia * a.position + Ib * b.position);
    f.merged = a.merged + b.merged;
    return f;
  }

 private:
  ConeDeduplicator(const DedupOptions& options, std::size_t capacity) : options_(options) {
    pairs_.reserve(capacity * 4);
    taken_.reserve(capacity);
  }

  struct Pair {
    double m2;
    std::size_t i, j;
  };
  static bool usable(const ConeMeasurement& m) {
    if (!m.position.allFinite() || !m.covariance.allFinite()) return false;
    const Eigen::LLT<Eigen::Matrix2d> llt(m.covariance);
    return llt.info() == Eigen::Success;
  }
  DedupOptions options_;
  std::vector<Pair> pairs_;
  std::vector<unsigned char> taken_;
};

}  // namespace fsd::perception
