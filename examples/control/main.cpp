// SPDX-License-Identifier: MIT
// Drives the MPC in closed loop: an oval centerline (two 50 m straights, 12 m radius
// half circles), the car at rest on the line, the RTI solver every 50 ms on the true
// state, the blended vehicle model integrated in between with the command held. Prints
// the laps, how far the car strayed from the centerline and the solves that failed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fsd/control.hpp"

int main() {
  // 1. The centerline: points every ~2 m around the oval, fitted by the closed spline
  //    the planner hands the MPC on the car.
  std::vector<Eigen::Vector2d> points;
  const double straight = 50.0, radius = 12.0, spacing = 2.0;
  const int n_arc = static_cast<int>(std::ceil(M_PI * radius / spacing));
  for (double s = 0.0; s < straight; s += spacing) points.emplace_back(s, -radius);  // bottom, east
  for (int i = 0; i < n_arc; ++i) {
    const double a = -M_PI / 2 + M_PI * i / n_arc;
    points.emplace_back(straight + radius * std::cos(a), radius * std::sin(a));       // right turn
  }
  for (double s = straight; s > 0.0; s -= spacing) points.emplace_back(s, radius);   // top, west
  for (int i = 0; i < n_arc; ++i) {
    const double a = M_PI / 2 + M_PI * i / n_arc;
    points.emplace_back(radius * std::cos(a), radius * std::sin(a));                  // left turn
  }
  const auto spline = fsd::planning::CenterlineSpline::fit(points, /*closed=*/true);
  if (!spline) return 1;

  // 2. The MPC with its default options (40 stages of 50 ms, lane +-0.5 m) and the
  //    default car. The solver keeps its own copy of the spline.
  const fsd::VehicleParams car;
  const fsd::control::MpcOptions options;
  auto mpc = fsd::control::RtiMpcSolver::create(car, options, *spline);
  if (!mpc) {
    std::fprintf(stderr, "mpc: %s\n", mpc.error().message().c_str());
    return 1;
  }

  // 3. The "real" car: the same blended model the MPC plans with, integrated with RK4
  //    in 5 ms steps. It starts at rest on the line at progress 0, heading east.
  const fsd::BlendedModeld model{car, options.blend, options.kinematic_relaxation_s};
  fsd::VehicleState<double> x = fsd::VehicleState<double>::Zero();
  x[fsd::kY] = -radius;
  fsd::VehicleInput<double> u = fsd::VehicleInput<double>::Zero();  // steer [rad], force [N]
  const double laps_wanted = 2.0, physics_dt = 0.005, time_limit = 60.0;
  const int substeps = static_cast<int>(std::lround(options.dt_s / physics_dt));

  double t = 0.0, progress = 0.0, max_deviation = 0.0, max_speed = 0.0;
  int failures = 0;
  while (progress < laps_wanted * spline->length_m() && t < time_limit) {
    // 4. One control step: hand the MPC the measured state and the actuator state, send
    //    its command (the planned steering and force one stage ahead). A failed solve
    //    holds the last safe command (the solver returns it); count it.
    fsd::control::MpcMeasurement m;
    m.state = x;
    m.state[fsd::kVx] = std::max(x[fsd::kVx], 0.0);
    m.steer_rad = u[fsd::kSteer];
    m.force_N = u[fsd::kForce];
    const fsd::control::MpcSolution sol = mpc->solve(m);
    if (!sol.usable()) ++failures;
    u << sol.steer_cmd_rad, sol.force_cmd_N;
    progress = sol.progress_m;  // continuous across laps on a closed spline

    // 5. The car drives one control period with the command held.
    for (int k = 0; k < substeps; ++k) x = fsd::rk4_step(model, x, u, physics_dt);
    t += options.dt_s;

    // 6. Distance from the car's centre to the centerline (nearest point of the spline).
    const Eigen::Vector2d pos(x[fsd::kX], x[fsd::kY]);
    const double s = spline->project<double>(pos, spline->wrap(progress), 15.0);
    max_deviation = std::max(max_deviation, (pos - spline->position(s)).norm());
    max_speed = std::max(max_speed, x[fsd::kVx]);
  }

  const double laps = progress / spline->length_m();
  std::printf("oval %.1f m: %.2f laps in %.1f s (mean %.1f m/s, top %.1f m/s), %d failed solves\n",
              spline->length_m(), laps, t, progress / t, max_speed, failures);
  std::printf("farthest from the centerline: %.3f m (the MPC's lane: +-%.2f m)\n", max_deviation,
              options.lane_half_width_m);
  std::printf("result laps_completed %d\nresult max_deviation_m %.3f\nresult failed_solves %d\n",
              static_cast<int>(std::floor(laps + 1e-9)), max_deviation, failures);
  return 0;
}
