// SPDX-License-Identifier: MIT
#pragma once
// A static 2-D k-d tree over a point set: nearest-neighbour and radius queries
// in O(log n) per query on any distribution of points (a uniform grid degrades
// when the points cluster), and removal of points (queries then skip them), so
// "nearest point not yet visited" chains stay O(n log n) overall.
//
// The tree is implicit: the points are stored permuted so that for every
// range [lo, hi) the median position mid = (lo + hi) / 2 holds the splitting
// point, [lo, mid) lies on its lower side and (mid, hi) on its upper side along
// the axis of the larger extent of the range. Per node it stores the axis and
// the number of points still present in its subtree.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace fsd {

class KdTree2d {
 public:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  KdTree2d() = default;
  /// Builds over `points` (copied). Non-finite points must not be passed.
  explicit KdTree2d(std::vector<Eigen::Vector2d> points) : pts_(std::move(points)) {
    const std::size_t n = pts_.size();
    nodes_.resize(n);
    for (std::size_t i = 0; i < n; ++i) nodes_[i] = {pts_[i], i};
    axis_.assign(n, 0);
    alive_count_.assign(n, 0);
    present_.assign(n, 1);
    position_.assign(n, 0);
    build(0, n);
    for (std::size_t k = 0; k < n; ++k) position_[nodes_[k].index] = k;
    alive_ = n;
  }

  std::size_t size() const noexcept { return pts_.size(); }
  /// Points not removed.
  std::size_t alive() const noexcept { return alive_; }
  bool present(std::size_t i) const noexcept { return present_[i] != 0; }
  const Eigen::Vector2d& point(std::size_t i) const noexcept { return pts_[i]; }

  /// Removes point i from later queries (idempotent).
  void remove(std::size_t i) noexcept {
    if (!present_[i]) return;
    present_[i] = 0;
    --alive_;
    const std::size_t pos = position_[i];
    std::size_t lo = 0, hi = pts_.size();
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      --alive_count_[mid];
      if (pos == mid) return;
      if (pos < mid) hi = mid;
      else lo = mid + 1;
    }
  }

  /// Index of the nearest present point to p (kNone when none is present).
  /// Optionally its squared distance.
  std::size_t nearest(const Eigen::Vector2d& p, double* squared_distance = nullptr) const noexcept {
    return nearest_except(p, kNone, squared_distance);
  }
  /// Like nearest() but never returns point `skip` (its own nearest neighbour
  /// when p is point(skip)).
  std::size_t nearest_except(const Eigen::Vector2d& p, std::size_t skip,
                             double* squared_distance = nullptr) const noexcept {
    Best best;
    best.skip = skip;
    nearest(p, 0, pts_.size(), best);
    if (squared_distance) *squared_distance = best.d2;
    return best.index;
  }

  /// Calls fn(index, squared_distance) for every present point within `radius` of p.
  template <typename Fn>
  void for_each_within(const Eigen::Vector2d& p, double radius, Fn&& fn) const {
    if (!(radius >= 0.0)) return;
    within(p, radius * radius, 0, pts_.size(), fn);
  }

 private:
  struct Best {
    std::size_t index = kNone;
    double d2 = std::numeric_limits<double>::infinity();
    std::size_t skip = kNone;
  };

  void build(std::size_t lo, std::size_t hi) {
    if (hi - lo <= 1) {
      if (hi > lo) alive_count_[lo] = 1;
      return;
    }
    Eigen::Vector2d mn = nodes_[lo].p, mx = mn;
    for (std::size_t k = lo + 1; k < hi; ++k) {
      mn = mn.cwiseMin(nodes_[k].p);
      mx = mx.cwiseMax(nodes_[k].p);
    }
    const int axis = (mx.x() - mn.x()) >= (mx.y() - mn.y()) ? 0 : 1;
    const std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(nodes_.begin() + static_cast<std::ptrdiff_t>(lo),
                     nodes_.begin() + static_cast<std::ptrdiff_t>(mid),
                     nodes_.begin() + static_cast<std::ptrdiff_t>(hi),
                     [axis](const Node& a, const Node& b) { return a.p[axis] < b.p[axis]; });
    axis_[mid] = static_cast<std::uint8_t>(axis);
    alive_count_[mid] = hi - lo;
    build(lo, mid);
    build(mid + 1, hi);
  }

  void nearest(const Eigen::Vector2d& p, std::size_t lo, std::size_t hi, Best& best) const noexcept {
    if (lo >= hi) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    if (alive_count_[mid] == 0) return;
    const Node& node = nodes_[mid];
    const std::size_t i = node.index;
    if (present_[i] && i != best.skip) {
      const double d2 = (node.p - p).squaredNorm();
      if (d2 < best.d2) {
        best.index = i;
        best.d2 = d2;
      }
    }
    const double diff = p[axis_[mid]] - node.p[axis_[mid]];
    const bool lower_first = diff < 0.0;
    if (lower_first) nearest(p, lo, mid, best);
    else nearest(p, mid + 1, hi, best);
    if (diff * diff < best.d2) {
      if (lower_first) nearest(p, mid + 1, hi, best);
      else nearest(p, lo, mid, best);
    }
  }

  template <typename Fn>
  void within(const Eigen::Vector2d& p, double r2, std::size_t lo, std::size_t hi, Fn& fn) const {
    if (lo >= hi) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    if (alive_count_[mid] == 0) return;
    const Node& node = nodes_[mid];
    if (present_[node.index]) {
      const double d2 = (node.p - p).squaredNorm();
      if (d2 <= r2) fn(node.index, d2);
    }
    const double diff = p[axis_[mid]] - node.p[axis_[mid]];
    if (diff <= 0.0 || diff * diff <= r2) within(p, r2, lo, mid, fn);
    if (diff >= 0.0 || diff * diff <= r2) within(p, r2, mid + 1, hi, fn);
  }

  struct Node {
    Eigen::Vector2d p;
    std::size_t index;  ///< into pts_
  };
  std::vector<Eigen::Vector2d> pts_;
  std::vector<Node> nodes_;                ///< tree layout: the point at each position
  std::vector<std::size_t> position_;      ///< position of each point in nodes_
  std::vector<std::uint8_t> axis_;         ///< split axis of the node at each position
  std::vector<std::size_t> alive_count_;   ///< present points in the subtree of each node
  std::vector<std::uint8_t> present_;
  std::size_t alive_ = 0;
};

}  // namespace fsd
