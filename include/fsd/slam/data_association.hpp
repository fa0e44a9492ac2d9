// SPDX-License-Identifier: MIT
#pragma once
// FastSLAM data association of one observation in one particle's map: every mapped cone
// near the observation whose Mahalanobis distance under the summed covariance
// Sigma = P_cone + R_obs passes the chi-square gate is a candidate with the log of the
// paper's weight w_m = N(z - z_hat; 0, Sigma); one candidate is then chosen, the most
// likely or at random among the most likely (an ambiguous association is not always
// resolved the same way in every particle).
#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "fsd/core/pose2.hpp"
#include "fsd/slam/fast_slam_options.hpp"
#include "fsd/slam/landmark.hpp"
#include "fsd/slam/slam_random.hpp"

namespace fsd::slam {

/// A gated association of an observation with a mapped cone.
struct AssociationCandidate {
  LandmarkId id;
  double log_lik;         ///< log w_m
  Eigen::Vector2d nu;     ///< innovation z - z_hat (world frame)
  Eigen::Matrix2d S_inv;  ///< Sigma^-1
};
inline constexpr std::size_t kMaxAssociationCandidates = 16;
using AssociationCandidates = std::array<AssociationCandidate, kMaxAssociationCandidates>;

/// Gathers the gated candidates for the world observation (zw, Rw) in map `h` of a
/// particle at `pose` (only cones within association_radius_m of the car); returns their
/// count.
template <typename Map>
std::size_t gather_candidates(const Map& map, typename Map::Handle h, const Pose2d& pose, const Eigen::Vector2d& zw,
                              const Eigen::Matrix2d& Rw, const FastSlamOptions& o,
                              AssociationCandidates& cand) noexcept {
  std::size_t nc = 0;
  const Eigen::Vector2d g = Eigen::Vector2d::Constant(o.gate_distance_m);
  const Eigen::Vector2d car(pose.x, pose.y);
  const double r2 = o.association_radius_m * o.association_radius_m;
  map.for_each_in_box(h, zw - g, zw + g, [&](LandmarkId id, const Landmark& l) {
    if ((l.mean - car).squaredNorm() > r2 || nc >= kMaxAssociationCandidates) return;
    const Eigen::Vector2d nu = zw - l.mean;
    const Eigen::Matrix2d S = l.covariance + Rw;
    const double det = S.determinant();
    if (!(det > 0.0) || !std::isfinite(det)) return;
    const Eigen::Matrix2d S_inv = S.inverse();
    const double d2 = nu.dot(S_inv * nu);
    if (!(d2 <= o.gate_chi2)) return;
    // Paper eq. (mahalanobis-weight): w_m = exp(-d^2 / 2) / (2 pi sqrt(det Sigma)).
    cand[nc++] = AssociationCandidate{id, -0.5 * d2 - std::log(2.0 * std::numbers::pi) - 0.5 * std::log(det), nu, S_inv};
  });
  return nc;
}

/// Index of the chosen candidate among the first `nc`: the most likely one when `ml` (or
/// there is one), otherwise a random one among those within ambiguity_chi2 / 2 of the
/// best log likelihood, in proportion to its likelihood (one draw from `rng`).
inline std::size_t choose_candidate(const AssociationCandidates& cand, std::size_t nc, bool ml, double ambiguity_chi2,
                                    SlamRandom& rng) noexcept {
  std::size_t best = 0;
  for (std::size_t k = 1; k < nc; ++k)
    if (cand[k].log_lik > cand[best].log_lik) best = k;
  if (ml || nc == 1) return best;
  const double cut = cand[best].log_lik - 0.5 * ambiguity_chi2;
  double total = 0.0;
  for (std::size_t k = 0; k < nc; ++k)
    if (cand[k].log_lik >= cut) total += std::exp(cand[k].log_lik - cand[best].log_lik);
  double u = rng.uniform() * total;
  for (std::size_t k = 0; k < nc; ++k) {
    if (cand[k].log_lik < cut) continue;
    u -= std::exp(cand[k].log_lik - cand[best].log_lik);
    if (u <= 0.0) return k;
  }
  return best;
}

}  // namespace fsd::slam
