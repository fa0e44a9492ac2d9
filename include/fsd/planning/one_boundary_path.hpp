// SPDX-License-Identifier: MIT
#pragma once
// The fallback of the gate-tree search when the view holds one boundary only (beyond the
// paper; FaSTTUBe's planner does the same with "virtual cones"). Gates need a cone on
// each side of the lane. Just past a tight hairpin apex, say, the 125 deg view holds only
// the outer row. Its colour still says on which side the lane is: right of a blue
// (left-boundary) row, left of a yellow one. So the path follows that row, `offset_m`
// inside it.
//
// The row is a chain of cones of the side's colour, each probably that colour
// (probability >= 0.5):
//   * it starts at the nearest such cone ahead of the car, within first_cone_radius_m;
//   * each next cone is the nearest unused one within max_spacing_m whose step turns at
//     most max_turn_rad from the previous step (the first step: at most
//     first_step_max_turn_rad from the car's heading; at a hairpin apex the car heads
//     across the row, which runs on beside it and back, so more than 90 deg).
// Each chain cone gives one path point: the cone moved offset_m along the row's inward
// normal (the tangent is the chord of its two neighbours in the chain). The path ends
// before a point that comes closer than min_clearance_m to any cone. That happens when
// the row was the wrong guess (e.g. a swapped colour), or when the lane is narrower than
// 2 offset_m.
//
// When both colours give a chain, the longer one is taken.
//
// Tight rows. Two cones closer than the narrowest gate (GateTreeOptions::min_gate_width_m)
// cannot stand on both sides of the lane, so a chain whose steps are all shorter than
// tight_row_spacing_m (<= that width) is one row, whatever the colours say: a *tight*
// row (tight() after build(), with at least tight_row_min_cones cones).
//   * A coloured chain whose first step is that short stays tight: its later steps must
//     be that short too. Where lanes run side by side (EUFS comp_2021's stacked hairpins,
//     rows 1.7-2.6 m spaced, about 3 m apart) a longer step leaves the row for the
//     neighbouring lane's row.
//   * A colour-blind view (no cone probably blue or yellow) has no colour to say which
//     row is which, so it uses tight rows only: the chain of any cones, again from the
//     nearest cone ahead. Its side is the side the car is on: a row the car sees on its
//     right while following it (first step to first cone) is a left boundary, and the
//     lane is right of it.
// FSG19's and the generated tracks' rows have their cones 3-5 m apart, so tight rows
// appear only where the cones stand close: tight corners and hairpins, where the lane
// after the apex leaves the view. The gate-tree planner lets a tight row override a gate
// path that crosses it (gate_tree.hpp, follow_one_boundary).
//
// All buffers are sized by the constructor; build() is noexcept and allocates nothing.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

struct OneBoundaryOptions {
  double offset_m = 1.5;             ///< path distance inside the row: half the rules' 3 m lane
  double first_cone_radius_m = 8.0;  ///< the chain starts at a cone this close to the car
  double max_spacing_m = 5.5;        ///< farther cones are not the row's next cone (rules: <= 5 m)
  double max_turn_rad = deg_to_rad(60.0);  ///< sharper bends end the chain
  /// The first step may turn this far from the car's heading (more than 90 deg: at a
  /// hairpin apex the row runs back beside the car).
  double first_step_max_turn_rad = deg_to_rad(120.0);
  double min_clearance_m = 1.0;      ///< a path point closer than this to any cone ends the path
  std::size_t min_cones = 2;         ///< shorter chains give no path
  std::size_t max_cones = 12;        ///< the chain stops here (about 20 m of row)
  /// Tight rows: steps shorter than this (0 turns tight rows off, and with them the
  /// colour-blind fallback). Keep it <= GateTreeOptions::min_gate_width_m, so a step is
  /// never a gate.
  double tight_row_spacing_m = 2.6;
  std::size_t tight_row_min_cones = 3;  ///< shorter chains are no tight row

