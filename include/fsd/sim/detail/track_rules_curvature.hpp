// SPDX-License-Identifier: MIT
#pragma once
// The curvature-based rules of the track rules checker (straights, hairpins,
// constant turns) and the lap length; formalised in fsd/sim/track_rules.hpp.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "fsd/sim/detail/track_geometry.hpp"
#include "fsd/sim/detail/track_rules_boundary.hpp"
#include "fsd/sim/detail/track_rules_checks.hpp"
#include "fsd/sim/track_rules_types.hpp"

namespace fsd::sim::detail {

/// Cones that count as straight on the current curvature (an open boundary's ends always do).
inline std::vector<char> straight_cones(const Boundary& b, double kappa_straight) {
  const std::size_t n = b.n();
  std::vector<char> s(n, 0);
  for (std::size_t i = 0; i < n; ++i) s[i] = (!b.closed && (i == 0 || i + 1 == n)) || std::abs(b.kappa[i]) < kappa_straight;
  return s;
}

/// straight_length on side k: runs of cones straight on the long-window
/// curvature (cone placement noise averages out), each end then extended over
/// the cones that are still straight on the short-window curvature (the long
/// window blurs the start of the turns). Returns the longest straight.
inline double check_straights(Boundary& b, int k, const TrackRulesOptions& o, ReportBuilder& out) {
  const std::size_t n = b.n();
  const double kappa_straight = 1.0 / o.straight_min_radius_m;
  compute_curvature(b, o.curvature_window_m);
  const std::vector<char> short_straight = straight_cones(b, kappa_straight);
  compute_curvature(b, o.straight_curvature_window_m);
  const std::vector<char> straight = straight_cones(b, kappa_straight);
  double longest = 0.0;
  for_each_run(
      n, b.closed, [&](std::size_t i) { return straight[i] != 0; },
      [&](std::size_t first, std::size_t len) {
        std::size_t last = (first + len - 1) % n;
        for (std::size_t added = len; added < n; ++added) {  // extend backwards
          if (!b.closed && first == 0) break;
          const std::size_t p = b.prev(first);
          if (straight[p] || !short_straight[p]) break;
          first = p;
        }
        for (std::size_t added = len; added < n; ++added) {  // extend forwards
          if (!b.closed && last + 1 == n) break;
          const std::size_t q = b.next(last);
          if (q == first || straight[q] || !short_straight[q]) break;
          last = q;
        }
        double l = b.length;
        if (!(len == n && b.closed)) {
          // The straight ends somewhere in the gaps to the turning cones: add half of each.
          l = b.arc(first, last);
          if (b.closed || first > 0) l += 0.5 * dist(b.p[b.prev(first)], b.p[first]);
          if (b.closed || last + 1 < n) l += 0.5 * dist(b.p[last], b.p[b.next(last)]);
        }
        longest = std::max(longest, l);
        if (l > o.max_straight_m) {
          const std::string what = std::string(kSideName[k]) + " straight length";
          out.add(TrackRule::straight_length, what.c_str(), l, ">", o.max_straight_m, b.p[first]);
        }
      });
  return longest;
}

inline bool turning(const Boundary& b, std::size_t i, double kappa_straight) {
  if (!b.closed && (i == 0 || i + 1 == b.n())) return false;
  return std::abs(b.kappa[i]) >= kappa_straight;
}

/// hairpin_diameter on side k (short-window curvature computed): on the outer
/// boundary of each turn (left boundary for right turns, kappa < 0; right
/// boundary for left turns), a run of turning cones sweeping phi has outside
/// diameter D = max chord / sin(min(phi, pi) / 2) (exact for a circular arc;
/// robust to cones off the ideal circle). Returns the smallest D.
inline double check_hairpins(const Boundary& b, int k, const TrackRulesOptions& o, ReportBuilder& out) {
  const std::size_t n = b.n();
  const double kappa_straight = 1.0 / o.straight_min_radius_m;
  const int outer_sign = k == 0 ? -1 : 1;
  double min_outside = std::numeric_limits<double>::infinity();
  for_each_run(
      n, b.closed,
      [&](std::size_t i) { return turning(b, i, kappa_straight) && (b.kappa[i] > 0.0) == (outer_sign > 0); },
      [&](std::size_t first, std::size_t len) {
        double sweep = 0.0;
        std::vector<P2> run;
        run.reserve(len);
        for (std::size_t q = 0; q < len; ++q) {
          sweep += b.turn[(first + q) % n];
          run.push_back(b.p[(first + q) % n]);
        }
        sweep = std::abs(sweep);
        if (len < 2 || sweep < 1e-6) return;
        const double d = max_pairwise_distance(std::move(run)) / std::sin(0.5 * std::min(sweep, std::numbers::pi));
        min_outside = std::min(min_outside, d);
        if (d < o.min_hairpin_outside_diameter_m)
          out.add(TrackRule::hairpin_diameter, "turn outside diameter", d, "<", o.min_hairpin_outside_diameter_m,
                  b.p[(first + len / 2) % n]);
      });
  return min_outside;
}

/// constant_turn_diameter on side k (short-window curvature and widths
/// computed): lane-centre diameter at each turning cone, 2 (R + w/2) on the
/// inner boundary, 2 (R - w/2) on the outer one; a run of one turning sign
/// wider than the limit and sweeping enough is a violation (value: median).
inline void check_constant_turns(const Boundary& b, int k, const TrackRulesOptions& o, ReportBuilder& out) {
  const std::size_t n = b.n();
  const double kappa_straight = 1.0 / o.straight_min_radius_m;
  std::vector<double> centre(n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    if (!turning(b, i, kappa_straight)) continue;
    const double r = 1.0 / std::abs(b.kappa[i]);
    const bool inner = (k == 0) == (b.kappa[i] > 0.0);
    centre[i] = inner ? 2.0 * r + b.width[i] : 2.0 * r - b.width[i];
  }
  for (int sign : {1, -1}) {
    for_each_run(
        n, b.closed,
        [&](std::size_t i) {
          return turning(b, i, kappa_straight) && (b.kappa[i] > 0.0) == (sign > 0) &&
                 centre[i] > o.max_constant_turn_diameter_m;
        },
        [&](std::size_t first, std::size_t len) {
          double sweep = 0.0;
          std::vector<double> d;
          for (std::size_t q = 0; q < len; ++q) {
            const std::size_t i = (first + q) % n;
            sweep += b.turn[i];
            d.push_back(centre[i]);
          }
          // Median: the cones next to the straights read too wide.
          std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(len / 2), d.end());
          if (std::abs(sweep) < o.constant_turn_min_sweep_rad) return;
          out.add(TrackRule::constant_turn_diameter, "constant turn lane-centre diameter", d[len / 2], ">",
                  o.max_constant_turn_diameter_m, b.p[(first + len / 2) % n]);
        });
  }
}

