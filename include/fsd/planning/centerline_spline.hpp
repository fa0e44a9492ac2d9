// SPDX-License-Identifier: MIT
#pragma once
// Arc-length parametrised cubic spline through centerline points (paper: "points that are
// equally spaced 4 m apart which are interpolated using a cubic spline with spline
// parameter p"). Fitting uses double; every evaluation is a template on the scalar so
// ceres::Jet (the MPC's autodiff) flows through position, heading, curvature and the
// nearest-point projection.
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "fsd/core/status.hpp"

namespace fsd::planning {

namespace detail {
/// The value part of a scalar: the number itself for arithmetic types, `.a` for ceres::Jet.
template <typename T>
double scalar_part(const T& v) noexcept {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(v);
  } else {
    return static_cast<double>(v.a);
  }
}
}  // namespace detail

/// Resamples a polyline at (nearly) equal spacing: the spacing is adjusted so that the
/// length is an integer multiple of it. For a closed polyline the closing edge counts and
/// the last sample is not a duplicate of the first. Returns the input when it is shorter
/// than two points or has zero length.
inline std::vector<Eigen::Vector2d> resample_polyline(const std::vector<Eigen::Vector2d>& pts,
                                                      bool closed, double spacing_m) {
  if (pts.size() < 2 || !(spacing_m > 0.0)) return pts;
  std::vector<double> cum(1, 0.0);
  const std::size_t n_edges = closed ? pts.size() : pts.size() - 1;
  for (std::size_t i = 0; i < n_edges; ++i)
    cum.push_back(cum.back() + (pts[(i + 1) % pts.size()] - pts[i]).norm());
  const double total = cum.back();
  if (!(total > 0.0)) return pts;
  const auto n_seg = static_cast<std::size_t>(std::max(1.0, std::round(total / spacing_m)));
  const double step = total / static_cast<double>(n_seg);
  std::vector<Eigen::Vector2d> out;
  const std::size_t n_out = closed ? n_seg : n_seg + 1;
  out.reserve(n_out);
  std::size_t e = 0;
  for (std::size_t k = 0; k < n_out; ++k) {
    const double s = std::min(total, step * static_cast<double>(k));
    while (e + 1 < n_edges && cum[e + 1] < s) ++e;
    const double len = cum[e + 1] - cum[e];
    const double u = len > 0.0 ? (s - cum[e]) / len : 0.0;
    out.push_back(pts[e] + u * (pts[(e + 1) % pts.size()] - pts[e]));
  }
  return out;
}

/// Cubic spline x(s), y(s) with s ≈ arc length (knots re-spaced by the spline's own arc
/// length, `reparam_iterations` times). Closed splines are periodic (C2 across the seam);
/// open splines are natural and continue as straight lines beyond their ends.
class CenterlineSpline {
 public:
  template <typename T>
  using Vec2 = Eigen::Matrix<T, 2, 1>;

  CenterlineSpline() = default;

  /// Fits the spline. Needs ≥ 2 points (≥ 3 when closed), all finite, consecutive points
  /// distinct. For a closed spline do not repeat the first point at the end.
  static Expected<CenterlineSpline> fit(const std::vector<Eigen::Vector2d>& points, bool closed,
                                        int reparam_iterations = 2) {
    const std::size_t n = points.size();
    if (n < (closed ? 3u : 2u))
      return Status(StatusCode::invalid_argument,
                    closed ? "a closed spline needs at least 3 points"
                           : "an open spline needs at least 2 points");
    if (reparam_iterations < 0 || reparam_iterations > 10)
      return Status(StatusCode::invalid_argument, "reparam_iterations must be in [0, 10]");
    for (std::size_t i = 0; i < n; ++i)
      if (!points[i].allFinite())
        return Status(StatusCode::numerical_error,
                      "spline point " + std::to_string(i) + " is not finite");
    CenterlineSpline s;
    s.closed_ = closed;
    s.pts_ = points;
    const std::size_t n_seg = closed ? n : n - 1;
    std::vector<double> h(n_seg);
    for (std::size_t i = 0; i < n_seg; ++i) {
      h[i] = (points[(i + 1) % n] - points[i]).norm();
      if (!(h[i] > 1e-9))
        return Status(StatusCode::invalid_argument,
                      "spline points " + std::to_string(i) + " and " +
                          std::to_string((i + 1) % n) + " coincide");
    }
    s.solve(h);
    for (int it = 0; it < reparam_iterations; ++it) {
      for (std::size_t i = 0; i < n_seg; ++i) h[i] = s.segment_arc_length(i);
      s.solve(h);
    }
    return s;
  }

