#pragma once
// Quasi-steady-state speed profile along a path: the fastest speed at every
// point such that the car can follow the path's curvature and still accelerate
// (forward pass) and brake (backward pass) within the friction ellipse, the
// motor force and the power limit of VehicleParams, with drag and downforce.
// Its lap time is the bound every simulated lap is compared with. It is a bound
// for driving *the centerline*; a racing line can beat it slightly.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fsd/core/assert.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/sim/reference_path.hpp"

namespace fsd::sim {

struct QssOptions {
  double max_speed_mps = 35.0;   ///< top speed cap
  double start_speed_mps = 0.0;  ///< speed at s = 0 for a standing start (open paths, first lap)
  bool valid(std::string* why = nullptr) const {
    if (!(max_speed_mps > 0.0) || !(start_speed_mps >= 0.0)) {
      if (why) *why = "max_speed_mps must be > 0 and start_speed_mps >= 0";
      return false;
    }
    return true;
  }
};

struct QssProfile {
  std::vector<double> speed_mps;  ///< per path sample; periodic on closed paths, free ends on open ones
  std::vector<double> standing_speed_mps;  ///< from start_speed_mps at s = 0
  double flying_lap_s = 0.0;      ///< closed path: lap at the periodic profile
  double standing_lap_s = 0.0;    ///< from start_speed_mps at s = 0
};

namespace detail {
struct GripModel {
  const VehicleParams& p;
  /// Total grip acceleration available at speed v (friction x (g + downforce/m)).
  double grip(double v) const {
    const double mu = p.friction_scale * std::min(p.tire_front.D, p.tire_rear.D);
    return mu * (p.gravity_mps2 + 0.5 * p.air_density_kgpm3 * p.downforce_area_m2 * v * v / p.mass_kg);
  }
  double drag(double v) const {
    return (0.5 * p.air_density_kgpm3 * p.drag_area_m2 * v * v) / p.mass_kg +
           p.rolling_resistance * p.gravity_mps2;
  }
  /// Longitudinal acceleration left after cornering at curvature k.
  double remaining(double v, double k) const {
    const double g = grip(v), ay = v * v * std::abs(k);
    return ay >= g ? 0.0 : std::sqrt(g * g - ay * ay);
  }
  double drive(double v, double k) const {
    const double motor = std::min(p.max_drive_force_N, p.max_power_W / std::max(v, 1.0)) / p.mass_kg;
    return std::min(motor, remaining(v, k)) - drag(v);
  }
  double brake(double v, double k) const {
    const double hw = (p.max_brake_force_N + p.max_recuperation_force_N) / p.mass_kg;
    return std::min(hw, remaining(v, k)) + drag(v);
  }
  /// Highest speed at which curvature k can be followed at all.
  double corner_limit(double k, double vmax) const {
    double lo = 0.0, hi = vmax;
    if (hi * hi * std::abs(k) <= grip(hi)) return vmax;
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (lo + hi);
      (m * m * std::abs(k) <= grip(m) ? lo : hi) = m;
    }
    return lo;
  }
};
inline double profile_time(const std::vector<double>& v, double ds, bool closed) {
  double t = 0.0;
  const std::size_t n = v.size();
  const std::size_t segs = closed ? n : n - 1;
  for (std::size_t i = 0; i < segs; ++i) {
    const double a = v[i], b = v[(i + 1) % n];
    t += 2.0 * ds / std::max(a + b, 1e-3);
  }
  return t;
}
}  // namespace detail

