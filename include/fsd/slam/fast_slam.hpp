// SPDX-License-Identifier: MIT
#pragma once
// FastSLAM 1.0 on cones (paper, "Localization and Mapping"; Montemerlo et al.,
// "FastSLAM", 2002). Every particle holds a 2D pose and a map of cones, each
// cone a 2D EKF (landmark.hpp). One cycle:
//  predict(dt, v_x, v_y, r): integrate the estimator's velocities with
//      sampled noise (a different sample per particle);
//  update(observations): per particle, transform each observed cone into the
//      world with the particle's pose, associate it by the Mahalanobis
//      likelihood with the summed covariance Sigma = P_cone + R_obs (only cones
//      within association_radius_m of the car; a random choice among the most
//      likely, or maximum likelihood), update the cone's EKF or insert a new
//      cone, then count the mapped cones in sensor range that were not seen
//      (n_n, deleted when n_s / (n_s + n_n) < min_quality). The particle's weight
//      is multiplied, in log space, by the paper's total-weight equation
//        w_{n+1} = w_n * w_no^i * w_or^j * w_nc^k * prod w_m * prod w_p
//      with w_m = N(z - z_hat; 0, Sigma). Low-variance resampling when
//      n_eff < resample_threshold * N, then ~20 % of the particles are
//      re-spread for exploration.
//  update_gnss(pose): w_p per axis (x, y, yaw) when a GNSS pose is valid.
// Modes: mapping (autocross, lap 1), localisation (freeze_map(): Monte Carlo
// localisation against the frozen map of the best particle, with a kidnap
// alarm and a global pose search), and the acceleration / skidpad priors
// (prior_maps.hpp; every particle carries its own lane width in acceleration).
//
// Templated on the map storage: FastSlam uses the shared copy-on-write map
// (shared_cone_map.hpp), NaiveFastSlam the per-particle vectors (benchmark
// baseline). Hot paths are noexcept and, after construction, allocation-free
// as long as the map pools were reserved large enough (see reserve_map()).
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <type_traits>
#include <string>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/slam/data_association.hpp"
#include "fsd/slam/fast_slam_options.hpp"
#include "fsd/slam/fast_slam_types.hpp"
#include "fsd/slam/landmark.hpp"
#include "fsd/slam/naive_cone_map.hpp"
#include "fsd/slam/prior_maps.hpp"
#include "fsd/slam/resampling.hpp"
#include "fsd/slam/sensor_region.hpp"
#include "fsd/slam/shared_cone_map.hpp"
#include "fsd/slam/slam_observations.hpp"
#include "fsd/slam/slam_random.hpp"

namespace fsd::slam {

template <typename Map>
class BasicFastSlam {
 public:
  using Handle = typename Map::Handle;
  static constexpr std::size_t kMaxObservations = kMaxSlamObservations;
  static constexpr std::uint32_t kNoAssociation = 0xFFFFFFFFu;

  struct Particle {
    Pose2d pose{};
    double lane_width_m = 0.0;  ///< acceleration prior: this particle's width hypothesis
    Handle map = Map::kNull;
  };

