// SPDX-License-Identifier: MIT
#pragma once
// A centerline as an arc-length parameterised polyline, resampled uniformly,
// with lane widths and curvature: the geometry the oracle driver, the QSS speed
// profile and the off-course check share.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"

namespace fsd::sim {

struct PathProjection {
  double s_m = 0.0;             ///< arc length of the closest point
  double lateral_m = 0.0;       ///< signed distance, > 0 left of the path
  std::size_t segment = 0;
};

class ReferencePath {
 public:
  /// Builds from centerline points (at least 3, finite, distinct consecutive);
  /// `spacing_m` is the resampling step.
  static Expected<ReferencePath> create(const std::vector<CenterlinePoint>& pts, bool closed,
                                        double spacing_m = 0.5) {
    if (pts.size() < 3) return Status(StatusCode::invalid_argument, "centerline needs >= 3 points");
    if (!(spacing_m > 0.0)) return Status(StatusCode::invalid_argument, "spacing_m must be > 0");
    std::vector<double> s(1, 0.0);
    std::vector<CenterlinePoint> p;
    p.push_back(pts.front());
    for (std::size_t i = 1; i < pts.size(); ++i) {
      if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y))
        return Status(StatusCode::invalid_argument, "centerline point " + std::to_string(i) + " is not finite");
      const double d = std::hypot(pts[i].x - p.back().x, pts[i].y - p.back().y);
      if (d < 1e-6) continue;  // duplicate point
      p.push_back(pts[i]);
      s.push_back(s.back() + d);
    }
    if (closed) {
      const double d = std::hypot(p.front().x - p.back().x, p.front().y - p.back().y);
      if (d < 1e-6) {
        p.pop_back();
        s.pop_back();
        s.push_back(s.back() + std::hypot(p.front().x - p.back().x, p.front().y - p.back().y));
      } else {
        s.push_back(s.back() + d);
      }
      p.push_back(p.front());  // segment back to the start
    }
    if (p.size() < 3) return Status(StatusCode::invalid_argument, "centerline is degenerate");
    // Bounded memory for any input: 10^7 samples is a 5000 km path at 0.5 m.
    if (!(s.back() / spacing_m < 1e7))
      return Status(StatusCode::invalid_argument, "centerline of " + std::to_string(s.back()) +
                                                      " m is too long to resample every " +
                                                      std::to_string(spacing_m) + " m");
    ReferencePath path;
    path.closed_ = closed;
    path.length_ = s.back();
    const std::size_t n = std::max<std::size_t>(3, static_cast<std::size_t>(std::ceil(path.length_ / spacing_m)));
    path.ds_ = path.length_ / static_cast<double>(n);
    std::size_t seg = 0;
    const std::size_t samples = closed ? n : n + 1;
    for (std::size_t k = 0; k < samples; ++k) {
      const double sk = std::min(path.length_, k * path.ds_);
      while (seg + 2 < s.size() && s[seg + 1] < sk) ++seg;
      const double t = (sk - s[seg]) / std::max(1e-12, s[seg + 1] - s[seg]);
      const auto& a = p[seg];
      const auto& b = p[seg + 1];
      auto lerp = [t](double u, double v) {
        if (!std::isfinite(u)) return v;
        if (!std::isfinite(v)) return u;
        return u + t * (v - u);
      };
      path.xy_.emplace_back(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
      path.width_left_.push_back(lerp(a.width_left_m, b.width_left_m));
      path.width_right_.push_back(lerp(a.width_right_m, b.width_right_m));
    }
    path.compute_heading_and_curvature();
    return path;
  }

  double length_m() const noexcept { return length_; }
  bool closed() const noexcept { return closed_; }
  std::size_t size() const noexcept { return xy_.size(); }
  double spacing_m() const noexcept { return ds_; }
  const std::vector<Eigen::Vector2d>& points() const noexcept { return xy_; }
  double s_of(std::size_t i) const noexcept { return static_cast<double>(i) * ds_; }

  /// Arc length brought into [0, length) on a closed path, clamped on an open one.
  double normalise(double s) const noexcept {
    if (closed_) {
      s = std::fmod(s, length_);
      return s < 0.0 ? s + length_ : s;
    }
    return std::clamp(s, 0.0, length_);
  }

