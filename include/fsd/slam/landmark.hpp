// SPDX-License-Identifier: MIT
#pragma once
// The map element of FastSLAM (paper, "Localization and Mapping"): a cone as a
// 2D EKF (mean, covariance) in the world frame, with the counts n_s (seen) and
// n_n (not seen although inside the sensor range) that give its quality, and
// the colour evidence summed over its associations. Also the observation type
// the filter consumes (a cone in the vehicle frame).
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

#include "fsd/core/cone.hpp"

namespace fsd::slam {

/// One detected cone, vehicle frame (ISO 8855), as perception reports it.
struct ConeObservation {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity() * 0.01;
  ConeColor color = ConeColor::unknown;
};

inline constexpr std::uint32_t kSeededTag = 0x80000000u;

/// A mapped cone (one landmark EKF of one particle).
struct Landmark {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();        ///< world frame [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< [m^2]
  std::uint16_t n_seen = 0;    ///< n_s: associations
  std::uint16_t n_missed = 0;  ///< n_n: in sensor range but not observed
  /// Update counter of the last association: an update marks the cones it saw,
  /// so the negative-evidence pass needs no side table.
  std::uint32_t last_seen_update = 0;
  /// Identity of the observation that created the cone (update number *
  /// kMaxObservations + observation index; seeded cones: kSeededTag | index).
  /// Shared by the copies in every particle; used to score associations.
  std::uint32_t tag = 0;
  ColorBelief belief{};

  /// n_s / (n_s + n_n); 1 for a cone that was never judged.
  double quality() const noexcept {
    const int n = n_seen + n_missed;
    return n > 0 ? static_cast<double>(n_seen) / n : 1.0;
  }
  Coned to_cone() const noexcept {
    Coned c;
    c.position = mean;
    c.covariance = covariance;
    c.belief = belief;
    c.color = belief.most_likely();
    return c;
  }
};

/// Where a landmark lives inside a map: a cell of the spatial grid and a slot
/// in it (the naive map uses cell 0 and the vector index). Valid until the
/// next insert/erase into the same cell.
struct LandmarkId {
  std::uint32_t cell = 0;
  std::uint32_t slot = 0;
};

/// The landmark EKF update with H = I in the world frame: gain K = P S^-1, mean += K nu,
/// P = (I - K) P, symmetrised, its diagonal floored at `floor_var_m2` (without a floor
/// the covariance of a cone seen many times collapses and later observations no longer
/// move it).
inline void update_landmark(Landmark& l, const Eigen::Vector2d& nu, const Eigen::Matrix2d& S_inv,
                            double floor_var_m2) noexcept {
  const Eigen::Matrix2d K = l.covariance * S_inv;
  l.mean += K * nu;
  Eigen::Matrix2d P = (Eigen::Matrix2d::Identity() - K) * l.covariance;
  P = 0.5 * (P + P.transpose());
  P(0, 0) = std::max(P(0, 0), floor_var_m2);
  P(1, 1) = std::max(P(1, 1), floor_var_m2);
  l.covariance = P;
}

}  // namespace fsd::slam
