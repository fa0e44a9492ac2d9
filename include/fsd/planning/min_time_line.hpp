// SPDX-License-Identifier: MIT
#pragma once
// Minimum-time racing line: the offsets inside the lane that minimise the QSS lap time
// itself, not a proxy of it. The lap time T(n) of a line is the QSS profile of
// fsd/models/qss_speed.hpp on its points (Menger curvature of every three consecutive
// points, the true segment lengths); its gradient dT/dn comes from one reverse sweep
// through the QSS passes (every update v_to = min(v_to, sqrt(v_from^2 + 2 a ds)) is
// recorded and replayed backwards), so one evaluation of T and dT/dn costs a few QSS
// passes whatever the number of offsets. The box-constrained minimisation is projected
// L-BFGS, started from the minimum-curvature line (or the centerline when that is faster).
// The result is judged by the dense-spline evaluation of line_lap_time.hpp, never by the
// optimiser's own discrete T; the optimiser's line is kept only if that figure beats the
// start's.
//
// Curvature rate. Left to the lap time alone, the line rides the lane's edge wherever
// that is faster, and the edge follows the cone line, which wiggles by centimetres from
// cone to cone; the line picks the wiggles up, and its curvature between the samples (which
// the discrete T does not see and the dense spline does) rises. The optimised objective
// therefore adds w * integral (dkappa/ds)^2 ds, the analogue of the steering-rate
// regularisation of TUM's minimum-time problem: the car cannot change its curvature from
// one metre to the next without steering, which a quasi-steady model does not charge for.
//
// The minimisation is ill-conditioned (the curvature is a second difference of the
// offsets, so a wiggle of two samples' wavelength changes it 1/ds^2 times more than it
// moves the line); the L-BFGS metric is J'J + lambda I, J the curvature Jacobian of the
// start line, which whitens that stiffness.
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fsd/models/qss_speed.hpp"
#include "fsd/planning/min_curvature_line.hpp"
#include "fsd/planning/projected_lbfgs.hpp"
#include "fsd/planning/race_line.hpp"

namespace fsd::planning {

struct MinTimeOptions {
  ProjectedLbfgsOptions solver{.max_iterations = 1000};  ///< the box-constrained minimisation of the lap time
  MinCurvatureOptions start{};         ///< the minimum-curvature line it starts from
  LineEvaluationOptions evaluation{};  ///< the dense lap-time evaluation (and the top speed of the optimised QSS)
  /// w of the term w * integral (dkappa/ds)^2 ds [s m^3] added to the lap time while
  /// optimising (the judged time is without it), see the header comment.
  double curvature_rate_weight_sm3 = 10.0;
  double metric_regularisation = 1e-4;  ///< lambda of the metric J'J + lambda max(diag J'J) I
  bool valid(std::string* why = nullptr) const {
    if (!(std::isfinite(metric_regularisation) && metric_regularisation > 0.0) ||
        !(std::isfinite(curvature_rate_weight_sm3) && curvature_rate_weight_sm3 >= 0.0)) {
      if (why) *why = "min time: metric_regularisation must be > 0 and curvature_rate_weight_sm3 >= 0";
      return false;
    }
    return solver.valid(why) && start.valid(why) && evaluation.valid(why);
  }
};

/// The discrete QSS lap time of the line with offsets n in a lane, plus w * sum over
/// neighbouring samples of (kappa_i+1 - kappa_i)^2 / h (h the lane's mean spacing, so
/// the sum approximates w * integral (dkappa/ds)^2 ds), and its gradient.
class DiscreteLapTime {
 public:
  DiscreteLapTime(const RaceLane& lane, const VehicleParams& car, double max_speed_mps,
                  double curvature_rate_weight_sm3 = 0.0)
      : lane_(lane), car_(car), grip_{car_}, vmax_(max_speed_mps) {
    double length = 0.0;
    const std::size_t n = lane.size(), segs = lane.closed ? n : n - 1;
    for (std::size_t i = 0; i < segs; ++i) length += (lane.reference[(i + 1) % n] - lane.reference[i]).norm();
    rate_weight_ = segs > 0 && length > 0.0 ? curvature_rate_weight_sm3 * static_cast<double>(segs) / length : 0.0;
  }
  DiscreteLapTime(const DiscreteLapTime&) = delete;  // grip_ refers to car_
  DiscreteLapTime& operator=(const DiscreteLapTime&) = delete;

