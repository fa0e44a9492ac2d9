// SPDX-License-Identifier: MIT
#pragma once
// The textbook baseline for the benchmark: every particle owns a std::vector
// of its cones, copied whole when a particle is duplicated by resampling
// (O(M)), and searched linearly (O(M) per query). Same interface as
// SharedConeMap, so BasicFastSlam runs on either.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fsd/slam/landmark.hpp"

namespace fsd::slam {

class NaiveConeMap {
 public:
  using Handle = std::uint32_t;
  static constexpr Handle kNull = 0xFFFFFFFFu;

  explicit NaiveConeMap(double /*cell_size_m*/ = 4.0) noexcept {}
  NaiveConeMap(const NaiveConeMap&) = delete;
  NaiveConeMap& operator=(const NaiveConeMap&) = delete;
  NaiveConeMap(NaiveConeMap&&) noexcept = default;
  NaiveConeMap& operator=(NaiveConeMap&&) noexcept = default;

  /// `maps` vectors of `cones` capacity each (reused, so the copies of the
  /// steady state do not allocate).
  void reserve(std::size_t maps, std::size_t cones) {
    maps_.reserve(maps);
    free_.reserve(maps);
    while (maps_.size() < maps) {
      maps_.emplace_back().reserve(cones);
      free_.push_back(static_cast<Handle>(maps_.size() - 1));
    }
    cones_ = cones;
  }

  Handle empty() const noexcept { return kNull; }
  /// A deep copy (this is what makes the naive map O(M) per resampled particle).
  Handle share(Handle h) {
    if (h == kNull) return kNull;
    const Handle c = alloc();
    maps_[c] = maps_[h];
    return c;
  }
  void release(Handle h) noexcept {
    if (h == kNull) return;
    maps_[h].clear();
    free_.push_back(h);
  }
  std::size_t size(Handle h) const noexcept { return h == kNull ? 0 : maps_[h].size(); }

  template <typename F>
  void for_each_in_box(Handle h, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const {
    if (h == kNull) return;
    const auto& v = maps_[h];
    for (std::uint32_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d& m = v[i].mean;
      if (m.x() >= lo.x() && m.x() <= hi.x() && m.y() >= lo.y() && m.y() <= hi.y()) f(LandmarkId{0, i}, v[i]);
    }
  }
  template <typename F>
  void for_each(Handle h, F&& f) const {
    if (h == kNull) return;
    const auto& v = maps_[h];
    for (std::uint32_t i = 0; i < v.size(); ++i) f(LandmarkId{0, i}, v[i]);
  }
  const Landmark* find(Handle h, LandmarkId id) const noexcept {
    return h != kNull && id.slot < maps_[h].size() ? &maps_[h][id.slot] : nullptr;
  }
  Landmark* mutate(Handle& h, LandmarkId id) noexcept {
    return h != kNull && id.slot < maps_[h].size() ? &maps_[h][id.slot] : nullptr;
  }
  bool insert(Handle& h, const Landmark& l, LandmarkId* id = nullptr) {
    if (h == kNull) h = alloc();
    if (id) *id = LandmarkId{0, static_cast<std::uint32_t>(maps_[h].size())};
    maps_[h].push_back(l);
    return true;
  }
  void erase(Handle& h, LandmarkId id) noexcept {
    if (h == kNull || id.slot >= maps_[h].size()) return;
    auto& v = maps_[h];
    v[id.slot] = v.back();
    v.pop_back();
  }
  LandmarkId rehome(Handle&, LandmarkId id) noexcept { return id; }

  template <typename Need, typename Edit>
  void edit_box(Handle& h, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Need&& need, Edit&& edit) noexcept {
    if (h == kNull) return;
    auto& v = maps_[h];
    for (std::size_t i = 0; i < v.size();) {
      const Eigen::Vector2d& m = v[i].mean;
      const bool in = m.x() >= lo.x() && m.x() <= hi.x() && m.y() >= lo.y() && m.y() <= hi.y();
      if (in && need(static_cast<const Landmark&>(v[i])) && !edit(v[i])) {
        v[i] = v.back();
        v.pop_back();
      } else {
        ++i;
      }
    }
  }

 private:
  Handle alloc() {
    if (free_.empty()) {
      maps_.emplace_back().reserve(cones_);
      return static_cast<Handle>(maps_.size() - 1);
    }
    const Handle h = free_.back();
    free_.pop_back();
    return h;
  }
  std::vector<std::vector<Landmark>> maps_;
  std::vector<Handle> free_;
  std::size_t cones_ = 0;
};

}  // namespace fsd::slam
