// SPDX-License-Identifier: MIT
#pragma once
// Features real track files have that a generated layout does not, added to a layout
// afterwards (track_families.hpp uses them):
//  - stray cones: venues have cones lying around outside the lane; recent PacSim layouts
//    list 130-190 of class unknown, isolated and in clusters, some in the infield within
//    2-3 m of a boundary. They are scattered >= min_clearance_m beyond the lane of every
//    part of the track, so they never narrow it.
//  - boundary lists that are not in driving order: a file's list may start anywhere, run
//    against the driving direction, or come in no order at all.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fsd/core/track.hpp"
#include "fsd/sim/detail/track_geometry.hpp"

namespace fsd::sim {

struct StrayConeOptions {
  double min_clearance_m = 1.5;     ///< beyond the lane's edge, everywhere [m]
  double max_offset_m = 6.0;        ///< at most this far beyond the edge of the part they lie beside [m]
  double cluster_probability = 0.3;  ///< a cone starts a cluster of 2-5
  double cluster_radius_m = 1.5;    ///< cluster members lie within this of the first [m]
  double min_separation_m = 0.4;    ///< from every other cone [m]
};

/// Adds up to `count` cones of class unknown around the lane of `track`, which needs its
/// true centerline (with the lane widths). Fewer are added when there is no room.
inline void scatter_stray_cones(Track& track, int count, detail::SplitMix64& rng, const StrayConeOptions& o = {}) {
  if (!track.centerline || track.centerline->size() < 3 || count <= 0) return;
  const std::vector<CenterlinePoint>& cl = *track.centerline;
  const std::size_t n = cl.size();
  // Distance beyond the lane's edge: to the nearest centerline segment minus its half width.
  auto beyond_lane = [&](const Eigen::Vector2d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const CenterlinePoint& a = cl[i];
      const CenterlinePoint& b = cl[(i + 1) % n];
      const double d = detail::point_segment_distance({p.x(), p.y()}, {a.x, a.y}, {b.x, b.y});
      best = std::min(best, d - std::max(std::max(a.width_left_m, a.width_right_m), std::max(b.width_left_m, b.width_right_m)));
    }
    return best;
  };
  std::vector<Eigen::Vector2d> taken;
  for (const auto& cls : track.cones)
    for (const auto& c : cls) taken.push_back(c.position);
  auto free = [&](const Eigen::Vector2d& p) {
    for (const auto& q : taken)
      if ((p - q).norm() < o.min_separation_m) return false;
    return beyond_lane(p) >= o.min_clearance_m;
  };
  auto add = [&](const Eigen::Vector2d& p) {
    Coned c;
    c.position = p;
    c.color = ConeColor::unknown;
    track.add(c);
    taken.push_back(p);
  };
  int added = 0;
  for (int attempt = 0; attempt < 20 * count && added < count; ++attempt) {
    const std::size_t i = static_cast<std::size_t>(rng.next() % n);
    const CenterlinePoint& a = cl[i];
    const CenterlinePoint& b = cl[(i + 1) % n];
    Eigen::Vector2d t(b.x - a.x, b.y - a.y);
    if (!(t.norm() > 1e-9)) continue;
    t.normalize();
    const double side = rng.uniform(0.0, 1.0) < 0.5 ? 1.0 : -1.0;  // left or right of the lane
    const double half = side > 0.0 ? a.width_left_m : a.width_right_m;
    const Eigen::Vector2d p =
        Eigen::Vector2d(a.x, a.y) + side * (half + rng.uniform(o.min_clearance_m, o.max_offset_m)) * Eigen::Vector2d(-t.y(), t.x());
    if (!free(p)) continue;
    add(p);
    ++added;
    if (rng.uniform(0.0, 1.0) >= o.cluster_probability) continue;
    const int members = static_cast<int>(1 + rng.next() % 4);
    for (int m = 0; m < members && added < count; ++m) {
      const double ang = rng.uniform(0.0, 2.0 * std::numbers::pi), r = rng.uniform(o.min_separation_m, o.cluster_radius_m);
      const Eigen::Vector2d q = p + r * Eigen::Vector2d(std::cos(ang), std::sin(ang));
      if (!free(q)) continue;
      add(q);
      ++added;
    }
  }
}

enum class BoundaryShuffle : std::uint8_t {
  none,
  rotated,   ///< each list starts at a random cone
  reversed,  ///< each list rotated and against the driving direction
  shuffled,  ///< each list in random order
};

/// Reorders the blue and yellow lists (the cones stay where they are).
inline void shuffle_boundaries(Track& track, BoundaryShuffle how, detail::SplitMix64& rng) {
  if (how == BoundaryShuffle::none) return;
  for (ConeColor c : {ConeColor::blue, ConeColor::yellow}) {
    auto& v = track.of(c);
    if (v.size() < 2) continue;
    if (how == BoundaryShuffle::shuffled) {
      for (std::size_t i = v.size() - 1; i > 0; --i) std::swap(v[i], v[static_cast<std::size_t>(rng.next() % (i + 1))]);
      continue;
    }
    std::rotate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(rng.next() % v.size()), v.end());
    if (how == BoundaryShuffle::reversed) std::reverse(v.begin(), v.end());
  }
}

}  // namespace fsd::sim
