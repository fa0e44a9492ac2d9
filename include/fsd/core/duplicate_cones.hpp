// SPDX-License-Identifier: MIT
#pragma once
// Cones listed twice: two cones of one class closer than a distance (by default
// GeometryLimits::duplicate_distance_m, 0.1 m: a small cone's base is 0.228 m,
// so two real cones cannot stand that close) are one cone. Finding them is
// O(n log n) (k-d tree radius queries); the first cone listed is kept.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/kd_tree.hpp"
#include "fsd/core/track.hpp"

namespace fsd {

/// Cone `index` of class `color` repeats cone `original` (both indices into
/// Track::of(color); original < index).
struct DuplicateCone {
  ConeColor color = ConeColor::unknown;
  std::size_t index = 0;
  std::size_t original = 0;
};

/// For each position, the index of the earlier position it repeats (within
/// `distance_m`), or KdTree2d::kNone for a first occurrence.
inline std::vector<std::size_t> duplicate_of(const std::vector<Eigen::Vector2d>& pts, double distance_m) {
  std::vector<std::size_t> original(pts.size(), KdTree2d::kNone);
  KdTree2d tree(pts);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!tree.present(i)) continue;
    tree.remove(i);
    std::vector<std::size_t> near;
    tree.for_each_within(pts[i], distance_m, [&](std::size_t j, double) { near.push_back(j); });
    for (std::size_t j : near) {
      original[j] = i;
      tree.remove(j);
    }
  }
  return original;
}

/// Every duplicate in the track, by class and then by index.
inline std::vector<DuplicateCone> find_duplicate_cones(const Track& track, double distance_m) {
  std::vector<DuplicateCone> out;
  for (ConeColor c : kAllConeColors) {
    const auto original = duplicate_of(track.positions(c), distance_m);
    for (std::size_t i = 0; i < original.size(); ++i)
      if (original[i] != KdTree2d::kNone) out.push_back({c, i, original[i]});
  }
  return out;
}

/// Removes the duplicates (keeping the first cone listed); returns how many.
inline std::size_t merge_duplicate_cones(Track& track, double distance_m) {
  std::size_t removed = 0;
  for (auto& list : track.cones) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(list.size());
    for (const auto& c : list) pts.push_back(c.position);
    const auto original = duplicate_of(pts, distance_m);
    std::size_t keep = 0;
    for (std::size_t i = 0; i < list.size(); ++i)
      if (original[i] == KdTree2d::kNone) list[keep++] = list[i];
    removed += list.size() - keep;
    list.resize(keep);
  }
  return removed;
}

}  // namespace fsd
