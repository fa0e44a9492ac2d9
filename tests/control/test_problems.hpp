// SPDX-License-Identifier: MIT
#pragma once
// Shared fixtures of the control tests: simple centerlines and random feasible starts.
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "fsd/control.hpp"

namespace fsd::control::test {

/// Closed oval: two straights of `straight_m` joined by half circles of radius `r_m`.
inline planning::CenterlineSpline oval(double straight_m = 60.0, double r_m = 15.0, double spacing = 4.0) {
  std::vector<Eigen::Vector2d> pts;
  const double pi = std::acos(-1.0);
  for (double s = 0; s < straight_m; s += spacing) pts.emplace_back(s, -r_m);
  const int n_arc = static_cast<int>(std::ceil(pi * r_m / spacing));
  for (int i = 0; i < n_arc; ++i) {
    const double a = -pi / 2 + pi * i / n_arc;
    pts.emplace_back(straight_m + r_m * std::cos(a), r_m * std::sin(a));
  }
  for (double s = straight_m; s > 0; s -= spacing) pts.emplace_back(s, r_m);
  for (int i = 0; i < n_arc; ++i) {
    const double a = pi / 2 + pi * i / n_arc;
    pts.emplace_back(r_m * std::cos(a), r_m * std::sin(a));
  }
  return planning::CenterlineSpline::fit(pts, true).value();
}

/// A measured state near the centerline at progress s with offset, heading error, speed.
inline MpcMeasurement state_on(const planning::CenterlineSpline& sp, double s, double offset_m,
                               double heading_err, double v, double steer = 0.0, double force = 0.0) {
  MpcMeasurement m;
  const Eigen::Vector2d p = sp.position(s);
  const double h = sp.heading(s);
  m.state << p.x() - std::sin(h) * offset_m, p.y() + std::cos(h) * offset_m, h + heading_err, v, 0.0,
      v * sp.curvature(s);
  m.steer_rad = steer;
  m.force_N = force;
  return m;
}

}  // namespace fsd::control::test
