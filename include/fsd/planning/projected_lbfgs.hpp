// SPDX-License-Identifier: MIT
#pragma once
// Minimises a smooth (or piecewise smooth) function over a box, lo <= x <= hi: projected
// L-BFGS. Each iteration fixes the variables at a bound whose gradient points outwards,
// takes the L-BFGS direction (two-loop recursion on the recent curvature pairs) in the
// others, and backtracks along the projected path until the Armijo condition holds. It
// stops when the projected gradient is small, when a line search fails twice in a row
// (a kink of a piecewise smooth function: the memory is cleared once first), when the
// function stops falling, or at the iteration cap.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace fsd::planning {

struct ProjectedLbfgsOptions {
  int max_iterations = 500;         ///< L-BFGS iterations
  int memory = 10;                  ///< curvature pairs kept
  double gradient_tolerance = 1e-8; ///< stop when |projected gradient|_inf is below this
  double relative_tolerance = 1e-5;  ///< stop when f falls by less than this fraction over `stall_iterations`
  int stall_iterations = 20;        ///< window of the relative test
  double armijo = 1e-4;             ///< sufficient decrease constant
  int max_backtracks = 30;          ///< step halvings per line search
  double max_step = 0.25;           ///< the first trial step moves no variable further than this
  bool valid(std::string* why = nullptr) const {
    if (max_iterations < 1 || memory < 1 || !(gradient_tolerance > 0.0) || !(relative_tolerance >= 0.0) ||
        stall_iterations < 1 || !(armijo > 0.0 && armijo < 0.5) || max_backtracks < 1 || !(max_step > 0.0)) {
      if (why) *why = "projected L-BFGS: iterations, memory, stall window and backtracks >= 1, tolerances and max_step > 0, armijo in (0, 0.5)";
      return false;
    }
    return true;
  }
};

struct ProjectedLbfgsResult {
  double f = 0.0;
  int iterations = 0;
  int evaluations = 0;
  bool converged = false;  ///< the projected gradient or the relative decrease met its tolerance
};

/// The identity metric: plain L-BFGS.
struct IdentityPreconditioner {
  void apply(const std::vector<bool>& /*free*/, Eigen::VectorXd& /*r*/) {}
};

namespace detail {

/// Backtracking along the projected path x(t) = P(x + t d) from the step that moves no
/// variable further than max_step, until f(x(t)) <= f(x) + armijo g'(x(t) - x).
template <typename F>
bool projected_line_search(F& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const Eigen::VectorXd& x,
                           double fx, const Eigen::VectorXd& g, const Eigen::VectorXd& d, const ProjectedLbfgsOptions& o,
                           Eigen::VectorXd& x_new, double& f_new, Eigen::VectorXd& g_new, int& evaluations) {
  double step = std::min(1.0, o.max_step / std::max(d.cwiseAbs().maxCoeff(), 1e-300));
  for (int b = 0; b < o.max_backtracks; ++b, step *= 0.5) {
    x_new = (x + step * d).cwiseMax(lo).cwiseMin(hi);
    f_new = f(x_new, g_new);
    ++evaluations;
    if (f_new <= fx + o.armijo * g.dot(x_new - x)) return true;
  }
  return false;
}

/// The L-BFGS memory and the two-loop recursion on the free variables.
class LbfgsMemory {
 public:
  explicit LbfgsMemory(int size) : size_(size) {}
  void clear() noexcept { pairs_.clear(); }
  bool empty() const noexcept { return pairs_.empty(); }
  /// Keeps (s, y) when the curvature s'y is positive.
  void add(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
    if (!(s.dot(y) > 1e-12 * s.norm() * y.norm())) return;
    pairs_.emplace_back(s, y);
    if (static_cast<int>(pairs_.size()) > size_) pairs_.pop_front();
  }
  /// d = -H g on the free variables, H0 = gamma M^-1 (`metric(r)` applies M^-1 on the
  /// free variables, `metric.mask(r)` zeroes the fixed ones), gamma = s'y / y'M^-1 y of the
  /// newest pair; without memory d = -M^-1 g.
  template <typename Metric>
  void direction(const Eigen::VectorXd& g, const Metric& metric, Eigen::VectorXd& d) const {
    d = -g;
    metric.mask(d);
    std::vector<double> alpha(pairs_.size());
    for (std::size_t k = pairs_.size(); k-- > 0;) {
      alpha[k] = pairs_[k].first.dot(d) / pairs_[k].second.dot(pairs_[k].first);
      d -= alpha[k] * pairs_[k].second;
    }
    metric(d);
    if (pairs_.empty()) return;
    Eigen::VectorXd my = pairs_.back().second;
    metric(my);
    d *= pairs_.back().first.dot(pairs_.back().second) / std::max(pairs_.back().second.dot(my), 1e-300);
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const double beta = pairs_[k].second.dot(d) / pairs_[k].second.dot(pairs_[k].first);
      d += (alpha[k] - beta) * pairs_[k].first;
    }
    metric.mask(d);
  }