  bool valid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(offset_m)) return fail("one_boundary.offset_m must be finite and > 0");
    if (!pos(first_cone_radius_m)) return fail("one_boundary.first_cone_radius_m must be finite and > 0");
    if (!pos(max_spacing_m)) return fail("one_boundary.max_spacing_m must be finite and > 0");
    if (!pos(max_turn_rad) || max_turn_rad > pi_v<double>)
      return fail("one_boundary.max_turn_rad must be in (0, pi]");
    if (!pos(first_step_max_turn_rad) || first_step_max_turn_rad > pi_v<double>)
      return fail("one_boundary.first_step_max_turn_rad must be in (0, pi]");
    if (!std::isfinite(min_clearance_m) || min_clearance_m < 0.0 || min_clearance_m >= offset_m)
      return fail("one_boundary.min_clearance_m must be >= 0 and < offset_m");
    if (min_cones < 2 || max_cones < min_cones)
      return fail("one_boundary: need 2 <= min_cones <= max_cones");
    if (!std::isfinite(tight_row_spacing_m) || tight_row_spacing_m < 0.0)
      return fail("one_boundary.tight_row_spacing_m must be finite and >= 0");
    if (tight_row_min_cones < 2 || max_cones < tight_row_min_cones)
      return fail("one_boundary: need 2 <= tight_row_min_cones <= max_cones");
    return true;
  }
};

/// Which boundary a one-boundary path follows.
enum class BoundarySide : unsigned char { none, left, right };

