// SPDX-License-Identifier: MIT
#pragma once
// Convex QP with box constraints and a sparse Hessian:
//
//   min 1/2 x' H x + g' x   s.t.  lo <= x <= hi,   H symmetric positive definite.
//
// Primal-dual interior point with Mehrotra's predictor-corrector: every iteration folds
// the bound multipliers into the diagonal, H + Z_l / S_l + Z_u / S_u, factors it once
// (sparse LDL', the pattern analysed once per solve) and solves twice. The number of
// iterations (15-30) does not grow with the conditioning of H, which for a racing line's
// curvature (a fourth-difference operator) grows with the fourth power of the samples.
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

namespace fsd::planning {

struct BoxQpResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  ///< max(dual residual / max(1, |g|), complementarity) at the end
};

/// Solves the QP; `x` holds a start (clamped inside the box) on entry and the solution on
/// return. Needs lo < hi elementwise (equal bounds: pass a box a few micrometres wide).
inline BoxQpResult solve_box_qp(const Eigen::SparseMatrix<double>& H, const Eigen::VectorXd& g,
                                const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXd& x,
                                int max_iterations = 60, double tolerance = 1e-9) {
  const Eigen::Index n = g.size();
  BoxQpResult res;
  const Eigen::VectorXd width = (hi - lo).cwiseMax(1e-12);
  // Start strictly inside: at least 1 % of the box from each bound.
  x = x.cwiseMax(lo + 0.01 * width).cwiseMin(hi - 0.01 * width);
  Eigen::VectorXd zl = Eigen::VectorXd::Ones(n), zu = Eigen::VectorXd::Ones(n);
  const double scale = std::max(1.0, g.cwiseAbs().maxCoeff());
  // K = H + the barrier's diagonal; H + I first puts every diagonal entry into the pattern.
  Eigen::SparseMatrix<double> identity(n, n);
  identity.setIdentity();
  Eigen::SparseMatrix<double> K = H + identity;
  K.makeCompressed();
  const Eigen::VectorXd h_diag = K.diagonal() - Eigen::VectorXd::Ones(n);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.analyzePattern(K);
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXd sl = x - lo, su = hi - x;
    const Eigen::VectorXd rd = H * x + g - zl + zu;
    const double mu = (sl.dot(zl) + su.dot(zu)) / static_cast<double>(2 * n);
    res.iterations = it;
    res.residual = std::max(rd.cwiseAbs().maxCoeff() / scale, mu);
    if (res.residual < tolerance) {
      res.converged = true;
      return res;
    }
    const Eigen::VectorXd dl = zl.cwiseQuotient(sl), du = zu.cwiseQuotient(su);
    K.diagonal() = h_diag + dl + du;
    ldlt.factorize(K);
    if (ldlt.info() != Eigen::Success) return res;
    // Direction for complementarity targets tl (lower) and tu (upper).
    auto direction = [&](const Eigen::VectorXd& tl, const Eigen::VectorXd& tu, Eigen::VectorXd& dx,
                         Eigen::VectorXd& dzl, Eigen::VectorXd& dzu) {
      const Eigen::VectorXd rhs = -rd + tl.cwiseQuotient(sl) - zl - tu.cwiseQuotient(su) + zu;
      dx = ldlt.solve(rhs);
      dzl = (tl - sl.cwiseProduct(zl) - zl.cwiseProduct(dx)).cwiseQuotient(sl);
      dzu = (tu - su.cwiseProduct(zu) + zu.cwiseProduct(dx)).cwiseQuotient(su);
    };
    auto max_step = [&](const Eigen::VectorXd& dx, const Eigen::VectorXd& dzl, const Eigen::VectorXd& dzu) {
      double a = 1.0 / 0.995;  // uncapped up to the full step after the 0.995 back-off
      for (Eigen::Index j = 0; j < n; ++j) {
        if (dx[j] < 0.0) a = std::min(a, -sl[j] / dx[j]);
        if (dx[j] > 0.0) a = std::min(a, su[j] / dx[j]);
        if (dzl[j] < 0.0) a = std::min(a, -zl[j] / dzl[j]);
        if (dzu[j] < 0.0) a = std::min(a, -zu[j] / dzu[j]);
      }
      return a;
    };
    Eigen::VectorXd dx, dzl, dzu;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    direction(zero, zero, dx, dzl, dzu);
    const double a_aff = std::min(1.0, max_step(dx, dzl, dzu));
    const double mu_aff = ((sl + a_aff * dx).dot(zl + a_aff * dzl) + (su - a_aff * dx).dot(zu + a_aff * dzu)) /
                          static_cast<double>(2 * n);
    const double sigma = std::pow(std::clamp(mu_aff / std::max(mu, 1e-300), 0.0, 1.0), 3);
    const Eigen::VectorXd tl = Eigen::VectorXd::Constant(n, sigma * mu) - dx.cwiseProduct(dzl);
    const Eigen::VectorXd tu = Eigen::VectorXd::Constant(n, sigma * mu) + dx.cwiseProduct(dzu);
    direction(tl, tu, dx, dzl, dzu);
    const double a = std::min(1.0, 0.995 * max_step(dx, dzl, dzu));
    x += a * dx;
    zl = (zl + a * dzl).cwiseMax(1e-300);
    zu = (zu + a * dzu).cwiseMax(1e-300);
    x = x.cwiseMax(lo + 1e-14 * width).cwiseMin(hi - 1e-14 * width);
    res.iterations = it + 1;
  }
  const Eigen::VectorXd rd = H * x + g - zl + zu;
  const double mu = ((x - lo).dot(zl) + (hi - x).dot(zu)) / static_cast<double>(2 * n);
  res.residual = std::max(rd.cwiseAbs().maxCoeff() / scale, mu);
  res.converged = res.residual < tolerance;
  return res;
}

}  // namespace fsd::planning
