// SPDX-License-Identifier: MIT
#pragma once
// Cone hits: the car's footprint (a rectangle from rear to front overhang and
// the overall width) against each cone's base (a disc of the base half-width:
// 114 mm small, 142.5 mm big). Every cone counts once (a DOO).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "fsd/core/pose2.hpp"
#include "fsd/core/track.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::sim {

inline constexpr double kSmallConeBaseRadius_m = 0.228 / 2.0;
inline constexpr double kBigConeBaseRadius_m = 0.285 / 2.0;

struct WorldCone {
  Eigen::Vector2d position;
  double radius_m;
  ConeColor color;
};

inline std::vector<WorldCone> world_cones(const Track& track) {
  std::vector<WorldCone> out;
  for (ConeColor c : kAllConeColors)
    for (const auto& cone : track.of(c))
      out.push_back({cone.position,
                     c == ConeColor::orange_big ? kBigConeBaseRadius_m : kSmallConeBaseRadius_m, c});
  return out;
}

class ConeContact {
 public:
  ConeContact(std::vector<WorldCone> cones, const VehicleParams& p)
      : cones_(std::move(cones)), hit_(cones_.size(), false) {
    front_ = p.lf_m + p.front_overhang_m;
    rear_ = p.lr_m + p.rear_overhang_m;
    half_width_ = 0.5 * p.overall_width_m;
    reach2_ = std::pow(std::max(front_, rear_) + half_width_ + kBigConeBaseRadius_m, 2);
  }

  /// Cones newly touched at `pose` (CG pose); returns how many.
  int update(const Pose2d& pose) noexcept {
    int hits = 0;
    for (std::size_t i = 0; i < cones_.size(); ++i) {
      if (hit_[i]) continue;
      const Eigen::Vector2d d = cones_[i].position - pose.translation();
      if (d.squaredNorm() > reach2_) continue;
      const Eigen::Vector2d q = pose.inverse_transform(cones_[i].position);
      // Distance from the cone centre to the rectangle [-rear, front] x [-w, w].
      const double dx = std::max({-rear_ - q.x(), 0.0, q.x() - front_});
      const double dy = std::max({-half_width_ - q.y(), 0.0, q.y() - half_width_});
      if (dx * dx + dy * dy <= cones_[i].radius_m * cones_[i].radius_m) {
        hit_[i] = true;
        ++hits;
        last_hit_ = i;
      }
    }
    return hits;
  }

  const std::vector<WorldCone>& cones() const noexcept { return cones_; }
  bool was_hit(std::size_t i) const noexcept { return hit_[i]; }
  std::size_t hits() const noexcept { return static_cast<std::size_t>(std::count(hit_.begin(), hit_.end(), true)); }

 private:
  std::vector<WorldCone> cones_;
  std::vector<bool> hit_;
  double front_ = 0, rear_ = 0, half_width_ = 0, reach2_ = 0;
  std::size_t last_hit_ = 0;
};

}  // namespace fsd::sim
