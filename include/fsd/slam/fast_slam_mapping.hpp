// SPDX-License-Identifier: MIT
#pragma once
// The mapping update of one FastSLAM particle (BasicFastSlam::update_mapping, included by
// fast_slam.hpp): each observation is associated (data_association.hpp) and updates its
// cone's EKF (landmark.hpp) or becomes a new cone; two cones both likely for one
// observation and closer than merge_distance_m are one cone mapped twice and are merged;
// the mapped cones in the sensor region that were not seen collect negative evidence
// (sensor_region.hpp) and are deleted below min_quality.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "fsd/slam/fast_slam.hpp"

namespace fsd::slam {

template <typename Map>
double BasicFastSlam<Map>::update_mapping(Particle& p, std::size_t i) noexcept {
  double lw = 0.0;
  std::size_t matched = 0;
  const ParticleFrame frame(p.pose);
  const double floor2 = o_.landmark_min_sigma_m * o_.landmark_min_sigma_m;
  const SensorRegion region = sensor_region(p.pose, o_);
  AssociationCandidates cand;
  std::uint32_t* assoc = assoc_.data() + i * kMaxObservations;
  std::fill(assoc, assoc + kMaxObservations, kNoAssociation);
  for (const SlamObservation& ob : obs_) {
    const Eigen::Vector2d zw = frame.to_world(ob.z);
    const Eigen::Matrix2d Rw = frame.to_world(ob.R);
    const std::size_t nc = gather_candidates(map_, p.map, p.pose, zw, Rw, o_, cand);
    if (nc == 0) {
      Landmark l;
      l.mean = zw;
      l.covariance = Rw;
      l.n_seen = 1;
      l.last_seen_update = stamp_;
      l.tag = birth_tag(stamp_, ob.input);
      assoc[ob.input] = l.tag;
      if (ob.color != ConeColor::unknown) l.belief.add(ob.color);
      (void)map_.insert(p.map, l);  // a full cell drops the cone (still weighted as new)
      lw += log_w_nc_;
      continue;
    }
    const AssociationCandidate& k =
        cand[choose_candidate(cand, nc, o_.association == AssociationMode::maximum_likelihood, o_.ambiguity_chi2, rng_)];
    lw += k.log_lik;
    ++matched;
    Landmark* l = map_.mutate(p.map, k.id);
    if (!l) continue;
    assoc[ob.input] = l->tag;
    if (!region.contains(l->mean)) lw += log_w_or_;
    update_landmark(*l, k.nu, k.S_inv, floor2);
    if (l->n_seen < 0xFFFF) ++l->n_seen;
    l->last_seen_update = stamp_;
    if (ob.color != ConeColor::unknown) l->belief.add(ob.color);
    const Eigen::Vector2d merged_at = l->mean;
    const std::uint32_t keep_tag = l->tag;
    (void)map_.rehome(p.map, k.id);
    // Two landmarks both "most likely" for one observation and closer than
    // merge_distance_m are one cone mapped twice (the random choice would
    // keep feeding both): drop the other one. Found again by tag, as the
    // update above may have moved slots.
    for (std::size_t c = 0; c < nc; ++c) {
      if (&cand[c] == &k || cand[c].log_lik < k.log_lik - 0.5 * o_.ambiguity_chi2 - o_.gate_chi2) continue;
      erase_duplicate(p, merged_at, keep_tag);
      break;
    }
  }
  // Negative evidence: cones in sensor range this particle did not see.
  const std::uint32_t stamp = stamp_;
  const bool del = o_.delete_low_quality;
  const double minq = o_.min_quality;
  map_.edit_box(
      p.map, region.lo, region.hi,
      [&](const Landmark& l) { return l.last_seen_update != stamp && region.contains(l.mean); },
      [&](Landmark& l) {
        if (l.n_missed < 0xFFFF) ++l.n_missed;
        lw += log_w_no_;
        return !(del && l.quality() < minq);
      });
  matched_[i] = matched;
  used_[i] = obs_.size();
  return lw;
}

template <typename Map>
void BasicFastSlam<Map>::erase_duplicate(Particle& p, const Eigen::Vector2d& at, std::uint32_t keep_tag) noexcept {
  const Eigen::Vector2d r = Eigen::Vector2d::Constant(o_.merge_distance_m);
  LandmarkId dup{};
  bool found = false;
  map_.for_each_in_box(p.map, at - r, at + r, [&](LandmarkId id, const Landmark& l) {
    if (!found && l.tag != keep_tag && (l.mean - at).squaredNorm() < o_.merge_distance_m * o_.merge_distance_m) {
      dup = id;
      found = true;
    }
  });
  if (found) map_.erase(p.map, dup);
}

}  // namespace fsd::slam