  /// The filter with `options`; invalid options are an invalid_argument error naming
  /// the field (FastSlamOptions::valid), never a filter running on other values.
  static Expected<BasicFastSlam> create(const FastSlamOptions& options = {}) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "FastSlamOptions: " + why);
    return BasicFastSlam(options);
  }
  ~BasicFastSlam() {
    for (auto& p : particles_) map_.release(p.map);
  }
  /// Movable (the moved-from filter holds no particles); not copyable: the particles'
  /// map handles belong to this filter's map store.
  BasicFastSlam(BasicFastSlam&&) noexcept = default;
  BasicFastSlam& operator=(BasicFastSlam&&) = delete;
  BasicFastSlam(const BasicFastSlam&) = delete;
  BasicFastSlam& operator=(const BasicFastSlam&) = delete;

  const FastSlamOptions& options() const noexcept { return o_; }
  SlamMode mode() const noexcept { return mode_; }
  std::size_t size() const noexcept { return particles_.size(); }
  const Particle& particle(std::size_t i) const noexcept { return particles_[i]; }
  std::span<const double> weights() const noexcept { return w_; }
  Map& map_store() noexcept { return map_; }
  const Map& map_store() const noexcept { return map_; }

  /// Pool space for about `cones_per_map` cones (shared: nodes for the
  /// particles' private paths; naive: 2N vectors of that capacity).
  void reserve_map(std::size_t cones_per_map) {
    const std::size_t n = particles_.size();
    if constexpr (std::is_same_v<Map, SharedConeMap>) {
      map_.reserve(8 * n + 4 * cones_per_map + 256, 24 * n + 2 * cones_per_map + 256);
    } else {
      map_.reserve(2 * n + 2, cones_per_map);
    }
  }

  /// Mapping mode from `start` (particles spread by the sigmas), empty maps.
  Status reset(const Pose2d& start, double position_sigma_m = 0.0, double yaw_sigma_rad = 0.0) {
    if (!finite_pose(start) || !(position_sigma_m >= 0.0) || !(yaw_sigma_rad >= 0.0) || !std::isfinite(position_sigma_m) ||
        !std::isfinite(yaw_sigma_rad))
      return {StatusCode::invalid_argument, "reset: start pose and sigmas must be finite, sigmas >= 0"};
    clear_particles();
    spread(start, position_sigma_m, yaw_sigma_rad);
    mode_ = SlamMode::mapping;
    return {};
  }

  /// Seeds every particle with the same map (one shared copy): a prior or a
  /// stored map; `sigma_m` is the cone standard deviation.
  Status seed_map(std::span<const Coned> cones, double sigma_m) {
    if (!(std::isfinite(sigma_m) && sigma_m > 0.0)) return {StatusCode::invalid_argument, "seed_map: sigma_m must be > 0"};
    Handle h = map_.empty();
    for (const Coned& c : cones) {
      if (!c.position.allFinite()) continue;
      Landmark l;
      l.mean = c.position;
      l.covariance = Eigen::Matrix2d::Identity() * sigma_m * sigma_m;
      l.n_seen = 1;
      l.tag = kSeededTag | static_cast<std::uint32_t>(&c - cones.data());
      l.belief.add(c.color, 1.0f);
      (void)map_.insert(h, l);
    }
    for (auto& p : particles_) {
      map_.release(p.map);
      p.map = map_.share(h);
    }
    map_.release(h);
    return {};
  }

  /// Acceleration: each particle draws a lane width in [width_min, width_max]
  /// (default a margin around the 3-5 m of public layouts, so 3 and 5 are not edges)
  /// and a start pose around `start_guess` (start frame: x along the lane).
  Status start_acceleration(const Pose2d& start_guess, double position_sigma_m, double yaw_sigma_rad,
                            double width_min_m = 2.5, double width_max_m = 5.5) {
    if (!finite_pose(start_guess) || !(width_min_m > 0.0) || !(width_max_m >= width_min_m) || !std::isfinite(width_max_m) ||
        !(position_sigma_m >= 0.0) || !(yaw_sigma_rad >= 0.0))
      return {StatusCode::invalid_argument, "start_acceleration: need finite pose, 0 < width_min <= width_max"};
    clear_particles();
    spread(start_guess, position_sigma_m, yaw_sigma_rad);
    const std::size_t n = particles_.size();
    for (std::size_t i = 0; i < n; ++i)  // stratified widths: every hypothesis is covered
      particles_[i].lane_width_m = width_min_m + (width_max_m - width_min_m) * (static_cast<double>(i) + rng_.uniform()) / static_cast<double>(n);
    mode_ = SlamMode::acceleration_prior;
    return {};
  }

  /// Skidpad: the handbook circles are the map; the pose is known from the start.
  Status start_skidpad(const Pose2d& start, double position_sigma_m = 0.05, double yaw_sigma_rad = 0.01,
                       const SkidpadGeometry& g = {}) {
    if (!finite_pose(start) || !(position_sigma_m >= 0.0) || !(yaw_sigma_rad >= 0.0))
      return {StatusCode::invalid_argument, "start_skidpad: need a finite pose and sigmas >= 0"};
    clear_particles();
    spread(start, position_sigma_m, yaw_sigma_rad);
    skidpad_ = g;
    mode_ = SlamMode::skidpad_prior;
    return {};
  }

  /// The mission's signal after lap 1: every particle takes the best
  /// particle's map (O(1) each with the shared map) and the filter continues
  /// as Monte Carlo localisation.
  void freeze_map() {
    const Handle best = map_.share(particles_[best_].map);
    for (auto& p : particles_) {
      map_.release(p.map);
      p.map = map_.share(best);
    }
    map_.release(best);
    mode_ = SlamMode::localisation;
    bad_updates_ = 0;
  }

  /// Multiplies the four prediction noise densities from now on (>= 1; NaN and values
  /// below 1 give 1). For localisation on a frozen map that lost its GNSS weights: the
  /// map does not drift with the particles, and a narrow spread cannot follow the
  /// estimator's velocity error (docs/slam.md). While mapping keep 1: the map drifts with it.
  void set_motion_noise_scale(double k) noexcept { noise_scale_ = k >= 1.0 ? k : 1.0; }
  double motion_noise_scale() const noexcept { return noise_scale_; }

  /// Integrates the estimator's vehicle-frame velocities over dt with noise.
  StatusCode predict(double dt_s, double vx_mps, double vy_mps, double yaw_rate_radps) noexcept {
    if (!(std::isfinite(dt_s) && dt_s >= 0.0 && dt_s < 10.0) || !std::isfinite(vx_mps) || !std::isfinite(vy_mps) ||
        !std::isfinite(yaw_rate_radps))
      return StatusCode::invalid_argument;
    if (dt_s == 0.0) return StatusCode::ok;
    const double sq = std::sqrt(dt_s);
    const double k = noise_scale_;
    const double speed = std::hypot(vx_mps, vy_mps);
    const double sp = (o_.position_noise_m_per_sqrt_s + o_.position_noise_per_speed_per_sqrt_s * speed) * sq * k;
    const double sy =
        (o_.yaw_noise_rad_per_sqrt_s + o_.yaw_noise_per_yaw_rate_per_sqrt_s * std::abs(yaw_rate_radps)) * sq * k;
    const double sw = o_.lane_width_noise_m_per_sqrt_s * sq;
    for (auto& p : particles_) {
      // Constant twist over dt (midpoint heading), then the sampled noise.
      const double dyaw = yaw_rate_radps * dt_s;
      const double ym = p.pose.yaw + 0.5 * dyaw;
      const double c = std::cos(ym), s = std::sin(ym);
      p.pose.x += (c * vx_mps - s * vy_mps) * dt_s + rng_.normal(sp);
      p.pose.y += (s * vx_mps + c * vy_mps) * dt_s + rng_.normal(sp);
      p.pose.yaw = wrap_angle(p.pose.yaw + dyaw + rng_.normal(sy));
      if (mode_ == SlamMode::acceleration_prior) p.lane_width_m = std::max(0.5, p.lane_width_m + rng_.normal(sw));
    }
    return StatusCode::ok;
  }

  /// w_p: GNSS pose weights per axis (Gaussian, the receiver's sigmas).
  StatusCode update_gnss(const Pose2d& measured, double sigma_xy_m, double sigma_yaw_rad) noexcept {
    if (!finite_pose(measured) || !(sigma_xy_m > 0.0) || !(sigma_yaw_rad > 0.0) || !std::isfinite(sigma_xy_m) ||
        !std::isfinite(sigma_yaw_rad))
      return StatusCode::invalid_argument;
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const Pose2d& p = particles_[i].pose;
      log_w_[i] += log_gauss1(p.x - measured.x, sigma_xy_m) + log_gauss1(p.y - measured.y, sigma_xy_m) +
                   log_gauss1(angle_diff(p.yaw, measured.yaw), sigma_yaw_rad);
    }
    return StatusCode::ok;
  }

  /// One observation step (cones in the vehicle frame, taken at the pose the
  /// last predict() reached).
  SlamUpdateResult update(std::span<const ConeObservation> observations) noexcept {
    SlamUpdateResult r;
    ++stamp_;
    prepare_observations(observations, o_, obs_, r);
    const std::size_t n = particles_.size();
    for (std::size_t i = 0; i < n; ++i) {
      double lw = 0.0;
      switch (mode_) {
        case SlamMode::mapping: lw = update_mapping(particles_[i], i); break;
        case SlamMode::localisation: lw = update_localisation(particles_[i], i); break;
        case SlamMode::acceleration_prior:
        case SlamMode::skidpad_prior: lw = update_prior(particles_[i], i); break;
      }
      log_w_[i] += lw;
    }
    finish_update(r);
    return r;
  }

  /// For each input observation of the last update (index < kMaxObservations):
  /// the tag of the cone the best particle associated it with (its own new
  /// tag when it created a cone, kNoAssociation when it was invalid or
  /// unexplained in localisation).
  std::span<const std::uint32_t> best_associations() const noexcept {
    return best_assoc_;
  }
  /// Tag a cone created from input observation j in update number `update` gets.
  static std::uint32_t birth_tag(std::uint32_t update, std::size_t j) noexcept {
    return update * static_cast<std::uint32_t>(kMaxObservations) + static_cast<std::uint32_t>(j);
  }
  std::uint32_t update_count() const noexcept { return stamp_; }

  /// Injects non-finite weights (tests of the degenerate-weight path).
  void debug_set_log_weight(std::size_t i, double lw) noexcept { log_w_[i] = lw; }

  // ---- outputs ----
  std::size_t best_index() const noexcept { return best_; }
  const Pose2d& best_pose() const noexcept { return particles_[best_].pose; }
  Handle best_map() const noexcept { return particles_[best_].map; }
  std::size_t best_map_size() const noexcept { return map_.size(particles_[best_].map); }
  double last_n_eff() const noexcept { return last_n_eff_; }

  PoseEstimate mean_pose() const noexcept {
    PoseEstimate e;
    double sx = 0, sy = 0, sc = 0, ss = 0;
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const Pose2d& p = particles_[i].pose;
      sx += w_[i] * p.x;
      sy += w_[i] * p.y;
      sc += w_[i] * std::cos(p.yaw);
      ss += w_[i] * std::sin(p.yaw);
    }
    e.pose = Pose2d{sx, sy, std::atan2(ss, sc)};
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const Pose2d& p = particles_[i].pose;
      const Eigen::Vector3d d(p.x - sx, p.y - sy, angle_diff(p.yaw, e.pose.yaw));
      e.covariance += w_[i] * d * d.transpose();
    }
    return e;
  }
  /// Weighted mean of the acceleration lane width hypotheses.
  double lane_width_m() const noexcept {
    double s = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) s += w_[i] * particles_[i].lane_width_m;
    return s;
  }
  /// Calls f(const Landmark&) for every cone of the best particle's map.
  template <typename F>
  void for_each_best_landmark(F&& f) const {
    map_.for_each(particles_[best_].map, [&](LandmarkId, const Landmark& l) { f(l); });
  }
  /// The best particle's map as cones (allocates: for outputs, not the hot loop).
  void copy_best_map(std::vector<Coned>& out, int min_seen = 2) const {
    out.clear();
    for_each_best_landmark([&](const Landmark& l) {
      if (l.n_seen >= min_seen) out.push_back(l.to_cone());
    });
  }

 private:
  explicit BasicFastSlam(const FastSlamOptions& options) : o_(options), map_(options.cell_size_m), rng_(options.seed) {
    const std::size_t n = o_.particles;
    particles_.resize(n);
    next_.resize(n);
    log_w_.assign(n, 0.0);
    w_.assign(n, 1.0 / static_cast<double>(n));
    parents_.resize(n);
    matched_.resize(n);
    assoc_.assign(n * kMaxObservations, kNoAssociation);
    used_.resize(n);
    obs_.reserve(kMaxObservations);
    reloc_cones_.reserve(2048);
    reserve_map(512);
    // The paper's constant weights, in log space once (not per particle and update).
    log_w_nc_ = std::log(o_.w_nc);
    log_w_or_ = std::log(o_.w_or);
    log_w_no_ = std::log(o_.w_no);
  }

  static bool finite_pose(const Pose2d& p) noexcept {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
  }

  void clear_particles() noexcept {
    for (auto& p : particles_) {
      map_.release(p.map);
      p = Particle{};
    }
    std::fill(log_w_.begin(), log_w_.end(), 0.0);
    std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(particles_.size()));
    best_ = 0;
    bad_updates_ = 0;
  }
  void spread(const Pose2d& c, double sp, double sy) noexcept {
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      // Particle 0 sits on the given pose, so a zero-noise filter is exact.
      const bool centre = i == 0;
      particles_[i].pose = Pose2d{c.x + (centre ? 0.0 : rng_.normal(sp)), c.y + (centre ? 0.0 : rng_.normal(sp)),
                                  wrap_angle(c.yaw + (centre ? 0.0 : rng_.normal(sy)))};
    }
  }

  // Per-mode particle updates (the log weight of particle i for this update) and the
  // global pose search after a kidnap alarm: defined in fast_slam_mapping.hpp and
  // fast_slam_localisation.hpp.
  double update_mapping(Particle& p, std::size_t i) noexcept;
  void erase_duplicate(Particle& p, const Eigen::Vector2d& at, std::uint32_t keep_tag) noexcept;
  double update_localisation(Particle& p, std::size_t i) noexcept;
  bool relocalise() noexcept;

  double update_prior(Particle& p, std::size_t i) noexcept {
    double lw = 0.0;
    std::size_t matched = 0;
    const double s2p = o_.prior_cone_sigma_m * o_.prior_cone_sigma_m;
    for (const SlamObservation& ob : obs_) {
      const Eigen::Vector2d zw = p.pose.transform(ob.z);
      double d;
      double var = 0.5 * ob.R.trace() + s2p;
      if (mode_ == SlamMode::acceleration_prior) {
        if (zw.x() < -5.0) {
          lw += log_w_nc_;
          continue;
        }
        d = acceleration_line_distance(zw, p.lane_width_m);
        // Lateral variance of the observation in the world frame.
        const double c = std::cos(p.pose.yaw), s = std::sin(p.pose.yaw);
        const Eigen::Vector2d ny(-s, c);  // world y seen from the vehicle frame
        var = ny.dot(ob.R * ny) + s2p;
      } else {
        d = skidpad_distance(zw, skidpad_);
      }
      if (d > o_.prior_outlier_distance_m) {
        lw += log_w_nc_;
        continue;
      }
      lw += log_gauss1(d, std::sqrt(var));
      ++matched;
    }
    matched_[i] = matched;
    used_[i] = obs_.size();
    return lw;
  }

  void finish_update(SlamUpdateResult& r) noexcept {
    const std::size_t n = particles_.size();
    std::size_t best = 0;
    for (std::size_t i = 1; i < n; ++i)
      if (log_w_[i] > log_w_[best]) best = i;
    const NormalizedWeights nw = normalize_log_weights(log_w_, w_);
    r.weights_reset = nw.reset;
    r.n_eff = nw.n_eff;
    last_n_eff_ = nw.n_eff;
    if (nw.reset) {
      std::fill(log_w_.begin(), log_w_.end(), 0.0);
      best = best_ < n ? best_ : 0;
    } else {
      // Keep the log weights bounded (only differences matter).
      const double top = log_w_[best];
      for (double& lw : log_w_) lw -= top;
    }
    best_ = best;
    std::copy_n(assoc_.begin() + static_cast<long>(best * kMaxObservations), kMaxObservations, best_assoc_.begin());
    r.matched = matched_[best];
    r.new_cones = mode_ == SlamMode::mapping ? used_[best] - matched_[best] : 0;
    r.match_fraction = used_[best] ? static_cast<double>(matched_[best]) / static_cast<double>(used_[best]) : 1.0;

    if (mode_ == SlamMode::localisation && o_.detect_kidnap) {
      const bool bad = used_[best] >= static_cast<std::size_t>(o_.kidnap_min_observations) &&
                       r.match_fraction < o_.kidnap_match_fraction;
      bad_updates_ = bad ? bad_updates_ + 1 : 0;
      if (bad_updates_ >= o_.kidnap_updates) {
        r.kidnap_alarm = true;
        bad_updates_ = 0;
        r.relocalised = relocalise();
        if (r.relocalised) return;
      }
    }
    if (nw.n_eff < o_.resample_threshold * static_cast<double>(n)) {
      resample();
      r.resampled = true;
    }
  }

  void resample() noexcept {
    const std::size_t n = particles_.size();
    low_variance_resample(w_, rng_.uniform(), parents_);
    std::size_t new_best = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Particle& src = particles_[parents_[k]];
      next_[k].pose = src.pose;
      next_[k].lane_width_m = src.lane_width_m;
      next_[k].map = map_.share(src.map);
      if (parents_[k] == best_) new_best = k;
    }
    for (std::size_t k = 0; k < n; ++k) {
      map_.release(particles_[k].map);
      particles_[k] = next_[k];
      next_[k].map = Map::kNull;
    }
    // Keep the best particle untouched, and re-spread ~exploration_fraction of the others.
    for (std::size_t k = 0; k < n; ++k) {
      if (k == new_best || !(rng_.uniform() < o_.exploration_fraction)) continue;
      Pose2d& q = particles_[k].pose;
      q.x += rng_.normal(o_.exploration_position_sigma_m);
      q.y += rng_.normal(o_.exploration_position_sigma_m);
      q.yaw = wrap_angle(q.yaw + rng_.normal(o_.exploration_yaw_sigma_rad));
      if (mode_ == SlamMode::acceleration_prior)
        particles_[k].lane_width_m = std::max(0.5, particles_[k].lane_width_m + rng_.normal(o_.exploration_position_sigma_m));
    }
    best_ = new_best;
    std::fill(log_w_.begin(), log_w_.end(), 0.0);
    std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(n));
  }

  FastSlamOptions o_;
  double log_w_nc_ = 0.0, log_w_or_ = 0.0, log_w_no_ = 0.0;  ///< log of o_.w_nc, w_or, w_no
  Map map_;
  SlamRandom rng_;
  SlamMode mode_ = SlamMode::mapping;
  double noise_scale_ = 1.0;  ///< set_motion_noise_scale()
  SkidpadGeometry skidpad_{};
  std::vector<Particle> particles_, next_;
  std::vector<double> log_w_, w_;
  std::vector<std::size_t> parents_, matched_, used_;
  std::vector<SlamObservation> obs_;
  std::vector<std::uint32_t> assoc_;
  std::array<std::uint32_t, kMaxObservations> best_assoc_{};
  std::vector<Eigen::Vector2d> reloc_cones_;
  std::size_t best_ = 0;
  std::uint32_t stamp_ = 0;
  int bad_updates_ = 0;
  double last_n_eff_ = 0.0;
};

/// FastSLAM on the shared copy-on-write map (the one to use).
using FastSlam = BasicFastSlam<SharedConeMap>;
/// The naive baseline (per-particle vectors, copied on resampling).
using NaiveFastSlam = BasicFastSlam<NaiveConeMap>;

}  // namespace fsd::slam

#include "fsd/slam/fast_slam_localisation.hpp"
#include "fsd/slam/fast_slam_mapping.hpp"
