// SPDX-License-Identifier: MIT
#pragma once
// Boundary segments bucketed in a uniform grid, so the rules checker finds the
// segments near a point and the pairs of segments that may cross without
// testing all pairs (O(n^2) -> O(n) for boundaries whose cones are spaced
// about one cell apart). Cells are keyed (sorted vector, binary search), so
// empty space costs nothing. A segment spanning more than kMaxCells cells is
// kept in a separate list that every query scans.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "fsd/sim/detail/track_geometry.hpp"

namespace fsd::sim::detail {

class SegmentGrid {
 public:
  struct Box {
    P2 min, max;
  };
  static constexpr std::int64_t kMaxCells = 64;

  /// Buckets the boxes (one per segment) in cells of at least `cell` metres.
  SegmentGrid(std::vector<Box> boxes, double cell) : boxes_(std::move(boxes)) {
    if (boxes_.empty()) return;
    P2 lo = boxes_.front().min, hi = boxes_.front().max;
    for (const Box& b : boxes_) {
      lo = {std::min(lo.x, b.min.x), std::min(lo.y, b.min.y)};
      hi = {std::max(hi.x, b.max.x), std::max(hi.y, b.max.y)};
    }
    origin_ = lo;
    // At most ~2^20 cells per axis, so cell indices fit the 32-bit halves of a key.
    const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
    cell_ = std::max({cell, extent / double(1 << 20), 1e-9});
    stamp_.assign(boxes_.size(), 0);
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      const auto [x0, y0] = index(boxes_[i].min);
      const auto [x1, y1] = index(boxes_[i].max);
      if ((x1 - x0 + 1) * (y1 - y0 + 1) > kMaxCells) {
        long_.push_back(static_cast<std::uint32_t>(i));
        continue;
      }
      for (std::int64_t x = x0; x <= x1; ++x)
        for (std::int64_t y = y0; y <= y1; ++y) cells_.emplace_back(key(x, y), static_cast<std::uint32_t>(i));
    }
    std::sort(cells_.begin(), cells_.end());
  }

  double cell_size() const noexcept { return cell_; }

  /// Calls fn(i) once for every segment whose box meets the square of half
  /// side r around p (so every segment within distance r of p, at least).
  template <typename Fn>
  void for_each_near(P2 p, double r, Fn&& fn) const {
    if (boxes_.empty()) return;
    ++query_;
    auto visit = [&](std::uint32_t i) {
      if (stamp_[i] == query_) return;
      stamp_[i] = query_;
      const Box& b = boxes_[i];
      if (b.max.x < p.x - r || b.min.x > p.x + r || b.max.y < p.y - r || b.min.y > p.y + r) return;
      fn(static_cast<std::size_t>(i));
    };
    for (std::uint32_t i : long_) visit(i);
    const auto [x0, y0] = index({p.x - r, p.y - r});
    const auto [x1, y1] = index({p.x + r, p.y + r});
    for (std::int64_t x = x0; x <= x1; ++x) {
      // One range per column: keys of a column are contiguous in y.
      auto it = std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(key(x, y0), std::uint32_t{0}));
      for (; it != cells_.end() && it->first <= key(x, y1); ++it) visit(it->second);
    }
  }

  /// Calls fn(i, j), i < j, once for every pair of segments whose boxes share a cell.
  template <typename Fn>
  void for_each_close_pair(Fn&& fn) const {
    for (std::size_t a = 0; a < cells_.size();) {
      std::size_t b = a;
      while (b < cells_.size() && cells_[b].first == cells_[a].first) ++b;
      for (std::size_t u = a; u < b; ++u)
        for (std::size_t v = u + 1; v < b; ++v) {
          const std::uint32_t i = std::min(cells_[u].second, cells_[v].second);
          const std::uint32_t j = std::max(cells_[u].second, cells_[v].second);
          // Report the pair only in the first cell both boxes cover.
          const P2 corner{std::max(boxes_[i].min.x, boxes_[j].min.x), std::max(boxes_[i].min.y, boxes_[j].min.y)};
          const auto [cx, cy] = index(corner);
          if (key(cx, cy) == cells_[a].first) fn(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
        }
      a = b;
    }
    // Long segments against everything (each pair once).
    std::vector<char> is_long(boxes_.size(), 0);
    for (std::uint32_t i : long_) is_long[i] = 1;
    for (std::uint32_t i : long_)
      for (std::size_t j = 0; j < boxes_.size(); ++j)
        if (j != i && (!is_long[j] || j > i)) fn(std::min<std::size_t>(i, j), std::max<std::size_t>(i, j));
  }

 private:
  std::pair<std::int64_t, std::int64_t> index(P2 p) const noexcept {
    auto clamp = [](double v) { return static_cast<std::int64_t>(std::clamp(std::floor(v), -1.0, double(1 << 21))); };
    return {clamp((p.x - origin_.x) / cell_), clamp((p.y - origin_.y) / cell_)};
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y) noexcept {
    return (static_cast<std::uint64_t>(x + 1) << 32) | static_cast<std::uint64_t>(y + 1);
  }

  std::vector<Box> boxes_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cells_;
  std::vector<std::uint32_t> long_;
  P2 origin_{};
  double cell_ = 1.0;
  mutable std::vector<std::uint64_t> stamp_;  ///< last query that visited each segment
  mutable std::uint64_t query_ = 0;
};

}  // namespace fsd::sim::detail