  /// T(n) [s]; writes dT/dn into `grad` when it is not null.
  double operator()(const std::vector<double>& n, std::vector<double>* grad) {
    const bool want = grad != nullptr;
    g_.compute(lane_, n, want);
    const std::size_t m = lane_.size();
    v_.resize(m);
    for (std::size_t i = 0; i < m; ++i) v_[i] = grip_.corner_limit(g_.kappa[i], vmax_);
    limit_ = v_;
    tape_.clear();
    if (want) qss_passes(g_.kappa, g_.ds, grip_, lane_.closed, false, 0.0, v_, [this](const QssUpdate& u) { tape_.push_back(u); });
    else qss_passes(g_.kappa, g_.ds, grip_, lane_.closed, false, 0.0, v_);
    double t = qss_profile_time(v_, g_.ds, lane_.closed);
    const std::size_t segs = lane_.closed ? m : m - 1;
    for (std::size_t i = 0; i < segs; ++i) {
      const double dk = g_.kappa[(i + 1) % m] - g_.kappa[i];
      t += rate_weight_ * dk * dk;
    }
    if (want) gradient(*grad);
    return t;
  }

 private:
  struct Partials {
    double a = 0.0, dv = 0.0, dk = 0.0;
  };
  /// Remaining longitudinal acceleration after cornering and its partials.
  Partials remaining(double v, double k) const noexcept {
    const double G = grip_.grip(v), ay = v * v * std::abs(k);
    if (ay >= G) return {};
    const double r = std::sqrt(G * G - ay * ay);
    if (!(r > 1e-9)) return {r, 0.0, 0.0};
    const double dG = 2.0 * grip_.mu() * grip_.downforce_per_v2() * v;
    return {r, (G * dG - ay * 2.0 * v * std::abs(k)) / r, -ay * v * v * (k >= 0.0 ? 1.0 : -1.0) / r};
  }
  double drag_dv(double v) const noexcept { return car_.air_density_kgpm3 * car_.drag_area_m2 * v / car_.mass_kg; }
  /// The pass acceleration a(v, k) = max(0, drive) or max(0, brake) and its partials.
  Partials pass_acceleration(double v, double k, bool braking) const noexcept {
    const Partials r = remaining(v, k);
    if (braking) {
      const double hw = grip_.brake_hardware();
      const double b = std::min(hw, r.a) + grip_.drag(v);
      if (!(b > 0.0)) return {};
      return hw <= r.a ? Partials{b, drag_dv(v), 0.0} : Partials{b, r.dv + drag_dv(v), r.dk};
    }
    const double motor = grip_.motor(v);
    const double a = std::min(motor, r.a) - grip_.drag(v);
    if (!(a > 0.0)) return {};
    if (motor <= r.a) {
      const bool power_limited = car_.max_power_W / std::max(v, 1.0) < car_.max_drive_force_N && v > 1.0;
      const double dmotor = power_limited ? -car_.max_power_W / (v * v * car_.mass_kg) : 0.0;
      return {a, dmotor - drag_dv(v), 0.0};
    }
    return {a, r.dv - drag_dv(v), r.dk};
  }