  bool closed() const noexcept { return closed_; }
  bool empty() const noexcept { return knots_.empty(); }
  double length_m() const noexcept { return knots_.empty() ? 0.0 : knots_.back(); }
  std::size_t segment_count() const noexcept { return coef_.size(); }
  /// The points the spline was fitted through; knot i (progress knots()[i]) is point i.
  const std::vector<Eigen::Vector2d>& points() const noexcept { return pts_; }
  const std::vector<double>& knots() const noexcept { return knots_; }

  /// Progress wrapped into [0, length) for closed splines; unchanged for open ones.
  template <typename T>
  T wrap(const T& s) const noexcept {
    if (!closed_ || knots_.empty()) return s;
    const double L = length_m();
    const double k = std::floor(detail::scalar_part(s) / L);
    return s - T(k * L);
  }

  template <typename T>
  Vec2<T> position(const T& s) const noexcept {
    Vec2<T> p, d1, d2;
    eval(s, &p, &d1, &d2);
    return p;
  }
  /// dP/ds (unit length up to the arc-length approximation).
  template <typename T>
  Vec2<T> derivative(const T& s) const noexcept {
    Vec2<T> p, d1, d2;
    eval(s, &p, &d1, &d2);
    return d1;
  }
  template <typename T>
  T heading(const T& s) const noexcept {
    using std::atan2;
    const Vec2<T> d1 = derivative(s);
    return atan2(d1.y(), d1.x());
  }
  /// Signed curvature (positive = turning left).
  template <typename T>
  T curvature(const T& s) const noexcept {
    using std::sqrt;
    Vec2<T> p, d1, d2;
    eval(s, &p, &d1, &d2);
    const T n2 = d1.squaredNorm();
    return (d1.x() * d2.y() - d1.y() * d2.x()) / (n2 * sqrt(n2));
  }

  /// Progress of the point of the spline nearest to q (global search).
  template <typename T>
  T project(const Vec2<T>& q) const noexcept {
    return project_in(q, 0, coef_.size());
  }
  /// Nearest point searched only within [hint_s - window_m, hint_s + window_m]: use it when
  /// the spline passes near itself (skidpad crossing, hairpins) and the progress is known.
  template <typename T>
  T project(const Vec2<T>& q, double hint_s, double window_m) const noexcept {
    if (coef_.empty()) return T(0);
    const double L = length_m();
    if (!(window_m > 0.0) || (closed_ && 2.0 * window_m >= L)) return project(q);
    double lo = hint_s - window_m, hi = hint_s + window_m;
    if (!closed_) {
      lo = std::max(lo, 0.0);
      hi = std::min(hi, L);
      if (lo > hi) lo = hi;
    }
    return project_range(q, lo, hi);
  }

  /// Signed lateral offset of q from the spline at progress s (positive = left).
  template <typename T>
  T lateral_offset(const Vec2<T>& q, const T& s) const noexcept {
    Vec2<T> p, d1, d2;
    eval(s, &p, &d1, &d2);
    using std::sqrt;
    const Vec2<T> r = q - p;
    return (d1.x() * r.y() - d1.y() * r.x()) / sqrt(d1.squaredNorm());
  }

 private:
  struct Coef {
    Eigen::Vector4d x, y;  // a + b u + c u^2 + d u^3, u = s - knot
  };

