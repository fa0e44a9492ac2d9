// SPDX-License-Identifier: MIT
#pragma once
// A racing line inside a RaceLane: one lateral offset per lane sample, the points it
// makes, and the discrete geometry both optimisers work on — Menger curvature of every
// three consecutive points and the segment lengths, with their derivatives with respect
// to the offsets (each point moves along its lane normal).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "fsd/planning/line_lap_time.hpp"
#include "fsd/planning/race_lane.hpp"

namespace fsd::planning {

/// What a line optimiser returns.
struct RaceLine {
  std::vector<double> offset_m;          ///< lateral offset from the lane's reference at each sample (left positive)
  std::vector<Eigen::Vector2d> points;   ///< the line
  LineProfile profile;                   ///< its QSS profile on the dense spline (lap_s is the line's lap time)
  int iterations = 0;                    ///< optimiser iterations
  int evaluations = 0;                   ///< lap-time evaluations (minimum time)
  bool converged = false;                ///< the optimiser met its tolerance (else it stopped at its cap)
};

/// The points of the line with `offset` in `lane`.
inline std::vector<Eigen::Vector2d> line_points(const RaceLane& lane, const std::vector<double>& offset) {
  std::vector<Eigen::Vector2d> p(lane.size());
  for (std::size_t i = 0; i < lane.size(); ++i) p[i] = lane.point(i, offset[i]);
  return p;
}

/// Signed Menger curvature of a -> b -> c and its gradient with respect to each point:
/// kappa = 2 C / (|ab| |bc| |ca|), C = cross(b - a, c - a) (twice the signed area).
inline double menger_with_gradient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                                   Eigen::Vector2d& ga, Eigen::Vector2d& gb, Eigen::Vector2d& gc) noexcept {
  const Eigen::Vector2d ab = b - a, bc = c - b, ca = a - c;
  const double lab = ab.norm(), lbc = bc.norm(), lca = ca.norm();
  const double den = lab * lbc * lca;
  if (!(den > 1e-12)) {
    ga.setZero(), gb.setZero(), gc.setZero();
    return 0.0;
  }
  const double C = ab.x() * (c - a).y() - ab.y() * (c - a).x();
  const double k = 2.0 * C / den;
  auto perp = [](const Eigen::Vector2d& v) { return Eigen::Vector2d(v.y(), -v.x()); };  // dC/da = perp(b - c)
  // d(den)/den = dlab/lab + dlbc/lbc + dlca/lca.
  ga = 2.0 * perp(b - c) / den - k * (-ab / (lab * lab) + ca / (lca * lca));
  gb = 2.0 * perp(c - a) / den - k * (ab / (lab * lab) - bc / (lbc * lbc));
  gc = 2.0 * perp(a - b) / den - k * (bc / (lbc * lbc) - ca / (lca * lca));
  return k;
}

/// Discrete geometry of a line: curvature at each point (0 at the ends of an open line)
/// and the length of each segment (ds[i] from point i to i + 1; ds[n-1] closes a closed
/// line, 0 on an open one). With `dk` (3 per point: d kappa_i / d offset_{i-1, i, i+1})
/// and `dds` (2 per segment: d ds_i / d offset_{i, i+1}) the derivatives too.
struct DiscreteLineGeometry {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> kappa, ds;
  std::vector<Eigen::Vector3d> dk;
  std::vector<Eigen::Vector2d> dds;

  void compute(const RaceLane& lane, const std::vector<double>& offset, bool derivatives) {
    const std::size_t n = lane.size();
    points.resize(n), kappa.assign(n, 0.0), ds.assign(n, 0.0);
    if (derivatives) dk.assign(n, Eigen::Vector3d::Zero()), dds.assign(n, Eigen::Vector2d::Zero());
    for (std::size_t i = 0; i < n; ++i) points[i] = lane.point(i, offset[i]);
    const bool closed = lane.closed;
    for (std::size_t i = 0; i < n; ++i) {
      if (!closed && (i == 0 || i + 1 == n)) continue;
      const std::size_t im = (i + n - 1) % n, ip = (i + 1) % n;
      Eigen::Vector2d ga, gb, gc;
      kappa[i] = menger_with_gradient(points[im], points[i], points[ip], ga, gb, gc);
      if (derivatives) dk[i] = {ga.dot(lane.normal[im]), gb.dot(lane.normal[i]), gc.dot(lane.normal[ip])};
    }
    const std::size_t segs = closed ? n : n - 1;
    for (std::size_t i = 0; i < segs; ++i) {
      const std::size_t ip = (i + 1) % n;
      const Eigen::Vector2d d = points[ip] - points[i];
      ds[i] = d.norm();
      if (derivatives && ds[i] > 0.0) {
        const Eigen::Vector2d u = d / ds[i];
        dds[i] = {-u.dot(lane.normal[i]), u.dot(lane.normal[ip])};
      }
    }
  }
};

/// Checks a lane and offsets for a line optimiser (sizes, finiteness, offsets in range).
inline Status check_lane(const RaceLane& lane) {
  const std::size_t n = lane.size();
  if (n < (lane.closed ? 3u : 2u)) return Status(StatusCode::invalid_argument, "race line: the lane has too few samples");
  if (lane.normal.size() != n || lane.left_m.size() != n || lane.right_m.size() != n)
    return Status(StatusCode::invalid_argument, "race line: the lane's vectors differ in size");
  for (std::size_t i = 0; i < n; ++i)
    if (!lane.reference[i].allFinite() || !lane.normal[i].allFinite() || !std::isfinite(lane.left_m[i]) ||
        !std::isfinite(lane.right_m[i]) || lane.left_m[i] < -lane.right_m[i])
      return Status(StatusCode::invalid_argument, "race line: lane sample " + std::to_string(i) +
                                                      " is not finite or its offset range is empty");
  return Status();
}

}  // namespace fsd::planning
