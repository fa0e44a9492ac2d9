// SPDX-License-Identifier: MIT
#pragma once
// The QSS lap time of a line given as points, evaluated on a dense cubic spline through
// them: the spline's analytic curvature at samples `sample_spacing_m` apart, then the QSS
// speed profile of fsd/models/qss_speed.hpp (the simulator's bound uses the same model).
// A spline through the points cannot hide a sharp bend the points make (a kink between
// neighbouring points makes it overshoot, which raises its curvature), and it does not
// average curvature over a window, so an optimiser cannot gain time by exploiting the
// estimate: this is the figure a racing line is judged by.
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/models/qss_speed.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::planning {

struct LineEvaluationOptions {
  double max_speed_mps = 35.0;     ///< top speed cap of the QSS profile (the simulator's bound uses 35)
  double sample_spacing_m = 0.1;   ///< the dense spline is sampled at most this far apart
  bool valid(std::string* why = nullptr) const {
    if (!(std::isfinite(max_speed_mps) && max_speed_mps > 0.0) ||
        !(std::isfinite(sample_spacing_m) && sample_spacing_m > 0.0 && sample_spacing_m <= 1.0)) {
      if (why) *why = "line evaluation: max_speed_mps must be > 0 and sample_spacing_m in (0, 1]";
      return false;
    }
    return true;
  }
};

/// A line's QSS profile at its own points (taken from the dense evaluation).
struct LineProfile {
  double lap_s = 0.0;                ///< closed: flying lap; open: start to end at the free-end profile
  double length_m = 0.0;             ///< along the dense spline
  std::vector<double> s_m;           ///< distance along the line at each point
  std::vector<double> curvature;     ///< spline curvature at each point (1/m, left positive)
  std::vector<double> speed_mps;     ///< QSS speed at each point
  std::vector<double> lateral_mps2;  ///< speed^2 x curvature at each point
};

namespace detail {

/// Second derivatives of a chord-length cubic spline through `p` (one coordinate at a
/// time): h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (D_i - D_{i-1}),
/// cyclic when closed, natural ends (M = 0) when open. Symmetric positive definite.
inline Eigen::MatrixX2d spline_second_derivatives(const std::vector<Eigen::Vector2d>& p,
                                                  const std::vector<double>& h, bool closed) {
  const auto n = static_cast<Eigen::Index>(p.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i == n - 1)) {
      t.emplace_back(i, i, 1.0);
      continue;
    }
    const Eigen::Index im = (i + n - 1) % n, ip = (i + 1) % n;
    const double h0 = h[static_cast<std::size_t>(im)], h1 = h[static_cast<std::size_t>(i)];
    t.emplace_back(i, i, 2.0 * (h0 + h1));
    if (closed || im != 0) t.emplace_back(i, im, h0);
    if (closed || ip != n - 1) t.emplace_back(i, ip, h1);
    const Eigen::Vector2d d = (p[static_cast<std::size_t>(ip)] - p[static_cast<std::size_t>(i)]) / h1 -
                              (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(im)]) / h0;
    rhs.row(i) = 6.0 * d.transpose();
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) return Eigen::MatrixX2d::Constant(n, 2, std::nan(""));
  return ldlt.solve(rhs);
}

}  // namespace detail

/// QSS profile of the line through `points` (>= 3 closed, >= 2 open; consecutive points
/// distinct, the closing point not repeated) for the car `car`.
inline Expected<LineProfile> evaluate_line(const std::vector<Eigen::Vector2d>& points, bool closed,
                                           const VehicleParams& car, const LineEvaluationOptions& o = {}) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  if (!car.valid(&why)) return Status(StatusCode::invalid_argument, "line evaluation: vehicle: " + why);
  const std::size_t n = points.size();
  if (n < (closed ? 3u : 2u)) return Status(StatusCode::invalid_argument, "line evaluation: too few points");
  const std::size_t segs = closed ? n : n - 1;
  std::vector<double> h(n, 0.0);
  for (std::size_t i = 0; i < segs; ++i) {
    h[i] = (points[(i + 1) % n] - points[i]).norm();
    if (!(h[i] > 1e-9) || !std::isfinite(h[i]))
      return Status(StatusCode::invalid_argument,
                    "line evaluation: points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                        " coincide or are not finite");
  }
  const Eigen::MatrixX2d M = detail::spline_second_derivatives(points, h, closed);
  if (!M.allFinite()) return Status(StatusCode::numerical_error, "line evaluation: the spline did not solve");
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> kappa;
  std::vector<std::size_t> knot_sample(n, 0);
  for (std::size_t i = 0; i < segs; ++i) {
    const Eigen::Vector2d m0 = M.row(static_cast<Eigen::Index>(i)).transpose();
    const Eigen::Vector2d m1 = M.row(static_cast<Eigen::Index>((i + 1) % n)).transpose();
    const Eigen::Vector2d d = (points[(i + 1) % n] - points[i]) / h[i] - h[i] * (2.0 * m0 + m1) / 6.0;
    const auto steps = static_cast<int>(std::ceil(h[i] / o.sample_spacing_m));
    knot_sample[i] = xy.size();
    for (int k = 0; k < steps; ++k) {
      const double u = h[i] * k / steps;
      xy.push_back(points[i] + u * (d + u * (0.5 * m0 + u * (m1 - m0) / (6.0 * h[i]))));
      const Eigen::Vector2d d1 = d + u * m0 + u * u * (m1 - m0) / (2.0 * h[i]);
      const Eigen::Vector2d d2 = m0 + u * (m1 - m0) / h[i];
      kappa.push_back((d1.x() * d2.y() - d1.y() * d2.x()) / std::pow(d1.squaredNorm(), 1.5));
    }
  }
  if (!closed) {
    knot_sample[n - 1] = xy.size();
    xy.push_back(points.back());
    kappa.push_back(0.0);  // natural end
  }
  const std::size_t m = xy.size();
  std::vector<double> ds(m, 0.0);
  for (std::size_t k = 0; k < (closed ? m : m - 1); ++k) ds[k] = (xy[(k + 1) % m] - xy[k]).norm();
  const QssGripModel grip{car};
  std::vector<double> v(m);
  for (std::size_t k = 0; k < m; ++k) v[k] = grip.corner_limit(kappa[k], o.max_speed_mps);
  qss_passes(kappa, ds, grip, closed, false, 0.0, v);
  LineProfile out;
  out.lap_s = qss_profile_time(v, ds, closed);
  std::vector<double> s(m, 0.0);
  for (std::size_t k = 1; k < m; ++k) s[k] = s[k - 1] + ds[k - 1];
  out.length_m = closed ? s.back() + ds.back() : s.back();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = knot_sample[i];
    out.s_m.push_back(s[k]);
    out.curvature.push_back(kappa[k]);
    out.speed_mps.push_back(v[k]);
    out.lateral_mps2.push_back(v[k] * v[k] * kappa[k]);
  }
  return out;
}

}  // namespace fsd::planning
