// SPDX-License-Identifier: MIT
#pragma once
// Structure-exploiting QP solver for the MPC's linear-quadratic subproblem:
//
//   min  sum_k 1/2 [x;u]' [Q S'; S R] [x;u] + q'x + r'u  + 1/2 x_N' Q_N x_N + q_N' x_N
//   s.t. x_{k+1} = A_k x_k + B_k u_k + c_k,  x_0 given,  Gx_k x_k + Gu_k u_k <= h_k.
//
// Primal-dual interior point (Mehrotra predictor-corrector). Why interior point and not
// active set: the soft lane/friction rows change their active set many times per lap, and
// an active-set method pays a refactorisation per change while its worst case grows with
// the number of changes; the interior point does a fixed, small number of iterations
// (10-20) whatever the active set, which is what a hard real-time budget needs. Each
// iteration folds the inequalities into the stage Hessians as Gx' Sigma Gx (Sigma =
// lambda / s) and solves the equality-constrained LQ problem with one backward Riccati
// recursion and one forward pass: O(H (nx^3 + nu^3 + nc nx^2)). The corrector reuses the
// predictor's factorisation (only the vector recursion is repeated). All storage is
// sized at construction; solve() does not allocate.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace fsd::control {

template <int NX, int NU, int NC>
struct QpStage {
  Eigen::Matrix<double, NX, NX> Q, A;
  Eigen::Matrix<double, NU, NX> S;
  Eigen::Matrix<double, NU, NU> R;
  Eigen::Matrix<double, NX, NU> B;
  Eigen::Matrix<double, NX, 1> q, c;
  Eigen::Matrix<double, NU, 1> r;
  Eigen::Matrix<double, NC, NX> Gx;
  Eigen::Matrix<double, NC, NU> Gu;
  Eigen::Matrix<double, NC, 1> h;
};

enum class QpStatus { solved, max_iterations, not_convex, numerical_error };

struct QpResult {
  QpStatus status = QpStatus::numerical_error;
  int iterations = 0;
  double kkt_residual = std::numeric_limits<double>::infinity();  ///< max(stationarity / max(1, |gradient|), primal, mu)
  double mu = 0.0;
  double stationarity = 0.0;  ///< relative to max(1, |gradient|)
  double primal = 0.0;
};

template <int NX, int NU, int NC>
class RiccatiIpQp {
 public:
  using Stage = QpStage<NX, NU, NC>;
  using VX = Eigen::Matrix<double, NX, 1>;
  using VU = Eigen::Matrix<double, NU, 1>;
  using VC = Eigen::Matrix<double, NC, 1>;
  using MXX = Eigen::Matrix<double, NX, NX>;
  using MUX = Eigen::Matrix<double, NU, NX>;
  using MUU = Eigen::Matrix<double, NU, NU>;

  explicit RiccatiIpQp(int max_horizon = 0) { resize(max_horizon); }

  /// Allocates for horizons up to n (the only allocating call).
  void resize(int n) {
    const auto N = static_cast<std::size_t>(std::max(n, 0));
    stages_.resize(N);
    x_.resize(N + 1), xn_.resize(N + 1), u_.resize(N), un_.resize(N);
    bx_.resize(N + 1), bu_.resize(N), bs_.resize(N), bl_.resize(N);
    s_.resize(N), lam_.resize(N), ds_.resize(N), dl_.resize(N), rp_.resize(N), corr_.resize(N);
    P_.resize(N + 1), p_.resize(N + 1), K_.resize(N), Hux_.resize(N), llt_.resize(N);
    Qt_.resize(N), St_.resize(N), Rt_.resize(N);
    max_n_ = n;
  }
  int max_horizon() const noexcept { return max_n_; }
  /// Debugging: records (mu, stationarity, primal, step, sigma, affine step) per iteration
  /// (allocates; leave null in production).
  void set_trace(std::vector<std::array<double, 6>>* t) noexcept { trace_ = t; }