 private:
  int size_;
  std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs_;
};

}  // namespace detail

/// `f(x, grad)` returns the value and writes the gradient. x starts inside the box (it is
/// clamped) and holds the minimiser on return. `precondition.apply(free, r)` replaces r by
/// M^-1 r restricted to the free variables (M an SPD approximation of the Hessian; the
/// fixed entries of r are zero and stay zero): the initial inverse Hessian of the
/// two-loop recursion, which on an ill-conditioned problem saves most of the iterations.
template <typename F, typename Preconditioner = IdentityPreconditioner>
ProjectedLbfgsResult minimise_in_box(F&& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXd& x,
                                     const ProjectedLbfgsOptions& o = {}, Preconditioner&& precondition = {}) {
  ProjectedLbfgsResult res;
  x = x.cwiseMax(lo).cwiseMin(hi);
  const Eigen::Index n = x.size();
  Eigen::VectorXd g(n), g_new(n), x_new(n), d(n);
  double fx = f(x, g);
  ++res.evaluations;
  detail::LbfgsMemory mem(o.memory);
  std::deque<double> history{fx};
  std::vector<bool> free(static_cast<std::size_t>(n), true);
  bool plain = false;  // steepest descent without the metric (after failed line searches)
  struct Metric {
    Preconditioner& pre;
    const std::vector<bool>& free;
    const bool& plain;
    void mask(Eigen::VectorXd& r) const {
      for (Eigen::Index i = 0; i < r.size(); ++i)
        if (!free[static_cast<std::size_t>(i)]) r[i] = 0.0;
    }
    void operator()(Eigen::VectorXd& r) const {  // r <- M^-1 r on the free variables
      mask(r);
      if (!plain) pre.apply(free, r);
      mask(r);
    }
  } metric{precondition, free, plain};
  int failures = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    res.iterations = it + 1;
    // Free: not at a bound with the gradient pointing out of the box.
    double pg = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const bool fi = !((x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0));
      free[static_cast<std::size_t>(i)] = fi;
      if (fi) pg = std::max(pg, std::abs(g[i]));
    }
    if (pg < o.gradient_tolerance) {
      res.converged = true;
      break;
    }
    mem.direction(g, metric, d);
    if (g.dot(d) >= 0.0) {  // not a descent direction: the preconditioned gradient
      mem.clear();
      mem.direction(g, metric, d);
    }
    double f_new = fx;
    if (!detail::projected_line_search(f, lo, hi, x, fx, g, d, o, x_new, f_new, g_new, res.evaluations)) {
      // A kink of a piecewise smooth function: drop the memory, then the metric (plain
      // projected gradient), before giving up.
      if (++failures >= 3) break;
      mem.clear();
      plain = failures >= 2;
      continue;
    }
    plain = false;
    failures = 0;
    mem.add(x_new - x, g_new - g);
    x = x_new;
    g = g_new;
    fx = f_new;
    history.push_back(fx);
    if (static_cast<int>(history.size()) > o.stall_iterations) {
      const double old = history.front();
      history.pop_front();
      if (old - fx <= o.relative_tolerance * std::abs(old)) {
        res.converged = true;
        break;
      }
    }
  }
  res.f = fx;
  return res;
}

}  // namespace fsd::planning
