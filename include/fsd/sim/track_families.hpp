// SPDX-License-Identifier: MIT
#pragma once
// Track families: layouts that each stress one class of what real competition tracks
// have, from the same seeded generator (track_generator.hpp) plus a family's own
// drawer or post-processing. A family and a seed give one layout, the same on every
// platform. docs/sim-tracks.md describes each family; generalisation_suite() is the fixed
// set of 200 layouts the stack is validated on.
//
//   classic       the generator's defaults (lanes 3-4 m, cones 5 m / 3 m apart)
//   wide          lanes 3-5 m
//   sparse        cones up to the rules' maximum spacing (5 m) on straights and turns
//   hairpins      "paperclips": straights up to 80 m joined by hairpins of the rules'
//                 minimum (9 m outside diameter)
//   timing_ahead  the timekeeping line 0.3-10 m ahead of the start pose, with big orange
//                 cones beside it or only the timing points
//   stray_cones   60-190 cones of unknown class lying outside the lane (isolated and in
//                 clusters, >= 1.5 m beyond a boundary, infield and outfield)
//   shuffled      boundary lists that start anywhere, run backwards or are shuffled
//   mixed         all of the above, each drawn per layout
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/track_features.hpp"
#include "fsd/sim/track_generator.hpp"

namespace fsd::sim {

enum class TrackFamily : std::uint8_t { classic, wide, sparse, hairpins, timing_ahead, stray_cones, shuffled, mixed };

inline constexpr std::array<TrackFamily, 8> kTrackFamilies = {
    TrackFamily::classic,      TrackFamily::wide,        TrackFamily::sparse,   TrackFamily::hairpins,
    TrackFamily::timing_ahead, TrackFamily::stray_cones, TrackFamily::shuffled, TrackFamily::mixed};

constexpr std::string_view to_string(TrackFamily f) noexcept {
  switch (f) {
    case TrackFamily::classic: return "classic";
    case TrackFamily::wide: return "wide";
    case TrackFamily::sparse: return "sparse";
    case TrackFamily::hairpins: return "hairpins";
    case TrackFamily::timing_ahead: return "timing_ahead";
    case TrackFamily::stray_cones: return "stray_cones";
    case TrackFamily::shuffled: return "shuffled";
    case TrackFamily::mixed: return "mixed";
  }
  return "invalid";
}

inline Expected<TrackFamily> parse_track_family(std::string_view name) {
  for (TrackFamily f : kTrackFamilies)
    if (name == to_string(f)) return f;
  std::string all;
  for (TrackFamily f : kTrackFamilies) all += (all.empty() ? "" : ", ") + std::string(to_string(f));
  return Status(StatusCode::invalid_argument, "unknown track family '" + std::string(name) + "' (" + all + ")");
}

/// What a family draws for one layout (from its seed).
struct FamilyDraw {
  TrackGeneratorOptions generator{};
  bool hairpin_layout = false;    ///< the paperclip drawer instead of the star polygon
  int stray_cones = 0;
  BoundaryShuffle shuffle = BoundaryShuffle::none;
};

namespace detail {

/// The paperclip: two long sides (each two straights of up to 80 m with a gentle kink)
/// joined at both ends by a U-turn of two corners of the rules' minimum hairpin radius.
inline LayoutCandidate draw_paperclip_layout(SplitMix64& rng, const TrackGeneratorOptions& o) {
  LayoutCandidate c;
  c.scale_to_length = false;
  c.width_m = rng.uniform(o.min_lane_width_m, o.max_lane_width_m);
  // Rules: hairpin outside diameter >= 9 m; the inner boundary keeps a radius of 1 m.
  const double margin_m = 0.1;
  const double r_hairpin = std::max(0.5 * o.rules.min_hairpin_outside_diameter_m - 0.5 * c.width_m, 0.5 * c.width_m + 1.0) + margin_m;
  const double gap = std::max(2.0 * r_hairpin, c.width_m + o.section_clearance_m + 0.5) + rng.uniform(0.0, 2.0);
  const double half_side = rng.uniform(0.75, 1.0) * o.max_straight_m;  // each straight of a side
  const double kink = 0.1 * 2.0 * half_side;                            // turns each side by ~23 deg
  const double l = 2.0 * half_side;
  c.polygon = {{0.0, 0.0}, {0.5 * l, -kink}, {l, 0.0}, {l, gap}, {0.5 * l, gap + kink}, {0.0, gap}};
  const double r_kink = rng.uniform(15.0, 25.0);
  c.radius_m = {r_hairpin, r_kink, r_hairpin, r_hairpin, r_kink, r_hairpin};
  if (o.clockwise) {
    std::reverse(c.polygon.begin(), c.polygon.end());
    std::reverse(c.radius_m.begin(), c.radius_m.end());
  }
  return c;
}

inline FamilyDraw draw_family(TrackFamily f, std::uint64_t seed) {
  SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(f) + 1);
  FamilyDraw d;
  TrackGeneratorOptions& g = d.generator;
  const bool mixed = f == TrackFamily::mixed;
  auto draw = [&](TrackFamily feature, double p_mixed) {
    const double u = rng.uniform(0.0, 1.0);  // drawn always: every family keeps its stream
    return f == feature || (mixed && u < p_mixed);
  };
  if (draw(TrackFamily::wide, 0.5)) g.max_lane_width_m = 5.0;
  if (draw(TrackFamily::sparse, 0.5)) {
    g.straight_cone_spacing_m = 5.0;
    g.turn_cone_spacing_m = rng.uniform(3.5, 5.0);
  }
  if (draw(TrackFamily::hairpins, 0.3)) {
    d.hairpin_layout = true;
    g.max_straight_m = 79.0;
  }
  if (draw(TrackFamily::timing_ahead, 0.7)) {
    g.min_start_straight_m = 22.0;
    g.start_behind_line_m = rng.uniform(0.3, 10.0);
    g.big_orange_cones = rng.uniform(0.0, 1.0) < 0.5;
  }
  if (draw(TrackFamily::stray_cones, 0.5)) d.stray_cones = static_cast<int>(rng.uniform(60.0, 190.0));
  if (draw(TrackFamily::shuffled, 0.5)) d.shuffle = static_cast<BoundaryShuffle>(1 + rng.next() % 3);
  g.clockwise = mixed && rng.uniform(0.0, 1.0) < 0.5;
  return d;
}

}  // namespace detail