/// lap_length: the mean of the two closed boundary lengths.
inline void check_lap_length(const Sides& sides, const Track& track, const TrackRulesOptions& o, ReportBuilder& out) {
  if (!track.closed) return;
  const double l = 0.5 * (sides[0].length + sides[1].length);
  out.report().lap_length_m = l;
  if (l < o.min_lap_length_m)
    out.add(TrackRule::lap_length, "lap length", l, "<", o.min_lap_length_m, to_p2(track.start));
  else if (l > o.max_lap_length_m)
    out.add(TrackRule::lap_length, "lap length", l, ">", o.max_lap_length_m, to_p2(track.start));
}

/// The curvature rules on both sides, in the order the checker reports them.
inline void check_curvature_rules(Sides& sides, const TrackRulesOptions& o, ReportBuilder& out) {
  double longest = 0.0, min_outside = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    longest = std::max(longest, check_straights(sides[k], k, o, out));
    compute_curvature(sides[k], o.curvature_window_m);  // turns on the short window
    min_outside = std::min(min_outside, check_hairpins(sides[k], k, o, out));
    check_constant_turns(sides[k], k, o, out);
  }
  out.report().longest_straight_m = longest;
  if (std::isfinite(min_outside)) out.report().min_outside_diameter_m = min_outside;
}

}  // namespace fsd::sim::detail