  /// The problem data; fill stages(0..n-1) and terminal() before solve().
  Stage& stage(int k) noexcept { return stages_[static_cast<std::size_t>(k)]; }
  MXX& terminal_Q() noexcept { return QN_; }
  VX& terminal_q() noexcept { return qN_; }

  QpResult solve(int n, const VX& x0, int max_iterations, double tol) noexcept {
    QpResult res;
    if (n < 1 || n > max_n_) return res;
    n_ = n;
    start_point(x0);
    const double m_total = static_cast<double>(n * NC);
    best_ = QpResult{};
    gscale_ = gradient_scale();
    for (int it = 0; it < max_iterations; ++it) {
      double mu = 0.0, prim = 0.0;
      residuals(mu, prim);
      mu /= m_total;
      const double stat = stationarity();
      res.iterations = it;
      res.mu = mu;
      res.stationarity = stat;
      res.primal = prim;
      res.kkt_residual = std::max({stat, prim, mu});
      if (!std::isfinite(res.kkt_residual)) {
        res.status = QpStatus::numerical_error;
        return res;
      }
      if (res.kkt_residual < tol) {
        res.status = QpStatus::solved;
        return res;
      }
      // Near the solution Sigma = lambda / s spans ~1e14 and the Newton steps can lose
      // accuracy: keep the best iterate and return it when the residual stops improving.
      if (res.kkt_residual < best_.kkt_residual) {
        best_ = res;
        save_best();
      } else if (best_.kkt_residual < 1e3 * tol && res.kkt_residual > 10.0 * best_.kkt_residual) {
        restore_best();
        best_.status = best_.kkt_residual < 10.0 * tol ? QpStatus::solved : QpStatus::max_iterations;
        best_.iterations = it;
        return best_;
      }
      if (!factor()) {
        res.status = QpStatus::not_convex;
        return res;
      }
      predictor_corrector_step(mu, m_total, stat, prim);
      res.iterations = it + 1;
    }
    return final_result(res, m_total, tol);
  }

  const VX& x(int k) const noexcept { return x_[static_cast<std::size_t>(k)]; }
  const VU& u(int k) const noexcept { return u_[static_cast<std::size_t>(k)]; }
  const VC& multipliers(int k) const noexcept { return lam_[static_cast<std::size_t>(k)]; }

 private:
  // Initial point: u = 0 and the rollout, so every iterate satisfies the dynamics.
  void start_point(const VX& x0) noexcept {
    x_[0] = x0;
    for (int k = 0; k < n_; ++k) {
      u_[k].setZero();
      x_[k + 1] = stages_[k].A * x_[k] + stages_[k].c;
    }
    for (int k = 0; k < n_; ++k) {
      const VC slack = stages_[k].h - stages_[k].Gx * x_[k] - stages_[k].Gu * u_[k];
      // Equal complementarity s .* lambda = 1 on every row: rows far from active (large
      // s) start with small multipliers instead of dominating mu.
      s_[k] = slack.cwiseMax(1.0);
      lam_[k] = s_[k].cwiseInverse();
    }
  }

  // Stationarity is measured relative to the size of the gradient (weights are O(100)).
  double gradient_scale() const noexcept {
    double g = std::max(1.0, qN_.cwiseAbs().maxCoeff());
    for (int k = 0; k < n_; ++k)
      g = std::max({g, stages_[k].q.cwiseAbs().maxCoeff(), stages_[k].r.cwiseAbs().maxCoeff()});
    return g;
  }

  // Primal residuals rp = Gx x + Gu u + s - h (stored for the directions), their largest
  // magnitude `prim` and the complementarity sum s' lambda `mu_sum`.
  void residuals(double& mu_sum, double& prim) noexcept {
    for (int k = 0; k < n_; ++k) {
      rp_[k] = stages_[k].Gx * x_[k] + stages_[k].Gu * u_[k] + s_[k] - stages_[k].h;
      prim = std::max(prim, rp_[k].cwiseAbs().maxCoeff());
      mu_sum += s_[k].dot(lam_[k]);
    }
  }

