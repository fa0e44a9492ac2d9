// SPDX-License-Identifier: MIT
#pragma once
// Quasi-steady-state (QSS) speed profile of a point-mass car along a sampled path: the
// fastest speed at every sample such that the car can follow the path's curvature and
// still accelerate (forward pass) and brake (backward pass) within the friction ellipse,
// the motor force and the power limit of VehicleParams, with drag and downforce. This is
// the one computation the simulator's lap-time bound and the planner's racing lines share
// (so a line's time and the simulator's bound are the same model).
//
// A path is n samples with curvature kappa[i] and segment lengths ds[i] (sample i to
// i + 1; on a closed path ds[n-1] closes the loop back to sample 0).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "fsd/models/vehicle_params.hpp"

namespace fsd {

/// Friction-ellipse, drive and brake limits of the point-mass car (accelerations, m/s^2).
struct QssGripModel {
  const VehicleParams& p;
  /// Friction coefficient of the axle with less grip.
  double mu() const noexcept { return p.friction_scale * std::min(p.tire_front.D, p.tire_rear.D); }
  /// Downforce per mass per speed squared (1/m).
  double downforce_per_v2() const noexcept { return 0.5 * p.air_density_kgpm3 * p.downforce_area_m2 / p.mass_kg; }
  /// Total grip acceleration available at speed v (friction x (g + downforce/m)).
  double grip(double v) const noexcept {
    const double mu = p.friction_scale * std::min(p.tire_front.D, p.tire_rear.D);
    return mu * (p.gravity_mps2 + 0.5 * p.air_density_kgpm3 * p.downforce_area_m2 * v * v / p.mass_kg);
  }
  double drag(double v) const noexcept {
    return (0.5 * p.air_density_kgpm3 * p.drag_area_m2 * v * v) / p.mass_kg + p.rolling_resistance * p.gravity_mps2;
  }
  /// Longitudinal acceleration left after cornering at curvature k.
  double remaining(double v, double k) const noexcept {
    const double g = grip(v), ay = v * v * std::abs(k);
    return ay >= g ? 0.0 : std::sqrt(g * g - ay * ay);
  }
  double motor(double v) const noexcept { return std::min(p.max_drive_force_N, p.max_power_W / std::max(v, 1.0)) / p.mass_kg; }
  double drive(double v, double k) const noexcept { return std::min(motor(v), remaining(v, k)) - drag(v); }
  double brake_hardware() const noexcept { return (p.max_brake_force_N + p.max_recuperation_force_N) / p.mass_kg; }
  double brake(double v, double k) const noexcept { return std::min(brake_hardware(), remaining(v, k)) + drag(v); }
  /// Highest speed at which curvature k can be followed at all (bisection on
  /// v^2 |k| = grip(v)), at most vmax.
  double corner_limit(double k, double vmax) const noexcept {
    double lo = 0.0, hi = vmax;
    if (hi * hi * std::abs(k) <= grip(hi)) return vmax;
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (lo + hi);
      (m * m * std::abs(k) <= grip(m) ? lo : hi) = m;
    }
    return lo;
  }
};

/// One update of a QSS pass: v[to] = min(v[to], sqrt(v[from]^2 + 2 a(v[from], kappa[from]) ds))
/// with a the drive (forward) or brake (backward) limit. A recorder sees every update
/// (the racing line's lap-time gradient replays them backwards); the default sees none.
struct QssUpdate {
  std::size_t to = 0, from = 0, segment = 0;  ///< samples and the segment between them
  bool braking = false;                       ///< backward pass
  /// The pass lowered v[to] (the min's second branch won) by more than a relative 1e-12 (rounding):
  /// ties count as not limited, so on a constant-radius arc, where every sample is at its
  /// own corner limit, each sample's speed follows its own curvature.
  bool limited = false;
  double v_from = 0.0;                        ///< v[from] at the time of the update
};
struct QssNoRecord {
  void operator()(const QssUpdate&) const noexcept {}
};

/// Forward (acceleration) then backward (braking) passes over `v`, which holds the corner
/// limits on entry and the profile on return. Periodic paths go round twice so the
/// profile wraps consistently across s = 0. `standing`: v[0] is capped at start_speed and
/// held there (an open run from a standing start). kappa, ds and v have n entries.
template <typename Record = QssNoRecord>
void qss_passes(std::span<const double> kappa, std::span<const double> ds, const QssGripModel& m, bool periodic,
                bool standing, double start_speed, std::span<double> v, Record&& record = {}) noexcept {
  const std::size_t n = v.size();
  if (n == 0) return;
  const int rounds = periodic ? 2 : 1;
  if (standing) v[0] = std::min(v[0], start_speed);
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 1; k < n + (periodic ? 1 : 0); ++k) {
      const std::size_t i = k % n, im = k - 1;
      if (standing && i == 0) continue;
      const double a = std::max(0.0, m.drive(v[im], kappa[im]));
      const double reach = std::sqrt(v[im] * v[im] + 2.0 * a * ds[im]);
      record(QssUpdate{i, im, im, false, reach < v[i] * (1.0 - 1e-12), v[im]});
      v[i] = std::min(v[i], reach);
    }
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = n - 1 + (periodic ? 1 : 0); k-- > 0;) {
      const std::size_t i = k % n, ip = (k + 1) % n;
      const double b = std::max(0.0, m.brake(v[ip], kappa[ip]));
      const double reach = std::sqrt(v[ip] * v[ip] + 2.0 * b * ds[i]);
      record(QssUpdate{i, ip, i, true, reach < v[i] * (1.0 - 1e-12), v[ip]});
      v[i] = std::min(v[i], reach);
    }
}

/// Time along a profile: each segment at the mean of its end speeds. Closed paths include
/// the segment from the last sample back to the first.
inline double qss_profile_time(std::span<const double> v, std::span<const double> ds, bool closed) noexcept {
  double t = 0.0;
  const std::size_t n = v.size();
  if (n == 0) return 0.0;
  const std::size_t segs = closed ? n : n - 1;
  for (std::size_t i = 0; i < segs; ++i) {
    const double a = v[i], b = v[(i + 1) % n];
    t += 2.0 * ds[i] / std::max(a + b, 1e-3);
  }
  return t;
}

}  // namespace fsd
