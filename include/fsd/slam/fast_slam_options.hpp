// SPDX-License-Identifier: MIT
#pragma once
// Options of the FastSLAM filter (paper, "Localization and Mapping"), with the
// weights w_no, w_or, w_nc, w_m, w_p of its total-weight equation.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>

namespace fsd::slam {

/// How an observation picks among the landmarks inside the gate.
enum class AssociationMode : unsigned char {
  sample_most_likely,  ///< paper: a random choice among the most likely (likelihood-weighted)
  maximum_likelihood,  ///< always the most likely
};

/// The discipline decides the new-cone weight w_nc and the prior map.
enum class SlamDiscipline : unsigned char { autocross, trackdrive, acceleration, skidpad };

struct FastSlamOptions {
  std::size_t particles = 200;  ///< N, >= 1

  // Prediction: the estimator's v_x, v_y, r are integrated per particle with
  // sampled noise (random-walk densities, so the spread does not depend on the rate).
  // Tune them to the estimator's real velocity error: larger noise is a
  // random walk the cones only weakly pull back (the map drifts with it).
  double position_noise_m_per_sqrt_s = 0.005;          ///< per axis, at standstill
  double position_noise_per_speed_per_sqrt_s = 0.002;  ///< added per m/s of speed [m/sqrt(s) per m/s]
  double yaw_noise_rad_per_sqrt_s = 0.002;             ///< at zero yaw rate
  double yaw_noise_per_yaw_rate_per_sqrt_s = 0.005;    ///< added per rad/s of yaw rate

  // Data association (paper: Mahalanobis likelihood with the summed covariance).
  double association_radius_m = 20.0;  ///< only cones this close to the car are candidates
  double gate_distance_m = 1.5;        ///< Euclidean gate around the observation
  double gate_chi2 = 9.21;             ///< Mahalanobis gate (chi2, 2 dof, 99 %)
  AssociationMode association = AssociationMode::sample_most_likely;
  double ambiguity_chi2 = 1.0;         ///< "most likely": d^2 within this of the best
  double min_variance_m2 = 1e-4;       ///< floor added to observation/landmark variances
  double max_observation_sigma_m = 2.0;  ///< observations less certain are ignored (counted)

  // Sensor region for n_n and w_no, w_or (inside the cameras' coverage).
  double sensor_min_range_m = 1.0;
  double sensor_max_range_m = 10.0;
  double sensor_fov_rad = 110.0 * std::numbers::pi / 180.0;
  /// Farther observations are dropped: the stereo depth sigma grows with d^2
  /// (0.4 m at 20 m); beyond ~15 m its cones make duplicates rather than map.
  double observation_max_range_m = 15.0;

  // Weights (paper: w_no^i * w_or^j * w_nc^k * prod w_m * prod w_p), in (0, 1e6].
  double w_no = 0.6;   ///< cone in sensor range not observed
  double w_or = 0.2;   ///< matched cone predicted outside the sensor range
  double w_nc = 0.05;  ///< new cone inserted (per discipline, see options_for())

  // Map management.
  bool delete_low_quality = true;  ///< paper: delete cones with n_s / (n_s + n_n) < min_quality
  double min_quality = 0.5;
  double merge_distance_m = 0.45;  ///< two cones both likely for one observation and this close are merged (big orange pairs stand 0.6 m apart)
  double landmark_min_sigma_m = 0.0;  ///< landmark covariance floor (keeps a frozen-from-birth cone adaptable)

  // Resampling.
  double resample_threshold = 0.5;  ///< resample when n_eff < this * N (paper: 50 %)
  double exploration_fraction = 0.2;  ///< paper: ~20 % of particles re-spread after resampling
  double exploration_position_sigma_m = 0.01;
  double exploration_yaw_sigma_rad = 0.001;

  // Kidnap (localisation mode): alarm when fewer than this fraction of the
  // observations fall inside the gate of the best particle for `kidnap_updates`
  // consecutive updates (a NIS test); then a global pose search re-seeds the particles.
  bool detect_kidnap = true;
  double kidnap_match_fraction = 0.3;
  int kidnap_updates = 2;
  int kidnap_min_observations = 4;
  double relocalise_radius_m = 12.0;  ///< search this far from the current estimate