  // Second derivatives M from the tridiagonal (natural) or cyclic (periodic) system;
  // dense LU because it runs once per fit on ≤ a few hundred points.
  void solve(const std::vector<double>& h) {
    const std::size_t n = pts_.size();
    const std::size_t n_seg = h.size();
    knots_.assign(n_seg + 1, 0.0);
    for (std::size_t i = 0; i < n_seg; ++i) knots_[i + 1] = knots_[i] + h[i];
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n),
                                              static_cast<Eigen::Index>(n));
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 2);
    auto P = [&](std::size_t i) { return pts_[i % n]; };
    for (std::size_t i = 0; i < n; ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      if (!closed_ && (i == 0 || i == n - 1)) {
        A(r, r) = 1.0;  // natural end: M = 0
        continue;
      }
      const std::size_t im = (i + n_seg - 1) % n_seg;  // segment before point i
      const std::size_t ip = i % n_seg;                // segment after point i
      const double h0 = h[im], h1 = h[ip];
      const auto cm = static_cast<Eigen::Index>((i + n - 1) % n);
      const auto cp = static_cast<Eigen::Index>((i + 1) % n);
      A(r, cm) += h0 / 6.0;
      A(r, r) += (h0 + h1) / 3.0;
      A(r, cp) += h1 / 6.0;
      const Eigen::Vector2d g = (P(i + 1) - P(i)) / h1 - (P(i) - P(i + n - 1)) / h0;
      rhs(r, 0) = g.x();
      rhs(r, 1) = g.y();
    }
    const Eigen::MatrixXd M = A.partialPivLu().solve(rhs);
    coef_.resize(n_seg);
    for (std::size_t i = 0; i < n_seg; ++i) {
      const auto a = static_cast<Eigen::Index>(i);
      const auto b = static_cast<Eigen::Index>((i + 1) % n);
      const double hi = h[i];
      for (int d = 0; d < 2; ++d) {
        const double y0 = P(i)(d), y1 = P(i + 1)(d);
        const double m0 = M(a, d), m1 = M(b, d);
        Eigen::Vector4d c(y0, (y1 - y0) / hi - hi * (2.0 * m0 + m1) / 6.0, m0 / 2.0,
                          (m1 - m0) / (6.0 * hi));
        (d == 0 ? coef_[i].x : coef_[i].y) = c;
      }
    }
  }

  double segment_arc_length(std::size_t i) const {
    // 5-point Gauss-Legendre on |P'(u)|.
    static constexpr double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                      0.5384693101056831, 0.9061798459386640};
    static constexpr double kW[5] = {0.2369268850561891, 0.4786286704993665,
                                      0.5688888888888889, 0.4786286704993665,
                                      0.2369268850561891};
    const double h = knots_[i + 1] - knots_[i];
    double len = 0.0;
    for (int k = 0; k < 5; ++k) {
      const double u = 0.5 * h * (kX[k] + 1.0);
      const Coef& c = coef_[i];
      const double dx = c.x[1] + 2.0 * c.x[2] * u + 3.0 * c.x[3] * u * u;
      const double dy = c.y[1] + 2.0 * c.y[2] * u + 3.0 * c.y[3] * u * u;
      len += kW[k] * std::sqrt(dx * dx + dy * dy);
    }
    return 0.5 * h * len;
  }

  std::size_t segment_of(double s) const noexcept {
    const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
    const auto idx = static_cast<std::ptrdiff_t>(it - knots_.begin()) - 1;
    return static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(idx, 0, static_cast<std::ptrdiff_t>(coef_.size()) - 1));
  }

  template <typename T>
  void eval(const T& s_in, Vec2<T>* p, Vec2<T>* d1, Vec2<T>* d2) const noexcept {
    if (coef_.empty()) {
      p->setConstant(T(std::numeric_limits<double>::quiet_NaN()));
      d1->setConstant(T(std::numeric_limits<double>::quiet_NaN()));
      d2->setConstant(T(std::numeric_limits<double>::quiet_NaN()));
      return;
    }
    const T s = wrap(s_in);
    const double sv = detail::scalar_part(s);
    const double L = length_m();
    if (!closed_ && (sv < 0.0 || sv > L)) {
      // Straight continuation beyond the ends.
      const bool before = sv < 0.0;
      const double s_end = before ? 0.0 : L;
      Vec2<double> pe, de, dd;
      eval_segment(before ? 0 : coef_.size() - 1, s_end, &pe, &de, &dd);
      const T u = s - T(s_end);
      *p = Vec2<T>(T(pe.x()) + T(de.x()) * u, T(pe.y()) + T(de.y()) * u);
      *d1 = de.cast<T>();
      d2->setZero();
      return;
    }
    eval_segment(segment_of(sv), s, p, d1, d2);
  }

  template <typename T>
  void eval_segment(std::size_t i, const T& s, Vec2<T>* p, Vec2<T>* d1,
                    Vec2<T>* d2) const noexcept {
    const Coef& c = coef_[i];
    const T u = s - T(knots_[i]);
    auto poly = [&](const Eigen::Vector4d& k, T* v, T* dv, T* ddv) {
      *v = T(k[0]) + u * (T(k[1]) + u * (T(k[2]) + u * T(k[3])));
      *dv = T(k[1]) + u * (T(2.0 * k[2]) + u * T(3.0 * k[3]));
      *ddv = T(2.0 * k[2]) + u * T(6.0 * k[3]);
    };
    poly(c.x, &(*p)(0), &(*d1)(0), &(*d2)(0));
    poly(c.y, &(*p)(1), &(*d1)(1), &(*d2)(1));
  }

  template <typename T>
  T project_in(const Vec2<T>& q, std::size_t seg_begin, std::size_t seg_end) const noexcept {
    if (coef_.empty()) return T(0);
    const Eigen::Vector2d qd(detail::scalar_part(q.x()), detail::scalar_part(q.y()));
    double best_s = 0.0, best_d = std::numeric_limits<double>::infinity();
    constexpr int kSamples = 8;
    for (std::size_t i = seg_begin; i < seg_end; ++i) {
      const double h = knots_[i + 1] - knots_[i];
      for (int k = 0; k <= kSamples; ++k) {
        const double s = knots_[i] + h * k / kSamples;
        const double d = (position(s) - qd).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best_s = s;
        }
      }
    }
    return refine(q, best_s, knots_[seg_begin], knots_[seg_end]);
  }

  template <typename T>
  T project_range(const Vec2<T>& q, double lo, double hi) const noexcept {
    const Eigen::Vector2d qd(detail::scalar_part(q.x()), detail::scalar_part(q.y()));
    const double len = hi - lo;
    const int n = std::max(2, static_cast<int>(std::ceil(len / 0.5)));
    double best_s = lo, best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= n; ++k) {
      const double s = lo + len * k / n;
      const double d = (position(s) - qd).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best_s = s;
      }
    }
    return wrap(refine(q, best_s, lo, hi));
  }

  // Newton on f(s) = (P(s) - q) . P'(s) = 0 in the scalar T, so for a Jet the result
  // carries the implicit derivative ds/dq.
  template <typename T>
  T refine(const Vec2<T>& q, double s0, double lo, double hi) const noexcept {
    T s = T(s0);
    for (int it = 0; it < 12; ++it) {
      Vec2<T> p, d1, d2;
      eval(s, &p, &d1, &d2);
      const Vec2<T> r = p - q;
      const T f = r.dot(d1);
      T fp = d1.dot(d1) + r.dot(d2);
      if (!(detail::scalar_part(fp) > 1e-9)) fp = d1.dot(d1);
      const T step = f / fp;
      const double sv = detail::scalar_part(s - step);
      if (!closed_ && (sv < lo || sv > hi)) {
        s = T(std::clamp(sv, lo, hi));
        break;
      }
      s = s - step;
      if (std::abs(detail::scalar_part(step)) < 1e-10) break;
    }
    return wrap(s);
  }

  bool closed_ = false;
  std::vector<Eigen::Vector2d> pts_;
  std::vector<double> knots_;
  std::vector<Coef> coef_;
};

}  // namespace fsd::planning
