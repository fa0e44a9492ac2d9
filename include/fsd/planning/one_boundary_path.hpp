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
//     most max_turn_rad from the previous step (the first step: at most 90 deg from the
//     car's heading).
// Each chain cone gives one path point: the cone moved offset_m along the row's inward
// normal (the tangent is the chord of its two neighbours in the chain). The path ends
// before a point that comes closer than min_clearance_m to any cone. That happens when
// the row was the wrong guess (e.g. a swapped colour), or when the lane is narrower than
// 2 offset_m.
//
// When both colours give a chain, the longer one is taken.
//
// A colour-blind view (no cone probably blue or yellow) has no colour to say which row
// is which. There the row is the chain of any cones, again from the nearest cone ahead,
// but with steps shorter than colour_blind_max_spacing_m and at least
// colour_blind_min_cones cones. Two cones closer than the narrowest gate
// (GateTreeOptions::min_gate_width_m) cannot stand on both sides of the lane, so such a
// chain is one row. Its side is the side the car is on: a row the car sees on its right
// while following it (first step to first cone) is a left boundary, and the lane is right
// of it. FSG19's and the generated tracks' rows have their cones 3-5 m apart, so this
// finds rows only where the cones stand close: tight corners and hairpins, where the lane
// after the apex leaves the view.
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
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

struct OneBoundaryOptions {
  double offset_m = 1.5;             ///< path distance inside the row: half the rules' 3 m lane
  double first_cone_radius_m = 8.0;  ///< the chain starts at a cone this close to the car
  double max_spacing_m = 5.5;        ///< farther cones are not the row's next cone (rules: <= 5 m)
  double max_turn_rad = deg_to_rad(60.0);  ///< sharper bends end the chain
  double min_clearance_m = 1.0;      ///< a path point closer than this to any cone ends the path
  std::size_t min_cones = 2;         ///< shorter chains give no path
  std::size_t max_cones = 12;        ///< the chain stops here (about 20 m of row)
  /// Colour-blind rows: steps shorter than this (0 turns the colour-blind row off). Keep it
  /// <= GateTreeOptions::min_gate_width_m, so a step is never a gate.
  double colour_blind_max_spacing_m = 2.6;
  std::size_t colour_blind_min_cones = 3;  ///< shorter colour-blind chains give no path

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
    if (!std::isfinite(min_clearance_m) || min_clearance_m < 0.0 || min_clearance_m >= offset_m)
      return fail("one_boundary.min_clearance_m must be >= 0 and < offset_m");
    if (min_cones < 2 || max_cones < min_cones)
      return fail("one_boundary: need 2 <= min_cones <= max_cones");
    if (!std::isfinite(colour_blind_max_spacing_m) || colour_blind_max_spacing_m < 0.0)
      return fail("one_boundary.colour_blind_max_spacing_m must be finite and >= 0");
    if (colour_blind_min_cones < 2 || max_cones < colour_blind_min_cones)
      return fail("one_boundary: need 2 <= colour_blind_min_cones <= max_cones");
    return true;
  }
};

/// Which boundary a one-boundary path follows.
enum class BoundarySide : unsigned char { none, left, right };

class OneBoundaryPath {
 public:
  /// `options` must be valid(); `max_cones` bounds the cones of one search.
  OneBoundaryPath(const OneBoundaryOptions& options, std::size_t max_cones) : opt_(options) {
    used_.reserve(max_cones);
    chain_.reserve(options.max_cones);
    best_.reserve(options.max_cones);
    points_.reserve(options.max_cones);
  }

  /// Builds the path for `cones` (with their colour probabilities, same order) seen from
  /// `start`. Returns the side it follows (`none`: no chain of min_cones, or no point
  /// left); points() then holds the path without the start pose, row() the cones followed.
  BoundarySide build(std::span<const Coned> cones, std::span<const GateColorProbabilities> colour,
                     const Pose2d& start) noexcept {
    points_.clear();
    best_.clear();
    BoundarySide side = BoundarySide::none;
    if (colour_blind(colour)) {
      if (opt_.colour_blind_max_spacing_m > 0.0) {
        chain(cones, colour, start, BoundarySide::none, opt_.colour_blind_max_spacing_m);
        if (chain_.size() >= opt_.colour_blind_min_cones) {
          best_.assign(chain_.begin(), chain_.end());  // within the reserve
          side = side_of_car(cones, start);
        }
      }
    } else {
      for (BoundarySide s : {BoundarySide::left, BoundarySide::right}) {
        chain(cones, colour, start, s, opt_.max_spacing_m);
        if (chain_.size() >= opt_.min_cones && chain_.size() > best_.size()) {
          best_.assign(chain_.begin(), chain_.end());  // within the reserve
          side = s;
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
    return points_.empty() ? BoundarySide::none : side;
  }

  std::span<const Eigen::Vector2d> points() const noexcept { return points_; }
  /// The indices of the row's cones, in order (valid after a build() that found a side).
  std::span<const std::size_t> row() const noexcept { return best_; }
  const OneBoundaryOptions& options() const noexcept { return opt_; }

 private:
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

  void chain(std::span<const Coned> cones, std::span<const GateColorProbabilities> colour,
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
    if (first == kNone) return;
    chain_.push_back(first);
    used_[first] = 1;
    // The first step may turn up to 90 deg from the car's heading, later ones max_turn_rad.
    double cos_limit = 0.0;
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
      dir = (cones[next].position - last) / nearest;
      cos_limit = cos_turn;
      chain_.push_back(next);
      used_[next] = 1;
    }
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
};

}  // namespace fsd::planning
