// SPDX-License-Identifier: MIT
// NLopt reference backend (see nlopt_solver.hpp).
#include "fsd/control/nlopt_solver.hpp"

#include <ceres/jet.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <vector>

namespace fsd::control {

namespace {
constexpr int kNz = kNx + kNu;
using Jz = ceres::Jet<double, kNz>;
}  // namespace

struct NloptMpcSolver::Impl {
  Ocp ocp;
  NloptOptions nopt;
  Trajectory traj;
  bool initialised = false, skip_shift = false;
  double last_steer = 0.0, last_force = 0.0;
  int evaluations = 0;
  // Cache of the last evaluation (NLopt asks for objective and constraints separately).
  std::vector<double> cached_u;
  double cost = 0.0;
  std::vector<double> grad;           // n
  std::vector<double> cons, cons_jac;  // m, m x n row-major
  std::vector<int> rows_of_stage;      // first constraint row of stage k

  int n() const { return kNu * ocp.options().horizon; }
  int m() const { return (kNc - 11) + (kNc - 7) * (ocp.options().horizon - 1); }

  void evaluate(const double* U) {
    const int H = ocp.options().horizon, N = n();
    if (!cached_u.empty() && std::equal(U, U + N, cached_u.begin())) return;
    cached_u.assign(U, U + N);
    ++evaluations;
    Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(kNx, N);  // dx_k / dU
    std::fill(grad.begin(), grad.end(), 0.0);
    std::fill(cons_jac.begin(), cons_jac.end(), 0.0);
    cost = 0.0;
    for (int k = 0; k < H; ++k) traj.u[k] = Eigen::Map<const OcpU<double>>(U + kNu * k);
    int row = 0;
    for (int k = 0; k <= H; ++k) {
      const OcpX<double>& x = traj.x[k];
      if (k == H) {
        OcpX<Jz> xj;
        for (int i = 0; i < kNx; ++i) xj[i] = Jz(x[i], i);
        const Jz c = ocp.terminal_cost<Jz>(xj);
        cost += c.a;
        const Eigen::Matrix<double, 1, kNx> gx = c.v.head<kNx>().transpose();
        Eigen::Map<Eigen::RowVectorXd>(grad.data(), N) += gx * Phi;
        break;
      }
      OcpX<Jz> xj;
      OcpU<Jz> uj;
      for (int i = 0; i < kNx; ++i) xj[i] = Jz(x[i], i);
      for (int i = 0; i < kNu; ++i) uj[i] = Jz(traj.u[k][i], kNx + i);
      const Jz c = ocp.stage_cost<Jz>(xj, uj);
      cost += c.a;
      Eigen::Map<Eigen::RowVectorXd> g(grad.data(), N);
      g += c.v.head<kNx>().transpose() * Phi;
      g.segment<kNu>(kNu * k) += c.v.tail<kNu>().transpose();
      const OcpC<Jz> cc = ocp.constraints<Jz>(xj, uj, k);
      // Rows 0-6 are bounds on u (NLopt box bounds); 7-10 exist from stage 1.
      for (int i = (k == 0 ? 11 : 7); i < kNc; ++i, ++row) {
        cons[row] = cc[i].a;
        Eigen::Map<Eigen::RowVectorXd> jr(cons_jac.data() + static_cast<std::ptrdiff_t>(row) * N, N);
        jr = cc[i].v.head<kNx>().transpose() * Phi;
        jr.segment<kNu>(kNu * k) += cc[i].v.tail<kNu>().transpose();
      }
      const OcpX<Jz> xn = ocp.step<Jz>(xj, uj);
      Eigen::Matrix<double, kNx, kNx> A;
      Eigen::Matrix<double, kNx, kNu> B;
      for (int i = 0; i < kNx; ++i) {
        traj.x[k + 1][i] = xn[i].a;
        A.row(i) = xn[i].v.head<kNx>().transpose();
        B.row(i) = xn[i].v.tail<kNu>().transpose();
      }
      Phi = A * Phi;
      Phi.middleCols<kNu>(kNu * k) += B;
    }
  }

