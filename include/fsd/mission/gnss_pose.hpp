// SPDX-License-Identifier: MIT
#pragma once
// A GNSS pose: the dual-antenna receiver reports its position and its heading as two
// samples with the same time stamp. GnssPosePairer turns the sample stream into poses: a
// heading completes the pending position when their stamps agree. The stack needs poses
// in three places (the EKF's first state, the start-pose average of the path missions and
// the GNSS weights of FastSLAM), each with a pairer of its own.
#include <cmath>
#include <optional>

#include "fsd/core/pose2.hpp"
#include "fsd/estimation/sensor_samples.hpp"

namespace fsd::mission {

struct GnssPose {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double sigma_xy_m = 0.0;     ///< position standard deviation (mean of the two axes' variances)
  double sigma_yaw_rad = 0.0;  ///< heading standard deviation
  Pose2d pose() const noexcept { return Pose2d{x_m, y_m, yaw_rad}; }
};

class GnssPosePairer {
 public:
  /// Stamps closer than this are the same fix.
  static constexpr double kSameStampS = 1e-6;

  /// Feeds one sample; returns the pose when `s` is a heading that completes the pending
  /// position. A position replaces the pending one; other samples are ignored. With
  /// `finite_only`, non-finite positions and headings are ignored as well.
  std::optional<GnssPose> add(const estimation::SensorSample& s, bool finite_only = false) noexcept {
    if (const auto* p = std::get_if<estimation::GnssPositionSample>(&s)) {
      if (finite_only && !p->position_m.allFinite()) return std::nullopt;
      pending_ = *p;
      have_position_ = true;
      return std::nullopt;
    }
    const auto* h = std::get_if<estimation::GnssHeadingSample>(&s);
    if (!h || !have_position_ || (finite_only && !std::isfinite(h->yaw_rad))) return std::nullopt;
    if (!(std::abs(pending_.t_s - h->t_s) < kSameStampS)) return std::nullopt;
    have_position_ = false;
    return GnssPose{h->t_s,
                    pending_.position_m.x(),
                    pending_.position_m.y(),
                    h->yaw_rad,
                    std::sqrt(0.5 * pending_.cov_m2.trace()),
                    std::sqrt(h->var_rad2)};
  }

 private:
  estimation::GnssPositionSample pending_{};
  bool have_position_ = false;
};

}  // namespace fsd::mission
