// SPDX-License-Identifier: MIT
#pragma once
// Track gates (paper, "Detection of Track Centerline"): every pair of cones at a plausible
// lane width is a gate; a cone may take part in several gates; the gate's position is the
// midpoint of its two cones. Plus the colour model the gate cost uses.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fsd/core/cone.hpp"

namespace fsd::planning {

/// Colour classes the planner distinguishes (both orange sizes are "orange").
enum class GateColor : unsigned char { blue = 0, yellow, orange, unknown };
inline constexpr std::size_t kGateColorCount = 4;
using GateColorProbabilities = std::array<double, kGateColorCount>;

/// Colour probabilities of a cone: its accumulated belief when it has evidence, otherwise
/// its class label taken as certain (`unknown` stays unknown).
inline GateColorProbabilities gate_color_probabilities(const Coned& cone) noexcept {
  GateColorProbabilities p{};
  if (cone.belief.total() > 0.0f) {
    p[0] = cone.belief.probability(ConeColor::blue);
    p[1] = cone.belief.probability(ConeColor::yellow);
    p[2] = cone.belief.probability(ConeColor::orange_small) +
           cone.belief.probability(ConeColor::orange_big);
    p[3] = cone.belief.probability(ConeColor::unknown);
    return p;
  }
  switch (cone.color) {
    case ConeColor::blue: p[0] = 1.0; break;
    case ConeColor::yellow: p[1] = 1.0; break;
    case ConeColor::orange_small:
    case ConeColor::orange_big: p[2] = 1.0; break;
    case ConeColor::unknown:
    default: p[3] = 1.0; break;
  }
  return p;
}

/// Is the cone probably of colour `c` (probability >= 0.5)? The one threshold of the
/// planner's colour decisions (same-colour gates and edges, the one-boundary rows).
inline bool probably(const GateColorProbabilities& p, GateColor c) noexcept {
  return p[static_cast<std::size_t>(c)] >= 0.5;
}

/// Both cones probably blue, or both probably yellow: the colours put them on one side.
inline bool probably_same_side_colour(const GateColorProbabilities& a, const GateColorProbabilities& b) noexcept {
  return (probably(a, GateColor::blue) && probably(b, GateColor::blue)) ||
         (probably(a, GateColor::yellow) && probably(b, GateColor::yellow));
}

/// No cone is probably blue or yellow: the colours say nothing about which side a cone is
/// on (a colour-blind view; orange cones stand on both sides).
inline bool colour_blind(std::span<const GateColorProbabilities> cones) noexcept {
  for (const GateColorProbabilities& p : cones)
    if (probably(p, GateColor::blue) || probably(p, GateColor::yellow)) return false;
  return true;
}

/// A pair of cones the car may drive between.
struct Gate {
  std::uint32_t a = 0;                                 ///< index of the first cone
  std::uint32_t b = 0;                                 ///< index of the second cone
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();       ///< midpoint: the path point
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();   ///< unit normal of a->b
  double width_m = 0.0;                                ///< distance between the cones
  /// The two cones are also a boundary edge (both probably the same colour and close,
  /// see GateTreeOptions::same_color_edge_m): driving through it crosses a boundary.
  bool boundary_edge = false;
};

}  // namespace fsd::planning
