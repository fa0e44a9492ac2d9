// SPDX-License-Identifier: MIT
#pragma once
// The lane row's bounds from the cones: for each point of the MPC's centerline, how far
// left and right of it the car's centre of gravity may be so that a car parallel to the
// lane keeps `margin_m` from the cone lines of both sides (each boundary's cones joined in
// driving order, as the rules draw the track's edge): the offsets at which a disc of half
// the car's width plus the cone radius plus the margin fits between the lines
// (planning::RaceLane, the lane of the minimum-time line). The lane is asymmetric
// wherever the centerline is not in its middle, changes along the lap, and replaces
// MpcOptions::lane_half_width_m where it is set (Ocp::set_lane_bounds).
//
// Where the car with its margin does not fit, the margin gives way: the bounds are those
// of a margin of 0 there, and narrow_samples() counts them. Where even that does not fit,
// both bounds are the offset of the widest clearance and the lane row's slack carries the
// rest.
//
// Like the fixed half width, the bounds are for a parallel car: in a corner the outer
// front corner sweeps further out (swept_path.hpp). That sweep is not taken
// off the bounds, because its radius would have to come from the centerline's curvature,
// and in a hairpin the gate midpoints bend tighter than any path the car can drive
// (docs/journal/control.md, "lane from the cones").
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/race_lane.hpp"

namespace fsd::control {

/// Bounds of the lane row on the CG's lateral offset e from the centerline at one point:
/// -right_m <= e <= left_m (up to the slack); d/ds of each along the centerline.
struct LaneBounds {
  double left_m = 0.0;
  double right_m = 0.0;
  double dleft_per_m = 0.0;
  double dright_per_m = 0.0;
};

class LaneBoundsProfile {
 public:
  /// Spacing of the bounds along the centerline [m].
  static constexpr double kSpacing_m = 0.5;

  /// The bounds for `spline` between the cone lines `left_cones` and `right_cones` (in
  /// driving order; closed like the spline). Allocates: call at set-up or with a new
  /// centerline. Errors: those of planning::make_race_lane_on (too few cones, non-finite
  /// points, invalid options or vehicle).
  static Expected<LaneBoundsProfile> build(const planning::CenterlineSpline& spline,
                                           std::span<const Eigen::Vector2d> left_cones,
                                           std::span<const Eigen::Vector2d> right_cones, const VehicleParams& car,
                                           const planning::RaceLaneOptions& o) {
    const std::vector<Eigen::Vector2d> left(left_cones.begin(), left_cones.end());
    const std::vector<Eigen::Vector2d> right(right_cones.begin(), right_cones.end());
    auto lane = planning::make_race_lane_on(spline, kSpacing_m, left, right, car, o);
    if (!lane) return lane.error();
    planning::RaceLaneOptions touching = o;
    touching.margin_m = 0.0;
    auto tight = planning::make_race_lane_on(spline, kSpacing_m, left, right, car, touching);
    if (!tight) return tight.error();
    LaneBoundsProfile p;
    p.closed_ = spline.closed();
    const std::size_t n = lane->size();
    p.ds_ = spline.length_m() / static_cast<double>(p.closed_ ? n : n - 1);
    p.left_.resize(n);
    p.right_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      double left = lane->left_m[i], right = lane->right_m[i];
      if (left + right <= 0.0) {  // the margin gives way to what the cones leave
        ++p.narrow_;
        left = tight->left_m[i];
        right = tight->right_m[i];
      }
      p.left_[i] = left;
      p.right_[i] = right;
    }
    return p;
  }

  bool empty() const noexcept { return left_.empty(); }
  std::size_t size() const noexcept { return left_.size(); }
  /// Samples where a parallel car with the margin does not fit between the cones: there
  /// the bounds are those of a margin of 0.
  int narrow_samples() const noexcept { return narrow_; }

  /// Bounds at progress s: linear between samples, periodic on a closed centerline,
  /// clamped to the ends of an open one. Must not be empty.
  LaneBounds at(double s) const noexcept {
    const auto n = static_cast<double>(left_.size());
    double u = s / ds_;
    if (closed_) {
      u = std::fmod(u, n);
      if (u < 0.0) u += n;
    } else {
      u = std::clamp(u, 0.0, n - 1.0);
    }
    const std::size_t i = std::min(static_cast<std::size_t>(u), left_.size() - 1);
    const std::size_t j = closed_ ? (i + 1) % left_.size() : std::min(i + 1, left_.size() - 1);
    const double f = u - static_cast<double>(i);
    LaneBounds b;
    b.dleft_per_m = (left_[j] - left_[i]) / ds_;
    b.dright_per_m = (right_[j] - right_[i]) / ds_;
    b.left_m = left_[i] + f * (left_[j] - left_[i]);
    b.right_m = right_[i] + f * (right_[j] - right_[i]);
    return b;
  }

 private:
  bool closed_ = true;
  double ds_ = kSpacing_m;
  std::vector<double> left_, right_;
  int narrow_ = 0;
};

}  // namespace fsd::control