  // One Mehrotra iteration on the factorised system: the affine (predictor) direction
  // gives the centring sigma = (mu_aff / mu)^3, the corrector adds its second-order term,
  // and the step stays 0.5 % inside the positive orthant.
  void predictor_corrector_step(double mu, double m_total, double stat, double prim) noexcept {
    for (int k = 0; k < n_; ++k) corr_[k].setZero();
    solve_direction(0.0);
    double a_aff = max_step(1.0);
    double mu_aff = 0.0;
    for (int k = 0; k < n_; ++k)
      mu_aff += (s_[k] + a_aff * ds_[k]).dot(lam_[k] + a_aff * dl_[k]);
    mu_aff /= m_total;
    const double sigma = std::pow(std::clamp(mu_aff / std::max(mu, 1e-300), 0.0, 1.0), 3);
    for (int k = 0; k < n_; ++k) corr_[k] = ds_[k].cwiseProduct(dl_[k]);
    solve_direction(sigma * mu);
    const double a = std::min(1.0, 0.995 * max_step(1.0 / 0.995));
    if (trace_) trace_->push_back({mu, stat, prim, a, sigma, a_aff});
    for (int k = 0; k < n_; ++k) {
      x_[k + 1] += a * (xn_[k + 1] - x_[k + 1]);
      u_[k] += a * (un_[k] - u_[k]);
      s_[k] += a * ds_[k];
      lam_[k] += a * dl_[k];
      s_[k] = s_[k].cwiseMax(1e-14);
      lam_[k] = lam_[k].cwiseMax(1e-14);
    }
  }

  // Out of iterations: the residual after the last step, or the best iterate when that
  // was better (with the iteration count of the whole solve).
  QpResult final_result(QpResult res, double m_total, double tol) noexcept {
    double mu = 0.0, prim = 0.0;
    residuals(mu, prim);
    res.mu = mu / m_total;
    res.kkt_residual = std::max({stationarity(), prim, res.mu});
    if (!(res.kkt_residual <= best_.kkt_residual)) {
      restore_best();
      const int its = res.iterations;
      res = best_;
      res.iterations = its;
    }
    res.status = res.kkt_residual < tol ? QpStatus::solved : QpStatus::max_iterations;
    if (!std::isfinite(res.kkt_residual)) res.status = QpStatus::numerical_error;
    return res;
  }

  void save_best() noexcept {
    for (int k = 0; k < n_; ++k) {
      bx_[k + 1] = x_[k + 1];
      bu_[k] = u_[k];
      bs_[k] = s_[k];
      bl_[k] = lam_[k];
    }
  }
  void restore_best() noexcept {
    for (int k = 0; k < n_; ++k) {
      x_[k + 1] = bx_[k + 1];
      u_[k] = bu_[k];
      s_[k] = bs_[k];
      lam_[k] = bl_[k];
    }
  }

  // Gradient of the Lagrangian w.r.t. u with the costates that make the x-part exact.
  double stationarity() noexcept {
    VX nu = QN_ * x_[n_] + qN_;
    double worst = 0.0;
    for (int k = n_ - 1; k >= 0; --k) {
      const Stage& st = stages_[k];
      const VU gu = st.R * u_[k] + st.S * x_[k] + st.r + st.Gu.transpose() * lam_[k] + st.B.transpose() * nu;
      worst = std::max(worst, gu.cwiseAbs().maxCoeff());
      nu = st.Q * x_[k] + st.S.transpose() * u_[k] + st.q + st.Gx.transpose() * lam_[k] + st.A.transpose() * nu;
    }
    return worst / gscale_;
  }

