// SPDX-License-Identifier: MIT
#pragma once
// Monte Carlo localisation on the frozen map (BasicFastSlam::update_localisation,
// included by fast_slam.hpp): observations are associated by maximum likelihood and the
// map is never changed; and the global pose search the filter runs on a kidnap alarm
// (BasicFastSlam::relocalise).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "fsd/slam/fast_slam.hpp"

namespace fsd::slam {

template <typename Map>
double BasicFastSlam<Map>::update_localisation(Particle& p, std::size_t i) noexcept {
  double lw = 0.0;
  std::size_t matched = 0;
  const ParticleFrame frame(p.pose);
  const SensorRegion region = sensor_region(p.pose, o_);
  AssociationCandidates cand;
  std::uint32_t* assoc = assoc_.data() + i * kMaxObservations;
  std::fill(assoc, assoc + kMaxObservations, kNoAssociation);
  for (const SlamObservation& ob : obs_) {
    const Eigen::Vector2d zw = frame.to_world(ob.z);
    const std::size_t nc = gather_candidates(map_, p.map, p.pose, zw, frame.to_world(ob.R), o_, cand);
    if (nc == 0) {
      lw += log_w_nc_;  // unexplained by the frozen map: an outlier
      continue;
    }
    const AssociationCandidate& k = cand[choose_candidate(cand, nc, true, o_.ambiguity_chi2, rng_)];
    lw += k.log_lik;
    ++matched;
    if (const Landmark* l = map_.find(p.map, k.id)) {
      assoc[ob.input] = l->tag;
      if (!region.contains(l->mean)) lw += log_w_or_;
    }
  }
  // Cones in range the map predicts but nobody saw (read-only count; with
  // few observations a miss is likely, so only judged when we saw something).
  if (!obs_.empty()) {
    std::size_t predicted = 0;
    map_.for_each_in_box(p.map, region.lo, region.hi, [&](LandmarkId, const Landmark& l) {
      if (region.contains(l.mean)) ++predicted;
    });
    if (predicted > matched) lw += log_w_no_ * static_cast<double>(predicted - matched);
  }
  matched_[i] = matched;
  used_[i] = obs_.size();
  return lw;
}

// Global pose search around the current estimate against the frozen map:
// for yaw on a 2 deg grid, every (anchor observation, map cone) pair
// proposes a translation; the hypothesis explaining most observations
// (then the least squared distance) wins and the particles are re-seeded
// around it. Runs only on a kidnap alarm.
template <typename Map>
bool BasicFastSlam<Map>::relocalise() noexcept {
  const Handle map = particles_[best_].map;
  if (obs_.size() < 3 || map_.size(map) < 3) return false;
  const PoseEstimate est = mean_pose();
  const Eigen::Vector2d centre(est.pose.x, est.pose.y);
  const double R = o_.relocalise_radius_m;
  // Observations sorted by range (nearest are the most accurate): anchors and scorers.
  std::array<std::size_t, 16> idx{};
  const std::size_t m = std::min<std::size_t>(obs_.size(), idx.size());
  std::array<std::size_t, kMaxObservations> all{};
  for (std::size_t k = 0; k < obs_.size(); ++k) all[k] = k;
  std::partial_sort(all.begin(), all.begin() + static_cast<long>(m), all.begin() + static_cast<long>(obs_.size()),
                    [&](std::size_t a, std::size_t b) { return obs_[a].range < obs_[b].range; });
  for (std::size_t k = 0; k < m; ++k) idx[k] = all[k];
  double max_range = 0.0;
  for (std::size_t k = 0; k < m; ++k) max_range = std::max(max_range, obs_[idx[k]].range);
  reloc_cones_.clear();
  const Eigen::Vector2d box = Eigen::Vector2d::Constant(R + max_range);
  map_.for_each_in_box(map, centre - box, centre + box, [&](LandmarkId, const Landmark& l) {
    if (reloc_cones_.size() < reloc_cones_.capacity()) reloc_cones_.push_back(l.mean);
  });
  const double inlier = 0.5;
  const Eigen::Vector2d ib = Eigen::Vector2d::Constant(inlier);
  int best_count = -1;
  double best_sse = std::numeric_limits<double>::infinity();
  Pose2d best_pose = est.pose;
  const std::size_t anchors = std::min<std::size_t>(3, m);
  constexpr int kYawSteps = 180;
  std::array<Eigen::Vector2d, 16> q;
  for (int yi = 0; yi < kYawSteps; ++yi) {
    const double yaw = -std::numbers::pi + 2.0 * std::numbers::pi * yi / kYawSteps;
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Vector2d& z = obs_[idx[k]].z;
      q[k] = Eigen::Vector2d(c * z.x() - s * z.y(), s * z.x() + c * z.y());
    }
    for (std::size_t a = 0; a < anchors; ++a) {
      for (const Eigen::Vector2d& cone : reloc_cones_) {
        const Eigen::Vector2d t = cone - q[a];
        if ((t - centre).squaredNorm() > R * R) continue;
        int count = 0;
        double sse = 0.0;
        for (std::size_t k = 0; k < m; ++k) {
          if (count + static_cast<int>(m - k) < best_count) break;  // cannot win any more
          const Eigen::Vector2d w = t + q[k];
          double bd = inlier * inlier;
          bool hit = false;
          map_.for_each_in_box(map, w - ib, w + ib, [&](LandmarkId, const Landmark& l) {
            const double d2 = (l.mean - w).squaredNorm();
            if (d2 < bd) {
              bd = d2;
              hit = true;
            }
          });
          if (hit) {
            ++count;
            sse += bd;
          }
        }
        if (count > best_count || (count == best_count && sse < best_sse)) {
          best_count = count;
          best_sse = sse;
          best_pose = Pose2d{t.x(), t.y(), yaw};
        }
      }
    }
  }
  if (best_count < 3) return false;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const bool centre_particle = k == 0;
    particles_[k].pose = Pose2d{best_pose.x + (centre_particle ? 0.0 : rng_.normal(0.15)),
                                best_pose.y + (centre_particle ? 0.0 : rng_.normal(0.15)),
                                wrap_angle(best_pose.yaw + (centre_particle ? 0.0 : rng_.normal(0.02)))};
  }
  best_ = 0;
  std::fill(log_w_.begin(), log_w_.end(), 0.0);
  std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(particles_.size()));
  return true;
}

}  // namespace fsd::slam