  Eigen::Vector2d point_at(double s) const noexcept {
    const auto [i, t] = locate(s);
    return xy_[i] + t * (xy_[next(i)] - xy_[i]);
  }
  double heading_at(double s) const noexcept {
    const auto [i, t] = locate(s);
    return wrap_angle(heading_[i] + t * angle_diff(heading_[next(i)], heading_[i]));
  }
  double curvature_at(double s) const noexcept {
    const auto [i, t] = locate(s);
    return curvature_[i] + t * (curvature_[next(i)] - curvature_[i]);
  }
  double width_left_at(double s) const noexcept { return width_left_[locate(s).first]; }
  double width_right_at(double s) const noexcept { return width_right_[locate(s).first]; }
  double curvature(std::size_t i) const noexcept { return curvature_[i]; }

  /// Closest point on the path. With a hint (previous s) only a window of
  /// +-`window_m` around it is searched, which keeps the answer on the right
  /// branch where the track passes close to itself.
  PathProjection project(const Eigen::Vector2d& p, double hint_s = -1.0, double window_m = 15.0) const noexcept {
    const std::size_t segs = closed_ ? xy_.size() : xy_.size() - 1;
    std::size_t first = 0, count = segs;
    if (hint_s >= 0.0) {
      const auto w = static_cast<std::size_t>(std::ceil(window_m / ds_));
      count = std::min(segs, 2 * w + 1);
      const auto h = static_cast<std::size_t>(normalise(hint_s) / ds_);
      first = closed_ ? (h + segs - std::min(w, segs)) % segs : (h > w ? h - w : 0);
      if (!closed_) count = std::min(count, segs - first);
    }
    PathProjection best;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = (first + k) % segs;
      const Eigen::Vector2d a = xy_[i], b = xy_[next(i)];
      const Eigen::Vector2d ab = b - a;
      const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
      const Eigen::Vector2d q = a + t * ab;
      const double d2 = (p - q).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        const double cross = ab.x() * (p - a).y() - ab.y() * (p - a).x();
        best.s_m = normalise((static_cast<double>(i) + t) * ds_);
        best.lateral_m = std::copysign(std::sqrt(d2), cross);
        best.segment = i;
      }
    }
    return best;
  }

 private:
  std::size_t next(std::size_t i) const noexcept {
    return closed_ ? (i + 1) % xy_.size() : std::min(i + 1, xy_.size() - 1);
  }
  std::pair<std::size_t, double> locate(double s) const noexcept {
    const double u = normalise(s) / ds_;
    std::size_t i = static_cast<std::size_t>(u);
    if (i >= xy_.size()) i = xy_.size() - 1;
    if (!closed_ && i == xy_.size() - 1) return {i, 0.0};
    return {i, u - static_cast<double>(i)};
  }
  void compute_heading_and_curvature() {
    const std::size_t n = xy_.size();
    heading_.resize(n);
    curvature_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t ip = closed_ ? (i + 1) % n : std::min(i + 1, n - 1);
      const std::size_t im = closed_ ? (i + n - 1) % n : (i == 0 ? 0 : i - 1);
      const Eigen::Vector2d d = xy_[ip] - xy_[im];
      heading_[i] = std::atan2(d.y(), d.x());
    }
    // Curvature from the heading change over +-2 m, robust to the polyline's
    // small kinks (a cone-derived centerline is only piecewise smooth).
    const auto w = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(2.0 / ds_)));
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t ip, im;
      if (closed_) {
        ip = (i + w) % n;
        im = (i + n - w % n) % n;
      } else {
        ip = std::min(i + w, n - 1);
        im = i >= w ? i - w : 0;
      }
      const double span = closed_ ? 2.0 * static_cast<double>(w) * ds_
                                  : static_cast<double>(ip - im) * ds_;
      curvature_[i] = span > 0.0 ? angle_diff(heading_[ip], heading_[im]) / span : 0.0;
    }
  }

  bool closed_ = false;
  double length_ = 0.0, ds_ = 0.5;
  std::vector<Eigen::Vector2d> xy_;
  std::vector<double> width_left_, width_right_, heading_, curvature_;
};

}  // namespace fsd::sim