  void gradient(std::vector<double>& grad) {
    const std::size_t m = lane_.size();
    const bool closed = lane_.closed;
    vb_.assign(m, 0.0), kb_.assign(m, 0.0), dsb_.assign(m, 0.0);
    const std::size_t segs = closed ? m : m - 1;
    for (std::size_t i = 0; i < segs; ++i) {  // T = sum 2 ds_i / (v_i + v_i+1)
      const std::size_t ip = (i + 1) % m;
      const double den = v_[i] + v_[ip];
      if (den > 1e-3) {
        const double ti = 2.0 * g_.ds[i] / den;
        vb_[i] -= ti / den;
        vb_[ip] -= ti / den;
        dsb_[i] += 2.0 / den;
      } else {
        dsb_[i] += 2.0 / 1e-3;
      }
    }
    for (std::size_t i = 0; i < segs; ++i) {  // the curvature-rate term
      const std::size_t ip = (i + 1) % m;
      const double dk = g_.kappa[ip] - g_.kappa[i];
      kb_[ip] += 2.0 * rate_weight_ * dk;
      kb_[i] -= 2.0 * rate_weight_ * dk;
    }
    for (std::size_t k = tape_.size(); k-- > 0;) {
      const QssUpdate& u = tape_[k];
      if (!u.limited) continue;
      const double gbar = vb_[u.to];
      vb_[u.to] = 0.0;
      const Partials a = pass_acceleration(u.v_from, g_.kappa[u.from], u.braking);
      const double ds = g_.ds[u.segment];
      const double reach = std::sqrt(u.v_from * u.v_from + 2.0 * a.a * ds);
      if (!(reach > 1e-9)) continue;
      vb_[u.from] += gbar * (u.v_from + ds * a.dv) / reach;
      kb_[u.from] += gbar * ds * a.dk / reach;
      dsb_[u.segment] += gbar * a.a / reach;
    }
    const double mu_g = grip_.mu() * car_.gravity_mps2;
    for (std::size_t i = 0; i < m; ++i)  // the corner limit L: L^2 (|k| - mu c) = mu g
      if (limit_[i] < vmax_) {
        const double L = limit_[i];
        kb_[i] += vb_[i] * -(g_.kappa[i] >= 0.0 ? 1.0 : -1.0) * L * L * L / (2.0 * mu_g);
      }
    grad.assign(m, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t im = (i + m - 1) % m, ip = (i + 1) % m;
      const Eigen::Vector3d& d = g_.dk[i];
      if (kb_[i] != 0.0 && !d.isZero()) {
        grad[im] += kb_[i] * d[0];
        grad[i] += kb_[i] * d[1];
        grad[ip] += kb_[i] * d[2];
      }
      if (i < segs) {
        grad[i] += dsb_[i] * g_.dds[i][0];
        grad[ip] += dsb_[i] * g_.dds[i][1];
      }
    }
  }

  const RaceLane& lane_;
  VehicleParams car_;
  QssGripModel grip_;
  double vmax_;
  double rate_weight_ = 0.0;  // w / h
  DiscreteLineGeometry g_;
  std::vector<double> v_, limit_, vb_, kb_, dsb_;
  std::vector<QssUpdate> tape_;
};

namespace detail {

/// The metric of the lap-time minimisation: M = J'J + lambda I, J the curvature Jacobian
/// of the start line. The lap time reacts to the offsets mostly through the curvature,
/// and J'J (a fourth difference) is what makes the problem stiff: an offset wiggle of
/// wavelength 2 ds changes the curvature 1/ds^2 times more than it moves the line.
class CurvatureMetric {
 public:
  CurvatureMetric(const RaceLane& lane, const std::vector<double>& offset, double lambda) {
    DiscreteLineGeometry g;
    g.compute(lane, offset, true);
    const auto n = static_cast<Eigen::Index>(lane.size());
    const Eigen::SparseMatrix<double> J = curvature_jacobian(g);
    Eigen::SparseMatrix<double> I(n, n);
    I.setIdentity();
    M_ = Eigen::SparseMatrix<double>(J.transpose() * J);
    const double scale = std::max(M_.diagonal().maxCoeff(), 1e-12);
    M_ += lambda * scale * I;
  }
  void apply(const std::vector<bool>& free, Eigen::VectorXd& r) {
    if (!factored_ || free != free_) {
      std::vector<Eigen::Triplet<double>> t;
      for (Eigen::Index j = 0; j < M_.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(M_, j); it; ++it) {
          const bool fr = free[static_cast<std::size_t>(it.row())], fc = free[static_cast<std::size_t>(it.col())];
          if (fr && fc) t.emplace_back(it.row(), it.col(), it.value());
          else if (it.row() == it.col()) t.emplace_back(it.row(), it.col(), 1.0);
        }
      Eigen::SparseMatrix<double> masked(M_.rows(), M_.cols());
      masked.setFromTriplets(t.begin(), t.end());
      ldlt_.compute(masked);
      free_ = free;
      factored_ = true;
    }
    r = ldlt_.solve(r);
  }

