// SPDX-License-Identifier: MIT
#pragma once
// Uniform grid over the gate midpoints of one gate-tree search: with cells of
// search_radius_m (bigger if the map needs more cells than reserved), a node only looks
// at the gates of the 3 x 3 cells around it instead of every gate.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fsd/core/pose2.hpp"
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

class GateGrid {
 public:
  /// Buffers for `max_gates` gates and `max_cells` cells (no allocation in build()).
  void reserve(std::size_t max_gates, std::size_t max_cells) {
    cell_of_.reserve(max_gates);
    cell_gates_.reserve(max_gates);
    cell_start_.reserve(max_cells + 1);
  }

  /// Sorts the gates into cells of `cell_m` (doubled until at most `max_cells` cover the
  /// gates and the start).
  void build(const Pose2d& start, std::span<const Gate> gates, double cell_m, std::size_t max_cells) noexcept {
    Eigen::Vector2d lo(start.x, start.y), hi = lo;
    for (const Gate& g : gates) {
      lo = lo.cwiseMin(g.mid);
      hi = hi.cwiseMax(g.mid);
    }
    cell_m_ = cell_m;
    const Eigen::Vector2d ext = hi - lo;
    // In doubles: far-apart (but finite) cones must not overflow an integer conversion.
    auto cells = [&](double c) {
      return (std::floor(ext.x() / c) + 1.0) * (std::floor(ext.y() / c) + 1.0);
    };
    while (cells(cell_m_) > static_cast<double>(max_cells)) cell_m_ *= 2.0;
    nx_ = static_cast<std::size_t>(ext.x() / cell_m_) + 1;
    ny_ = static_cast<std::size_t>(ext.y() / cell_m_) + 1;
    lo_ = lo;
    cell_start_.assign(nx_ * ny_ + 1, 0);
    cell_of_.clear();
    for (const Gate& g : gates) {
      const std::size_t c = cell_y(g.mid.y()) * nx_ + cell_x(g.mid.x());
      cell_of_.push_back(static_cast<std::uint32_t>(c));
      ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < nx_ * ny_; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_gates_.assign(gates.size(), 0);
    // Fill using cell_start_ as a cursor, then restore it.
    for (std::size_t i = 0; i < gates.size(); ++i)
      cell_gates_[cell_start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = nx_ * ny_; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
  }

  /// Calls f(gate index) for every gate in the cells that overlap the square of half
  /// side r around (x, y), row by row.
  template <typename F>
  void for_each_near(double x, double y, double r, F&& f) const {
    const std::size_t x0 = cell_x(x - r), x1 = cell_x(x + r);
    const std::size_t y0 = cell_y(y - r), y1 = cell_y(y + r);
    for (std::size_t cy = y0; cy <= y1; ++cy) {
      for (std::size_t cx = x0; cx <= x1; ++cx) {
        const std::size_t c = cy * nx_ + cx;
        for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) f(cell_gates_[k]);
      }
    }
  }

 private:
  std::size_t cell_x(double x) const noexcept {
    const double f = (x - lo_.x()) / cell_m_;
    return f <= 0.0 ? 0 : f >= static_cast<double>(nx_ - 1) ? nx_ - 1 : static_cast<std::size_t>(f);
  }
  std::size_t cell_y(double y) const noexcept {
    const double f = (y - lo_.y()) / cell_m_;
    return f <= 0.0 ? 0 : f >= static_cast<double>(ny_ - 1) ? ny_ - 1 : static_cast<std::size_t>(f);
  }

  std::vector<std::uint32_t> cell_of_, cell_gates_, cell_start_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  double cell_m_ = 8.0;
  std::size_t nx_ = 1, ny_ = 1;
};

}  // namespace fsd::planning