class OneBoundaryPath {
 public:
  /// `max_cones` bounds the cones of one search (buffers reserved for it). Invalid options
  /// are an error naming the field.
  static Expected<OneBoundaryPath> create(const OneBoundaryOptions& options, std::size_t max_cones) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "OneBoundaryOptions: " + why);
    return OneBoundaryPath(options, max_cones);
  }
  /// Default options, no buffers reserved (a placeholder until create()'s result is assigned).
  OneBoundaryPath() = default;

  /// Builds the path for `cones` (with their colour probabilities, same order) seen from
  /// `start`. Returns the side it follows (`none`: no chain of min_cones, or no point
  /// left); points() then holds the path without the start pose, row() the cones followed,
  /// tight() whether they are a tight row.
  BoundarySide build(std::span<const Coned> cones, std::span<const GateColorProbabilities> colour,
                     const Pose2d& start) noexcept {
    points_.clear();
    best_.clear();
    tight_ = false;
    BoundarySide side = BoundarySide::none;
    if (colour_blind(colour)) {
      if (opt_.tight_row_spacing_m > 0.0) {
        chain(cones, colour, start, BoundarySide::none, opt_.tight_row_spacing_m);
        if (chain_.size() >= opt_.tight_row_min_cones) {
          best_.assign(chain_.begin(), chain_.end());  // within the reserve
          side = side_of_car(cones, start);
          tight_ = true;
        }
      }
    } else {
      for (BoundarySide s : {BoundarySide::left, BoundarySide::right}) {
        const bool tight = chain(cones, colour, start, s, opt_.max_spacing_m);
        if (chain_.size() >= opt_.min_cones && chain_.size() > best_.size()) {
          best_.assign(chain_.begin(), chain_.end());  // within the reserve
          side = s;
          tight_ = tight && chain_.size() >= opt_.tight_row_min_cones;
        }
      }
    }
    if (side == BoundarySide::none) return side;
    const Eigen::Vector2d heading(std::cos(start.yaw), std::sin(start.yaw));
    const Eigen::Vector2d car(start.x, start.y);
    const std::size_t n = best_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& before = cones[best_[i == 0 ? 0 : i - 1]].position;
      const Eigen::Vector2d& after = cones[best_[i + 1 == n ? n - 1 : i + 1]].position;
      const Eigen::Vector2d t = (after - before).normalized();
      // Inward normal: the lane is right of a left-boundary row, left of a right one.
      const Eigen::Vector2d inward = side == BoundarySide::left ? Eigen::Vector2d(t.y(), -t.x())
                                                                : Eigen::Vector2d(-t.y(), t.x());
      const Eigen::Vector2d p = cones[best_[i]].position + opt_.offset_m * inward;
      if (points_.empty() && (p - car).dot(heading) <= 0.0) continue;  // beside or behind the car
      if (!clear_of_cones(cones, p)) break;
      points_.push_back(p);
    }
    if (points_.empty()) {
      tight_ = false;
      return BoundarySide::none;
    }
    return side;
  }

  std::span<const Eigen::Vector2d> points() const noexcept { return points_; }
  /// The indices of the row's cones, in order (valid after a build() that found a side).
  std::span<const std::size_t> row() const noexcept { return best_; }
  /// Are the row's cones a tight row (every step shorter than tight_row_spacing_m, at
  /// least tight_row_min_cones)? Colour-blind rows always are.
  bool tight() const noexcept { return tight_; }
  const OneBoundaryOptions& options() const noexcept { return opt_; }

 private:
  OneBoundaryPath(const OneBoundaryOptions& options, std::size_t max_cones) : opt_(options) {
    used_.reserve(max_cones);
    chain_.reserve(options.max_cones);
    best_.reserve(options.max_cones);
    points_.reserve(options.max_cones);
  }

  /// `none` accepts any cone (the colour-blind row).
  static bool on_side(const GateColorProbabilities& p, BoundarySide s) noexcept {
    if (s == BoundarySide::none) return true;
    return probably(p, s == BoundarySide::left ? GateColor::blue : GateColor::yellow);
  }

  // The side of the (colour-blind) row chain_: left when the car is right of its first step.
  BoundarySide side_of_car(std::span<const Coned> cones, const Pose2d& start) const noexcept {
    const Eigen::Vector2d& c0 = cones[chain_[0]].position;
    const Eigen::Vector2d step = cones[chain_[1]].position - c0;
    const Eigen::Vector2d to_car = Eigen::Vector2d(start.x, start.y) - c0;
    return step.x() * to_car.y() - step.y() * to_car.x() < 0.0 ? BoundarySide::left : BoundarySide::right;
  }

  // Fills chain_; returns whether it is tight (its first step, and so every step, shorter
  // than tight_row_spacing_m).
  bool chain(std::span<const Coned> cones, std::span<const GateColorProbabilities> colour,
             const Pose2d& start, BoundarySide s, double max_spacing_m) noexcept {
    chain_.clear();
    used_.assign(cones.size(), 0);  // within the reserve
    const Eigen::Vector2d car(start.x, start.y);
    Eigen::Vector2d dir(std::cos(start.yaw), std::sin(start.yaw));
    std::size_t first = kNone;
    double first_range = opt_.first_cone_radius_m;
    for (std::size_t i = 0; i < cones.size(); ++i) {
      const Eigen::Vector2d r = cones[i].position - car;
      if (!on_side(colour[i], s) || r.dot(dir) <= 0.0) continue;
      if (r.norm() < first_range) {
        first_range = r.norm();
        first = i;
      }
    }
    if (first == kNone) return false;
    chain_.push_back(first);
    used_[first] = 1;
    // The first step may turn up to first_step_max_turn_rad from the car's heading, later
    // ones max_turn_rad from the step before.
    double cos_limit = std::cos(opt_.first_step_max_turn_rad);
    const double cos_turn = std::cos(opt_.max_turn_rad);
    while (chain_.size() < opt_.max_cones) {
      const Eigen::Vector2d& last = cones[chain_.back()].position;
      std::size_t next = kNone;
      double nearest = max_spacing_m;
      for (std::size_t i = 0; i < cones.size(); ++i) {
        if (used_[i] || !on_side(colour[i], s)) continue;
        const Eigen::Vector2d step = cones[i].position - last;
        const double d = step.norm();
        if (d >= nearest || d <= 0.0 || step.dot(dir) < cos_limit * d) continue;
        nearest = d;
        next = i;
      }
      if (next == kNone) break;
      // A row that starts tight stays tight: a longer step would leave it.
      if (chain_.size() == 1 && nearest < opt_.tight_row_spacing_m) max_spacing_m = opt_.tight_row_spacing_m;
      dir = (cones[next].position - last) / nearest;
      cos_limit = cos_turn;
      chain_.push_back(next);
      used_[next] = 1;
    }
    return chain_.size() >= 2 && max_spacing_m <= opt_.tight_row_spacing_m;
  }

  bool clear_of_cones(std::span<const Coned> cones, const Eigen::Vector2d& p) const noexcept {
    const double c2 = opt_.min_clearance_m * opt_.min_clearance_m;
    for (const Coned& c : cones)
      if ((c.position - p).squaredNorm() < c2) return false;
    return true;
  }

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  OneBoundaryOptions opt_;
  std::vector<unsigned char> used_;
  std::vector<std::size_t> chain_, best_;
  std::vector<Eigen::Vector2d> points_;
  bool tight_ = false;
};

}  // namespace fsd::planning