  // Prior modes (acceleration lane width hypotheses, skidpad/acceleration shape variance).
  double prior_cone_sigma_m = 0.05;  ///< how far a cone may stand off the handbook line/circle
  double lane_width_noise_m_per_sqrt_s = 0.01;  ///< width random walk per particle
  double prior_outlier_distance_m = 1.0;  ///< farther from every prior line/circle: w_nc

  std::uint64_t seed = 1;
  double cell_size_m = 4.0;  ///< shared-map grid cell (>= 2 * gate_distance_m keeps queries to 2x2 cells)

  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
    auto weight = [](double v) { return std::isfinite(v) && v > 0.0 && v <= 1e6; };
    if (particles < 1 || particles > 100000) return fail("particles must be in [1, 100000]");
    if (!nonneg(position_noise_m_per_sqrt_s) || !nonneg(position_noise_per_speed_per_sqrt_s) ||
        !nonneg(yaw_noise_rad_per_sqrt_s) || !nonneg(yaw_noise_per_yaw_rate_per_sqrt_s))
      return fail("prediction noise densities must be finite and >= 0");
    if (!pos(association_radius_m)) return fail("association_radius_m must be finite and > 0");
    if (!pos(gate_distance_m)) return fail("gate_distance_m must be finite and > 0");
    if (!pos(gate_chi2)) return fail("gate_chi2 must be finite and > 0");
    if (!nonneg(ambiguity_chi2)) return fail("ambiguity_chi2 must be finite and >= 0");
    if (!pos(min_variance_m2)) return fail("min_variance_m2 must be finite and > 0");
    if (!pos(max_observation_sigma_m)) return fail("max_observation_sigma_m must be finite and > 0");
    if (!nonneg(sensor_min_range_m) || !(std::isfinite(sensor_max_range_m) && sensor_max_range_m > sensor_min_range_m))
      return fail("sensor range must satisfy 0 <= sensor_min_range_m < sensor_max_range_m");
    if (!(sensor_fov_rad > 0.0 && sensor_fov_rad <= 2.0 * std::numbers::pi)) return fail("sensor_fov_rad must be in (0, 2 pi]");
    if (!pos(observation_max_range_m)) return fail("observation_max_range_m must be finite and > 0");
    if (!weight(w_no) || !weight(w_or) || !weight(w_nc)) return fail("w_no, w_or, w_nc must be in (0, 1e6]");
    if (!(min_quality >= 0.0 && min_quality <= 1.0)) return fail("min_quality must be in [0, 1]");
    if (!nonneg(merge_distance_m)) return fail("merge_distance_m must be finite and >= 0");
    if (!nonneg(landmark_min_sigma_m)) return fail("landmark_min_sigma_m must be finite and >= 0");
    if (!(resample_threshold >= 0.0 && resample_threshold <= 1.0)) return fail("resample_threshold must be in [0, 1]");
    if (!(exploration_fraction >= 0.0 && exploration_fraction <= 1.0)) return fail("exploration_fraction must be in [0, 1]");
    if (!nonneg(exploration_position_sigma_m) || !nonneg(exploration_yaw_sigma_rad))
      return fail("exploration sigmas must be finite and >= 0");
    if (!(kidnap_match_fraction >= 0.0 && kidnap_match_fraction <= 1.0)) return fail("kidnap_match_fraction must be in [0, 1]");
    if (kidnap_updates < 1 || kidnap_min_observations < 1) return fail("kidnap_updates and kidnap_min_observations must be >= 1");
    if (!pos(relocalise_radius_m)) return fail("relocalise_radius_m must be finite and > 0");
    if (!pos(prior_cone_sigma_m) || !nonneg(lane_width_noise_m_per_sqrt_s) || !pos(prior_outlier_distance_m))
      return fail("prior options must be finite and > 0");
    if (!(pos(cell_size_m) && cell_size_m >= 0.5)) return fail("cell_size_m must be finite and >= 0.5");
    return true;
  }
};

/// The paper's per-discipline new-cone weight: mapping disciplines expect new
/// cones; the prior-map disciplines treat an unexplained cone as an outlier.
inline FastSlamOptions options_for(SlamDiscipline d, FastSlamOptions o = {}) {
  switch (d) {
    case SlamDiscipline::autocross:
    case SlamDiscipline::trackdrive: o.w_nc = 0.05; break;
    case SlamDiscipline::acceleration:
    case SlamDiscipline::skidpad: o.w_nc = 0.01; break;
  }
  return o;
}

}  // namespace fsd::slam
