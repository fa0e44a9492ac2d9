// SPDX-License-Identifier: MIT
#pragma once
// Minimum-curvature racing line (TUM's global race-trajectory optimisation, "mincurv"
// with iterative re-linearisation): the offsets n inside the lane that minimise the sum of
// squared curvatures of the line, sum_i kappa_i(n)^2, kappa the Menger curvature of every
// three consecutive points. kappa is not linear in n (the headings and spacing of the line
// change with it), so each iteration linearises it around the current line and solves the
// box-constrained QP
//
//   min |kappa + J dn|^2 + lambda |dn|^2   s.t.  -right - n <= dn <= left - n,  |dn| <= trust,
//
// (J is tridiagonal: kappa_i depends on n_{i-1}, n_i, n_{i+1}, so the QP's Hessian is
// pentadiagonal, cyclic on a closed lane), accepts the step if the true sum fell and
// otherwise halves the trust region; it stops when no offset moves more than the
// tolerance. The speed profile on the result is the QSS profile of line_lap_time.hpp with
// the same VehicleParams as the simulator's bound.
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fsd/planning/box_qp.hpp"
#include "fsd/planning/race_line.hpp"

namespace fsd::planning {

struct MinCurvatureOptions {
  int max_iterations = 30;         ///< re-linearisations (each one box QP)
  double tolerance_m = 1e-3;       ///< stop when no offset moves more than this
  double trust_region_m = 1.0;     ///< first step limit per offset (halved when a step does not lower the sum)
  double damping = 1e-6;           ///< lambda of the step (1/m^2 per m^2): keeps the QP definite on straights
  LineEvaluationOptions evaluation{};  ///< the dense lap-time evaluation of the result
  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (max_iterations < 1 || max_iterations > 1000) return fail("min curvature: max_iterations must be in [1, 1000]");
    if (!(std::isfinite(tolerance_m) && tolerance_m > 0.0)) return fail("min curvature: tolerance_m must be > 0");
    if (!(std::isfinite(trust_region_m) && trust_region_m > 0.0)) return fail("min curvature: trust_region_m must be > 0");
    if (!(std::isfinite(damping) && damping > 0.0)) return fail("min curvature: damping must be > 0");
    return evaluation.valid(why);
  }
};

/// Sum of squared discrete curvatures of the line with `offset`.
inline double curvature_energy(const RaceLane& lane, const std::vector<double>& offset, DiscreteLineGeometry& g) {
  g.compute(lane, offset, false);
  double e = 0.0;
  for (double k : g.kappa) e += k * k;
  return e;
}

namespace detail {

/// The Jacobian of the closed line's discrete curvatures by its lateral offsets: row i holds
/// the derivatives of kappa_i by the offsets of points i-1, i and i+1 (`g` computed with
/// derivatives).
inline Eigen::SparseMatrix<double> curvature_jacobian(const DiscreteLineGeometry& g) {
  const auto n = static_cast<Eigen::Index>(g.dk.size());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(3 * n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d& d = g.dk[static_cast<std::size_t>(i)];
    if (d.isZero()) continue;
    t.emplace_back(i, (i + n - 1) % n, d[0]);
    t.emplace_back(i, i, d[1]);
    t.emplace_back(i, (i + 1) % n, d[2]);
  }
  Eigen::SparseMatrix<double> J(n, n);
  J.setFromTriplets(t.begin(), t.end());
  return J;
}

/// One Gauss-Newton step of the curvature energy within the lane and the trust region.
inline Eigen::VectorXd curvature_step(const RaceLane& lane, const std::vector<double>& offset,
                                      const DiscreteLineGeometry& g, double trust, double damping) {
  const auto n = static_cast<Eigen::Index>(lane.size());
  const Eigen::SparseMatrix<double> J = curvature_jacobian(g);
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  const Eigen::Map<const Eigen::VectorXd> kappa(g.kappa.data(), n);
  const Eigen::SparseMatrix<double> H = 2.0 * (Eigen::SparseMatrix<double>(J.transpose() * J) + damping * I);
  const Eigen::VectorXd grad = 2.0 * (J.transpose() * kappa);
  Eigen::VectorXd lo(n), hi(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    lo[i] = std::max(-lane.right_m[k] - offset[k], -trust);
    hi[i] = std::min(lane.left_m[k] - offset[k], trust);
    if (hi[i] - lo[i] < 1e-9) {  // an offset at its bound with no room: a box 1 um wide
      const double mid = 0.5 * (lo[i] + hi[i]);
      lo[i] = mid - 5e-7, hi[i] = mid + 5e-7;
    }
  }
  Eigen::VectorXd dn = Eigen::VectorXd::Zero(n);
  solve_box_qp(H, grad, lo, hi, dn);
  return dn;
}

}  // namespace detail

/// The minimum-curvature line in `lane` for `car` (the car only enters the speed profile).
inline Expected<RaceLine> min_curvature_line(const RaceLane& lane, const VehicleParams& car,
                                             const MinCurvatureOptions& o = {}) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  if (const Status s = check_lane(lane); !s.ok()) return s;
  const std::size_t n = lane.size();
  std::vector<double> offset(n);
  for (std::size_t i = 0; i < n; ++i) offset[i] = std::clamp(0.0, -lane.right_m[i], lane.left_m[i]);
  DiscreteLineGeometry g;
  double energy = curvature_energy(lane, offset, g);
  double trust = o.trust_region_m;
  RaceLine out;
  std::vector<double> trial(n);
  for (int it = 0; it < o.max_iterations; ++it) {
    out.iterations = it + 1;
    g.compute(lane, offset, true);
    const Eigen::VectorXd dn = detail::curvature_step(lane, offset, g, trust, o.damping);
    for (std::size_t i = 0; i < n; ++i)
      trial[i] = std::clamp(offset[i] + dn[static_cast<Eigen::Index>(i)], -lane.right_m[i], lane.left_m[i]);
    const double e = curvature_energy(lane, trial, g);
    const double moved = dn.cwiseAbs().maxCoeff();
    if (e <= energy) {
      offset.swap(trial);
      energy = e;
    } else {
      trust *= 0.5;
    }
    if (moved < o.tolerance_m || trust < o.tolerance_m) {
      out.converged = true;
      break;
    }
  }
  out.offset_m = offset;
  out.points = line_points(lane, offset);
  auto profile = evaluate_line(out.points, lane.closed, car, o.evaluation);
  if (!profile) return profile.error();
  out.profile = std::move(*profile);
  return out;
}

}  // namespace fsd::planning