  // Backward Riccati factorisation of the barrier-augmented Hessians.
  bool factor() noexcept {
    P_[n_] = QN_;
    for (int k = n_ - 1; k >= 0; --k) {
      const Stage& st = stages_[k];
      const VC sig = lam_[k].cwiseQuotient(s_[k]);
      const Eigen::Matrix<double, NC, NX> SGx = sig.asDiagonal() * st.Gx;
      Qt_[k] = st.Q + st.Gx.transpose() * SGx;
      St_[k] = st.S + st.Gu.transpose() * SGx;
      Rt_[k] = st.R + st.Gu.transpose() * sig.asDiagonal() * st.Gu;
      const Eigen::Matrix<double, NX, NX> PA = P_[k + 1] * st.A;
      const Eigen::Matrix<double, NX, NU> PB = P_[k + 1] * st.B;
      const MUU Huu = Rt_[k] + st.B.transpose() * PB;
      Hux_[k] = St_[k] + st.B.transpose() * PA;
      llt_[k].compute(Huu);
      if (llt_[k].info() != Eigen::Success) return false;
      K_[k] = -llt_[k].solve(Hux_[k]);
      const MXX P = Qt_[k] + st.A.transpose() * PA + Hux_[k].transpose() * K_[k];
      P_[k] = 0.5 * (P + P.transpose());
    }
    return true;
  }

  // Solves for the new primal point with target complementarity sigma_mu and the
  // corrector term corr_ = ds_aff .* dl_aff (zero in the predictor), then the (s, lambda)
  // directions. Gradient: g + G' [Sigma (s - h) - (corr - sigma_mu) ./ s].
  void solve_direction(double sigma_mu) noexcept {
    p_[n_] = qN_;
    for (int k = n_ - 1; k >= 0; --k) {
      const Stage& st = stages_[k];
      const VC sig = lam_[k].cwiseQuotient(s_[k]);
      const VC w = sig.cwiseProduct(s_[k] - st.h) - (corr_[k].array() - sigma_mu).matrix().cwiseQuotient(s_[k]);
      const VX qt = st.q + st.Gx.transpose() * w;
      const VU rt = st.r + st.Gu.transpose() * w;
      const VX v = P_[k + 1] * st.c + p_[k + 1];
      const VU hu = rt + st.B.transpose() * v;
      kff_tmp_ = -llt_[k].solve(hu);
      p_[k] = qt + st.A.transpose() * v + Hux_[k].transpose() * kff_tmp_;
      un_[k] = kff_tmp_;  // feed-forward, feedback added in the forward pass
    }
    xn_[0] = x_[0];
    for (int k = 0; k < n_; ++k) {
      const Stage& st = stages_[k];
      un_[k] = K_[k] * xn_[k] + un_[k];
      xn_[k + 1] = st.A * xn_[k] + st.B * un_[k] + st.c;
      // ds = -rp - G dz;  dl = -(rc + lambda .* ds) ./ s,  rc = s.*lambda + corr - sigma_mu.
      const VC Gdz = st.Gx * (xn_[k] - x_[k]) + st.Gu * (un_[k] - u_[k]);
      ds_[k] = -rp_[k] - Gdz;
      const VC rc = s_[k].cwiseProduct(lam_[k]) + corr_[k] - VC::Constant(sigma_mu);
      dl_[k] = -(rc + lam_[k].cwiseProduct(ds_[k])).cwiseQuotient(s_[k]);
    }
  }

  double max_step(double cap) const noexcept {
    double a = cap;
    for (int k = 0; k < n_; ++k)
      for (int i = 0; i < NC; ++i) {
        if (ds_[k][i] < 0.0) a = std::min(a, -s_[k][i] / ds_[k][i]);
        if (dl_[k][i] < 0.0) a = std::min(a, -lam_[k][i] / dl_[k][i]);
      }
    return a;
  }

  int n_ = 0, max_n_ = 0;
  std::vector<Stage> stages_;
  MXX QN_ = MXX::Identity();
  VX qN_ = VX::Zero();
  std::vector<VX> x_, xn_, p_, bx_;
  std::vector<VU> u_, un_, bu_;
  std::vector<VC> s_, lam_, ds_, dl_, rp_, corr_, bs_, bl_;
  QpResult best_{};
  std::vector<MXX> P_, Qt_;
  std::vector<MUX> K_, Hux_, St_;
  std::vector<MUU> Rt_;
  std::vector<Eigen::LLT<MUU>> llt_;
  VU kff_tmp_ = VU::Zero();
  double gscale_ = 1.0;
  std::vector<std::array<double, 6>>* trace_ = nullptr;
};

}  // namespace fsd::control