/// `p` and `opt` must be valid (FSD_ASSERT: make_scenario checks the vehicle, naming the field).
inline QssProfile qss_profile(const ReferencePath& path, const VehicleParams& p,
                              const QssOptions& opt = {}) {
  FSD_ASSERT(opt.valid() && p.valid(), "invalid QssOptions or VehicleParams (valid(&why) says why)");
  const detail::GripModel m{p};
  const std::size_t n = path.size();
  const double ds = path.spacing_m();
  std::vector<double> limit(n);
  for (std::size_t i = 0; i < n; ++i) limit[i] = m.corner_limit(path.curvature(i), opt.max_speed_mps);

  auto passes = [&](std::vector<double> v, bool periodic, bool standing) {
    // Forward (acceleration) then backward (braking); periodic paths go round
    // twice so the profile wraps consistently across s = 0.
    const int rounds = periodic ? 2 : 1;
    if (standing) v[0] = std::min(v[0], opt.start_speed_mps);
    for (int r = 0; r < rounds; ++r)
      for (std::size_t k = 1; k < n + (periodic ? 1 : 0); ++k) {
        const std::size_t i = k % n, im = k - 1;
        if (standing && i == 0) continue;
        const double a = std::max(0.0, m.drive(v[im], path.curvature(im)));
        v[i] = std::min(v[i], std::sqrt(v[im] * v[im] + 2.0 * a * ds));
      }
    for (int r = 0; r < rounds; ++r)
      for (std::size_t k = n - 1 + (periodic ? 1 : 0); k-- > 0;) {
        const std::size_t i = k % n, ip = (k + 1) % n;
        const double b = std::max(0.0, m.brake(v[ip], path.curvature(ip)));
        v[i] = std::min(v[i], std::sqrt(v[ip] * v[ip] + 2.0 * b * ds));
      }
    return v;
  };

  QssProfile out;
  const bool closed = path.closed();
  out.speed_mps = passes(limit, closed, false);
  out.flying_lap_s = detail::profile_time(out.speed_mps, ds, closed);
  out.standing_speed_mps = passes(limit, false, true);
  const auto& standing = out.standing_speed_mps;
  out.standing_lap_s = detail::profile_time(standing, ds, false);
  if (closed) out.standing_lap_s += ds / std::max(standing.back(), 1e-3);  // segment back to s = 0
  return out;
}

/// Closed paths: the QSS time over [s_from, s_from + length] of a car that was at rest at
/// s_rest, at most one lap before s_from: the flying profile capped by full acceleration
/// from 0 m/s at s_rest (the braking limits stay those of the flying profile). This is the
/// bound of a first lap from a standing start, which the flying lap is not: a trackdrive's
/// timing line is 1 m ahead of the car at rest. 0 for an open path, a profile that does
/// not match the path, or a position or length that is not finite (or a negative length).
inline double qss_time_from_rest(const ReferencePath& path, const QssProfile& profile, const VehicleParams& p,
                                 double s_rest, double s_from, double length) {
  const std::vector<double>& fly = profile.speed_mps;
  const std::size_t n = path.size();
  if (!path.closed() || fly.size() != n || n == 0 || !(length >= 0.0) || !std::isfinite(length) ||
      !std::isfinite(s_rest) || !std::isfinite(s_from))
    return 0.0;
  const double ds = path.spacing_m(), lap = static_cast<double>(n) * ds;
  const auto samples = [&](double s) { return static_cast<std::size_t>(std::lround(s / ds)); };
  const double wrapped_rest = std::fmod(std::fmod(s_rest, lap) + lap, lap);
  const double ahead = std::fmod(std::fmod(s_from - s_rest, lap) + lap, lap);
  const std::size_t i_rest = samples(wrapped_rest) % n, k_from = samples(ahead), k_len = samples(length);
  const detail::GripModel m{p};
  std::vector<double> v(k_from + k_len + 1);
  v[0] = 0.0;
  for (std::size_t k = 1; k < v.size(); ++k) {
    const std::size_t i = (i_rest + k) % n, im = (i_rest + k - 1) % n;
    const double a = std::max(0.0, m.drive(v[k - 1], path.curvature(im)));
    v[k] = std::min(fly[i], std::sqrt(v[k - 1] * v[k - 1] + 2.0 * a * ds));
  }
  double t = 0.0;
  for (std::size_t k = k_from; k < k_from + k_len; ++k) t += 2.0 * ds / std::max(v[k] + v[k + 1], 1e-3);
  return t;
}

}  // namespace fsd::sim