/// One layout of a family. Errors: not_found when the generator found no rules-conform
/// layout (does not happen for the families' seeds in generalisation_suite()).
inline Expected<Track> generate_family_track(TrackFamily family, std::uint64_t seed) {
  const FamilyDraw d = detail::draw_family(family, seed);
  auto track = d.hairpin_layout ? detail::generate_layout(seed, d.generator, nullptr, detail::draw_paperclip_layout)
                                : generate_track(seed, d.generator);
  if (!track) return track.error();
  track->name = std::string(to_string(family)) + "-" + std::to_string(seed);
  detail::SplitMix64 rng(seed ^ 0xC0FFEE5EEDull);
  if (d.stray_cones > 0) scatter_stray_cones(*track, d.stray_cones, rng);
  shuffle_boundaries(*track, d.shuffle, rng);
  return track;
}

/// One layout of the generalisation suite.
struct SuiteLayout {
  TrackFamily family = TrackFamily::classic;
  std::uint64_t seed = 0;
  /// The simulator's track argument for it: "generated:FAMILY:SEED".
  std::string track_argument() const { return "generated:" + std::string(to_string(family)) + ":" + std::to_string(seed); }
};

/// The layout named by a simulator track argument "generated:FAMILY:SEED".
inline Expected<Track> generated_track(std::string_view argument) {
  constexpr std::string_view kPrefix = "generated:";
  const auto bad = [&](const std::string& why) {
    return Status(StatusCode::invalid_argument,
                  "track '" + std::string(argument) + "': " + why + " (expected generated:FAMILY:SEED)");
  };
  if (argument.substr(0, kPrefix.size()) != kPrefix) return bad("no 'generated:' prefix");
  const std::string_view rest = argument.substr(kPrefix.size());
  const std::size_t colon = rest.find(':');
  if (colon == std::string_view::npos) return bad("no seed");
  auto family = parse_track_family(rest.substr(0, colon));
  if (!family) return bad(family.error().message());
  const std::string_view digits = rest.substr(colon + 1);
  std::uint64_t seed = 0;
  if (digits.empty() || digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string_view::npos)
    return bad("the seed must be a number of 1-18 digits");
  for (char ch : digits) seed = 10 * seed + static_cast<std::uint64_t>(ch - '0');
  return generate_family_track(*family, seed);
}

/// The fixed generalisation suite: 200 layouts, 25 per family, interleaved so that any
/// prefix (CI runs the first 30) covers every family.
inline std::vector<SuiteLayout> generalisation_suite() {
  std::vector<SuiteLayout> suite;
  for (std::uint64_t k = 0; k < 25; ++k)
    for (TrackFamily f : kTrackFamilies) suite.push_back({f, 1000 + k});
  return suite;
}

}  // namespace fsd::sim