  static double objective(unsigned n, const double* x, double* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->evaluate(x);
    if (g) std::copy(self->grad.begin(), self->grad.begin() + n, g);
    return self->cost;
  }
  static void constraint(unsigned m, double* result, unsigned n, const double* x, double* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->evaluate(x);
    std::copy(self->cons.begin(), self->cons.begin() + m, result);
    if (g) std::copy(self->cons_jac.begin(), self->cons_jac.begin() + static_cast<std::ptrdiff_t>(m) * n, g);
  }
};

NloptMpcSolver::NloptMpcSolver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NloptMpcSolver::NloptMpcSolver(NloptMpcSolver&&) noexcept = default;
NloptMpcSolver& NloptMpcSolver::operator=(NloptMpcSolver&&) noexcept = default;
NloptMpcSolver::~NloptMpcSolver() = default;

Expected<NloptMpcSolver> NloptMpcSolver::create(const VehicleParams& params, const MpcOptions& options,
                                                const planning::CenterlineSpline& spline,
                                                const NloptOptions& nlopt) {
  std::string why;
  if (!params.valid(&why)) return Status(StatusCode::invalid_argument, "vehicle: " + why);
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "mpc: " + why);
  if (spline.empty()) return Status(StatusCode::invalid_argument, "centerline spline is empty");
  if (!(nlopt.max_evaluations > 0 && nlopt.max_slack > 0.0))
    return Status(StatusCode::invalid_argument, "nlopt: max_evaluations and max_slack must be > 0");
  auto impl = std::make_unique<Impl>();
  impl->ocp = Ocp(params, options, &spline);
  impl->nopt = nlopt;
  impl->traj.resize(options.horizon);
  impl->grad.assign(static_cast<std::size_t>(impl->n()), 0.0);
  impl->cons.assign(static_cast<std::size_t>(impl->m()), 0.0);
  impl->cons_jac.assign(static_cast<std::size_t>(impl->m()) * static_cast<std::size_t>(impl->n()), 0.0);
  return NloptMpcSolver(std::move(impl));
}

void NloptMpcSolver::set_guess(const Trajectory& t, const Eigen::Vector2d& origin) {
  impl_->traj = t;
  impl_->ocp.set_origin(origin);
  impl_->initialised = true;
  impl_->skip_shift = true;
}
const Trajectory& NloptMpcSolver::trajectory() const noexcept { return impl_->traj; }
const Ocp& NloptMpcSolver::ocp() const noexcept { return impl_->ocp; }

MpcSolution NloptMpcSolver::solve(const MpcMeasurement& meas) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  MpcSolution sol;
  sol.steer_cmd_rad = s.last_steer;
  sol.force_cmd_N = s.last_force;
  auto elapsed = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  if (!meas.state.allFinite() || !std::isfinite(meas.steer_rad) || !std::isfinite(meas.force_N)) {
    sol.status = MpcStatus::bad_input;
    sol.solve_time_ms = elapsed();
    return sol;
  }
  const Eigen::Vector2d pos(meas.state[kX], meas.state[kY]);
  if (s.initialised && !s.skip_shift) shift(s.ocp, s.traj);
  s.skip_shift = false;
  const double p0 = measured_progress(s.ocp.spline(), pos, s.initialised, s.traj.x[0][sP]);
  s.ocp.set_origin(pos);
  const OcpX<double> x0 = ocp_start(s.ocp, meas, p0);
  if (!s.initialised) initial_guess(s.ocp, x0, s.traj);
  s.traj.x[0] = x0;
  sol.progress_m = p0;

  const int H = s.ocp.options().horizon, n = s.n();
  const OcpBounds& b = s.ocp.bounds();
  std::vector<double> lb(static_cast<std::size_t>(n)), ub(static_cast<std::size_t>(n)), u(static_cast<std::size_t>(n));
  for (int k = 0; k < H; ++k) {
    const double lo[kNu] = {-b.steer_rate_max, -b.force_step_kN, 0.0, 0.0};
    const double hi[kNu] = {b.steer_rate_max, b.force_step_kN, b.progress_step_max, s.nopt.max_slack};
    for (int i = 0; i < kNu; ++i) {
      const auto j = static_cast<std::size_t>(kNu * k + i);
      lb[j] = lo[i];
      ub[j] = hi[i];
      u[j] = std::clamp(s.traj.u[k][i], lo[i], hi[i]);
    }
  }
  s.cached_u.clear();
  s.evaluations = 0;
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(&Impl::objective, &s);
  opt.add_inequality_mconstraint(&Impl::constraint, &s,
                                 std::vector<double>(static_cast<std::size_t>(s.m()), s.nopt.constraint_tol));
  opt.set_ftol_rel(s.nopt.ftol_rel);
  opt.set_xtol_rel(s.nopt.xtol_rel);
  opt.set_maxeval(s.nopt.max_evaluations);
  double f = 0.0;
  nlopt::result r = nlopt::FAILURE;
  try {
    r = opt.optimize(u, f);
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;
  } catch (const std::exception&) {
    r = nlopt::FAILURE;
  }
  s.cached_u.clear();
  s.evaluate(u.data());  // leave the trajectory at the returned point
  sol.iterations = s.evaluations;
  sol.cost = trajectory_cost(s.ocp, s.traj);
  sol.constraint_violation = constraint_violation(s.ocp, s.traj);
  if (r == nlopt::FAILURE || r == nlopt::INVALID_ARGS || r == nlopt::OUT_OF_MEMORY || !std::isfinite(sol.cost)) {
    s.initialised = false;
    sol.status = MpcStatus::solver_failure;
  } else {
    s.initialised = true;
    sol.status = r == nlopt::MAXEVAL_REACHED ? MpcStatus::max_iterations : MpcStatus::solved;
    s.last_steer = sol.steer_cmd_rad = s.traj.x[1][sSteer];
    s.last_force = sol.force_cmd_N = 1000.0 * s.traj.x[1][sForce];
  }
  sol.solve_time_ms = elapsed();
  return sol;
}

}  // namespace fsd::control