 private:
  Eigen::SparseMatrix<double> M_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  std::vector<bool> free_;
  bool factored_ = false;
};

}  // namespace detail

/// The minimum-time line in `lane` for `car`, never slower (dense evaluation) than the
/// minimum-curvature line `start` of the same lane (computed here when null) or the
/// lane's reference line.
inline Expected<RaceLine> min_time_line(const RaceLane& lane, const VehicleParams& car, const MinTimeOptions& o = {},
                                        const RaceLine* start = nullptr) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  if (const Status s = check_lane(lane); !s.ok()) return s;
  RaceLine computed;
  if (!start) {
    auto mc = min_curvature_line(lane, car, o.start);
    if (!mc) return mc.error();
    computed = std::move(*mc);
    start = &computed;
  }
  if (start->offset_m.size() != lane.size())
    return Status(StatusCode::invalid_argument, "min time: the start line does not belong to the lane");
  const std::size_t n = lane.size();
  DiscreteLapTime lap(lane, car, o.evaluation.max_speed_mps, o.curvature_rate_weight_sm3);
  std::vector<double> buffer(n), grad;
  // The centerline is a candidate start too (a minimum-curvature line can be slower).
  RaceLine centre;
  centre.offset_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) centre.offset_m[i] = std::clamp(0.0, -lane.right_m[i], lane.left_m[i]);
  centre.points = line_points(lane, centre.offset_m);
  auto centre_profile = evaluate_line(centre.points, lane.closed, car, o.evaluation);
  if (!centre_profile) return centre_profile.error();
  centre.profile = std::move(*centre_profile);
  if (centre.profile.lap_s < start->profile.lap_s) start = &centre;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(start->offset_m.data(), static_cast<Eigen::Index>(n));
  Eigen::VectorXd lo(static_cast<Eigen::Index>(n)), hi(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) lo[static_cast<Eigen::Index>(i)] = -lane.right_m[i], hi[static_cast<Eigen::Index>(i)] = lane.left_m[i];
  auto f = [&](const Eigen::VectorXd& z, Eigen::VectorXd& gz) {
    buffer.assign(z.data(), z.data() + z.size());
    const double t = lap(buffer, &grad);
    gz = Eigen::Map<const Eigen::VectorXd>(grad.data(), z.size());
    return t;
  };
  std::vector<double> x0(x.data(), x.data() + x.size());
  const ProjectedLbfgsResult r = minimise_in_box(f, lo, hi, x, o.solver, detail::CurvatureMetric(lane, x0, o.metric_regularisation));
  RaceLine out;
  out.offset_m.assign(x.data(), x.data() + x.size());
  out.points = line_points(lane, out.offset_m);
  out.iterations = r.iterations;
  out.evaluations = r.evaluations;
  out.converged = r.converged;
  auto profile = evaluate_line(out.points, lane.closed, car, o.evaluation);
  if (!profile) return profile.error();
  out.profile = std::move(*profile);
  if (!(out.profile.lap_s < start->profile.lap_s)) {  // judged on the dense spline: keep the start
    RaceLine kept = *start;
    kept.iterations = out.iterations;
    kept.converged = out.converged;
    kept.evaluations = out.evaluations;
    return kept;
  }
  return out;
}

}  // namespace fsd::planning
