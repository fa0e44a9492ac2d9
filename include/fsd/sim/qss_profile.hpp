// SPDX-License-Identifier: MIT
#pragma once
// Quasi-steady-state speed profile along the simulator's reference path (the
// computation is fsd/models/qss_speed.hpp, shared with the planner's racing lines).
// Its lap time is the centerline reference every simulated lap is compared with. It
// is a bound for driving *the centerline*; a racing line beats it (the minimum-time
// reference, fsd/planning/min_time_line.hpp, is the bound for the lane).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fsd/core/assert.hpp"
#include "fsd/models/qss_speed.hpp"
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
using GripModel = QssGripModel;
inline double profile_time(const std::vector<double>& v, double ds, bool closed) {
  const std::vector<double> seg(v.size(), ds);
  return qss_profile_time(v, seg, closed);
}
}  // namespace detail

/// `p` and `opt` must be valid (FSD_ASSERT: make_scenario checks the vehicle, naming the field).
inline QssProfile qss_profile(const ReferencePath& path, const VehicleParams& p,
                              const QssOptions& opt = {}) {
  FSD_ASSERT(opt.valid() && p.valid(), "invalid QssOptions or VehicleParams (valid(&why) says why)");
  const QssGripModel m{p};
  const std::size_t n = path.size();
  const double ds = path.spacing_m();
  std::vector<double> limit(n), kappa(n);
  const std::vector<double> seg(n, ds);
  for (std::size_t i = 0; i < n; ++i) {
    kappa[i] = path.curvature(i);
    limit[i] = m.corner_limit(kappa[i], opt.max_speed_mps);
  }
  QssProfile out;
  const bool closed = path.closed();
  out.speed_mps = limit;
  qss_passes(kappa, seg, m, closed, false, opt.start_speed_mps, out.speed_mps);
  out.flying_lap_s = qss_profile_time(out.speed_mps, seg, closed);
  out.standing_speed_mps = limit;
  qss_passes(kappa, seg, m, false, true, opt.start_speed_mps, out.standing_speed_mps);
  const auto& standing = out.standing_speed_mps;
  out.standing_lap_s = qss_profile_time(standing, seg, false);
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
