// SPDX-License-Identifier: MIT
#pragma once
// The paper's 8-state vehicle EKF with sensor health, fallback modes and an
// out-of-sequence measurement buffer.
//
//   VehicleEkf ekf(options);                 // or VehicleEkf::create(options)
//   ekf.initialize({x, y, yaw}, t);          // or let the first GNSS fix do it
//   ekf.process(ImuAccelSample{t, a, R});    // any sample, any order within 0.5 s
//   VehicleEstimate e = ekf.estimate();      // state at the newest sample time
//
// Samples are processed in time order: a sample older than the newest one (but
// within options.oosm_horizon_s) is inserted into the history, the filter is
// rewound to the snapshot taken just before it and every later sample is
// re-processed. This is exact (identical to in-order arrival), costs one
// snapshot copy per sample, and re-processing only happens for late samples.
//
// process() is noexcept and allocation-free; the history is allocated once in
// the constructor.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/assert.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/estimation/chi_square.hpp"
#include "fsd/estimation/ekf.hpp"
#include "fsd/estimation/rigid_body_step.hpp"
#include "fsd/estimation/sample_validation.hpp"
#include "fsd/estimation/sensor_health.hpp"
#include "fsd/estimation/sensor_samples.hpp"
#include "fsd/estimation/update_result.hpp"
#include "fsd/estimation/vehicle_estimate.hpp"
#include "fsd/estimation/vehicle_ekf_options.hpp"
#include "fsd/estimation/vehicle_models.hpp"

namespace fsd::estimation {

class VehicleEkf {
 public:
  using Filter = Ekf<double, kVehicleEkfDim>;
  using State = Filter::State;
  using Covariance = Filter::Covariance;

  /// Validates the options; the error names the offending field.
  static Expected<VehicleEkf> create(const VehicleEkfOptions& options) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "VehicleEkfOptions: " + why);
    return VehicleEkf(options);
  }

  /// Options must be valid (FSD_ASSERT); use create() for options from a file.
  explicit VehicleEkf(const VehicleEkfOptions& options = {}) : options_(options) {
    FSD_ASSERT(options_.valid(), "invalid VehicleEkfOptions (use VehicleEkf::create to get the reason)");
    for (int i = 0; i < kSensorCount; ++i) {
      const double p = options_.gate_probability[static_cast<std::size_t>(i)];
      const int dof = (i == 1 || i == 4) ? 1 : 2;
      gate_[static_cast<std::size_t>(i)] =
          p >= 1.0 ? std::numeric_limits<double>::infinity() : chi_square_quantile(p, dof);
    }
    q_rigid_ = options_.rigid_body_noise.diagonal();
    q_kinematic_ = options_.kinematic_noise.diagonal();
    history_.resize(static_cast<std::size_t>(options_.history_capacity));
  }

  /// Starts from a known pose (Acceleration / Skidpad: car on the start line),
  /// speed vx along the heading, and clears the history.
  Status initialize(const Pose2<double>& pose, double t_s, double vx_mps = 0.0) {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw) ||
        !std::isfinite(t_s) || !std::isfinite(vx_mps))
      return Status(StatusCode::invalid_argument, "initialize: pose, time and speed must be finite");
    State x = State::Zero();
    x[kRbX] = pose.x;
    x[kRbY] = pose.y;
    x[kRbYaw] = wrap_angle(pose.yaw);
    x[kRbVx] = vx_mps;
    Covariance P = Covariance::Zero();
    const double sp = options_.init_pose_position_std_m, sv = options_.init_pose_speed_std_mps;
    P.diagonal() << sp * sp, sp * sp, options_.init_pose_yaw_std_rad * options_.init_pose_yaw_std_rad, sv * sv,
        sv * sv, options_.init_yaw_rate_std_radps * options_.init_yaw_rate_std_radps,
        options_.init_accel_std_mps2 * options_.init_accel_std_mps2,
        options_.init_accel_std_mps2 * options_.init_accel_std_mps2;
    start(x, P, t_s);
    return Status::ok_status();
  }

  /// Fuses one sample (see the typed overloads). Never throws, never allocates.
  UpdateResult<double> process(const SensorSample& s) noexcept {
    const SensorId id = sample_sensor(s);
    const double t = sample_time(s);
    const char* why = validate_sample(s);
    if (*why != '\0') {
      SensorHealth& h = core_.health[index(id)];
      h.last_invalid = true;
      ++h.rejected_invalid;
      return rejected(UpdateStatus::rejected_invalid, why, measurement_dof(id));
    }
    if (!core_.initialized) return apply(s);  // nothing to rewind before the first fix
    if (t >= core_.t_s) {
      if (t - core_.t_s > options_.max_time_gap_s) {
        ++core_.health[index(id)].rejected_invalid;
        return rejected(UpdateStatus::rejected_invalid,
                        "timestamp is more than max_time_gap_s ahead of the filter", measurement_dof(id));
      }
      history_push_back(s);
      const UpdateResult<double> r = apply(s);
      prune();
      return r;
    }
    // Out of sequence.
    if (t < core_.t_s - options_.oosm_horizon_s) return stale(id, "older than oosm_horizon_s");
    std::size_t i = 0;
    {
      // First entry later than t (equal times keep their arrival order).
      std::size_t lo = 0, hi = size_;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (sample_time(entry(mid).sample) <= t) lo = mid + 1; else hi = mid;
      }
      i = lo;
    }
    if (size_ == 0 || (i == 0 && entry(0).before.t_s > t))
      return stale(id, "older than the buffered history (initialisation or history_capacity)");
    if (size_ == history_.size()) {
      // Full: drop the oldest entry to make room (shrinks the effective horizon).
      if (i == 0) return stale(id, "history_capacity exhausted");
      pop_front();
      --i;
    }
    core_ = entry(i).before;
    insert(i, s);
    UpdateResult<double> r = apply(s);
    for (std::size_t j = i + 1; j < size_; ++j) {
      entry(j).before = core_;
      (void)apply(entry(j).sample);
    }
    r.replayed = static_cast<int>(size_ - i - 1);
    return r;
  }

  UpdateResult<double> process(const GnssPositionSample& s) noexcept { return process(SensorSample(s)); }
  UpdateResult<double> process(const GnssHeadingSample& s) noexcept { return process(SensorSample(s)); }
  UpdateResult<double> process(const GnssVelocitySample& s) noexcept { return process(SensorSample(s)); }
  UpdateResult<double> process(const ImuAccelSample& s) noexcept { return process(SensorSample(s)); }
  UpdateResult<double> process(const ImuYawRateSample& s) noexcept { return process(SensorSample(s)); }
  UpdateResult<double> process(const GssSample& s) noexcept { return process(SensorSample(s)); }
  UpdateResult<double> process(const SteeringSample& s) noexcept { return process(SensorSample(s)); }
  /// Type-erased input; an unknown sensor id is rejected_invalid.
  UpdateResult<double> process(const RawSample& raw) noexcept {
    SensorSample s;
    if (!to_sample(raw, s)) return rejected(UpdateStatus::rejected_invalid, "unknown sensor id", 0);
    return process(s);
  }

  /// State at the time of the newest processed sample.
  VehicleEstimate estimate() const noexcept {
    VehicleEstimate e;
    e.initialized = core_.initialized;
    e.t_s = core_.t_s;
    e.x = core_.ekf.x();
    e.P = core_.ekf.P();
    e.mode = core_.mode;
    e.kinematic_model = use_kinematic(core_, core_.t_s);
    return e;
  }

  /// Predicts the estimate forward to t_s >= time_s() without changing the
  /// filter (e.g. to the control tick). False when not initialised or t_s is
  /// out of [time_s(), time_s() + max_time_gap_s].
  bool extrapolate(double t_s, VehicleEstimate& out) const noexcept {
    if (!core_.initialized || !(t_s >= core_.t_s) || t_s - core_.t_s > options_.max_time_gap_s) return false;
    Core c = core_;
    predict(c, t_s);
    out = VehicleEstimate{};
    out.initialized = true;
    out.t_s = t_s;
    out.x = c.ekf.x();
    out.P = c.ekf.P();
    out.mode = c.mode;
    out.kinematic_model = use_kinematic(c, t_s);
    return true;
  }

  bool initialized() const noexcept { return core_.initialized; }
  double time_s() const noexcept { return core_.t_s; }
  FallbackMode mode() const noexcept { return core_.mode; }
  std::uint32_t mode_switches() const noexcept { return core_.mode_switches; }
  /// State resets to the GNSS after persistent gate rejections (options.gnss_reset_after_s).
  std::uint32_t gnss_resets() const noexcept { return core_.gnss_resets; }
  double last_mode_switch_t_s() const noexcept { return core_.last_mode_switch_t_s; }
  /// Filter time spent in each mode since initialisation [s].
  double time_in_mode_s(FallbackMode m) const noexcept {
    const int i = static_cast<int>(m);
    return (i >= 0 && i < kFallbackModeCount) ? core_.time_in_mode_s[static_cast<std::size_t>(i)] : 0.0;
  }
  /// Health of one sensor, nullptr for an unknown id.
  const SensorHealth* health(SensorId id) const noexcept {
    return is_known(id) ? &core_.health[index(id)] : nullptr;
  }
  /// Chi-square threshold used for a sensor (+inf when its gate is disabled).
  double gate(SensorId id) const noexcept {
    return is_known(id) ? gate_[index(id)] : std::numeric_limits<double>::quiet_NaN();
  }
  const Filter& filter() const noexcept { return core_.ekf; }
  const VehicleEkfOptions& options() const noexcept { return options_; }
  /// Samples currently kept for out-of-sequence re-processing.
  std::size_t buffered() const noexcept { return size_; }

 private:
  // Everything that changes while processing: the unit of rewinding.
  struct Core {
    Filter ekf{};
    bool initialized = false;
    double t_s = -std::numeric_limits<double>::infinity();
    FallbackMode mode = FallbackMode::all_sensors;
    std::array<SensorHealth, kSensorCount> health{};
    std::array<double, kFallbackModeCount> time_in_mode_s{};
    std::uint32_t mode_switches = 0;
    std::uint32_t gnss_resets = 0;
    double last_mode_switch_t_s = 0.0;
    double steer_rad = 0.0;
    // Heading-jump detection: previous heading sample.
    bool has_last_heading = false;
    double last_heading_rad = 0.0;
    double last_heading_t_s = 0.0;
    // Stuck-GSS detection: IMU-integrated speed change vs a constant GSS value.
    bool has_last_imu = false;
    double last_imu_t_s = 0.0;
    double imu_dv_mps = 0.0;
    bool has_gss_ref = false;
    double gss_ref_vx_mps = 0.0;
    double gss_ref_dv_mps = 0.0;
  };
  struct Entry {
    SensorSample sample{};
    Core before{};  // the filter just before `sample` was applied
  };

  static constexpr std::size_t index(SensorId id) noexcept { return static_cast<std::size_t>(id); }
  static UpdateResult<double> rejected(UpdateStatus s, const char* why, int dof) noexcept {
    UpdateResult<double> r;
    r.status = s;
    r.reason = why;
    r.dof = dof;
    return r;
  }
  UpdateResult<double> stale(SensorId id, const char* why) noexcept {
    ++core_.health[index(id)].rejected_stale;
    return rejected(UpdateStatus::rejected_stale, why, measurement_dof(id));
  }

  void start(const State& x, const Covariance& P, double t_s) noexcept {
    const std::array<SensorHealth, kSensorCount> health = core_.health;  // keep the counters
    const double steer = core_.steer_rad;
    core_ = Core{};
    core_.health = health;
    core_.steer_rad = steer;
    (void)core_.ekf.reset(x, P);
    core_.initialized = true;
    core_.t_s = t_s;
    size_ = 0;
    head_ = 0;
  }

  bool available(const Core& c, SensorId id, double t) const noexcept {
    return t - c.health[index(id)].last_accepted_t_s <= options_.timeout_s[index(id)];
  }
  bool use_kinematic(const Core& c, double t) const noexcept {
    return c.mode == FallbackMode::gnss_and_gss_lost && available(c, SensorId::steering, t) &&
           std::abs(c.ekf.x()[kRbVx]) < options_.kinematic_max_speed_mps;
  }
  void update_mode(Core& c, double t) const noexcept {
    for (int i = 0; i < kSensorCount; ++i)
      c.health[static_cast<std::size_t>(i)].available = available(c, static_cast<SensorId>(i), t);
    const bool gnss = c.health[index(SensorId::gnss_position)].available;
    const bool gss = c.health[index(SensorId::gss)].available && !c.health[index(SensorId::gss)].stuck;
    const FallbackMode m = gnss ? (gss ? FallbackMode::all_sensors : FallbackMode::gss_lost)
                                : (gss ? FallbackMode::gnss_lost : FallbackMode::gnss_and_gss_lost);
    if (m != c.mode) {
      c.mode = m;
      ++c.mode_switches;
      c.last_mode_switch_t_s = t;
    }
  }

  /// Moves c to time t with the process model of its mode.
  void predict(Core& c, double t) const noexcept {
    const double dt = t - c.t_s;
    if (!(dt > 0.0)) return;
    update_mode(c, t);
    c.time_in_mode_s[static_cast<std::size_t>(c.mode)] += dt;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / options_.max_predict_step_s - 1e-9)));
    const double h = dt / n;
    const bool kin = use_kinematic(c, t);
    const Covariance Q = ((kin ? q_kinematic_ : q_rigid_) * h).asDiagonal();
    for (int k = 0; k < n; ++k) {
      if (kin) {
        const Discretized<KinematicFallbackProcess> f{{c.steer_rad, options_.lr_m, options_.wheelbase_m,
                                                       options_.kinematic_relaxation_s}};
        (void)c.ekf.predict(f, h, Q);
      } else {
        (void)c.ekf.predict(RigidBodyStep{}, h, Q);  // = Discretized<RigidBodyProcess>, structured
      }
      c.ekf.mutable_x()[kRbYaw] = wrap_angle(c.ekf.x()[kRbYaw]);
    }
    c.t_s = t;
  }

  template <typename Model, int M>
  UpdateResult<double> fuse(const Model& h, const Eigen::Matrix<double, M, 1>& z,
                            const Eigen::Matrix<double, M, M>& R, SensorId id, double t) noexcept {
    UpdateResult<double> r = core_.ekf.update(h, z, R, gate_[index(id)]);
    if (r.status == UpdateStatus::rejected_gate && options_.gnss_reset_after_s > 0.0 &&
        (id == SensorId::gnss_position || id == SensorId::gnss_heading || id == SensorId::gnss_velocity) &&
        t - core_.health[index(id)].last_accepted_t_s > options_.gnss_reset_after_s) {
      // Persistent disagreement with an absolute sensor: trust the sensor
      // (PX4 EKF2 style reset). The block of P is replaced by R, its
      // correlations with the rest of the state are dropped.
      State x = core_.ekf.x();
      Covariance P = core_.ekf.P();
      constexpr int first = (M == 1) ? kRbYaw : -1;
      const int i0 = first >= 0 ? first : (id == SensorId::gnss_position ? kRbX : kRbVx);
      for (int i = 0; i < M; ++i) {
        x[i0 + i] = z[i];
        P.row(i0 + i).setZero();
        P.col(i0 + i).setZero();
      }
      P.template block<M, M>(i0, i0) = R;
      if (core_.ekf.reset(x, P)) {
        r.status = UpdateStatus::accepted;
        r.reason = "state reset to the GNSS after persistent gate rejections";
        ++core_.gnss_resets;
      }
    }
    core_.ekf.mutable_x()[kRbYaw] = wrap_angle(core_.ekf.x()[kRbYaw]);
    return r;
  }

  UpdateResult<double> initialize_from_fix(const GnssPositionSample& g) noexcept {
    State x = State::Zero();
    x.head<2>() = g.position_m;
    Covariance P = Covariance::Zero();
    P.topLeftCorner<2, 2>() = g.cov_m2;
    const double sv = options_.init_speed_std_mps, sa = options_.init_accel_std_mps2;
    P(kRbYaw, kRbYaw) = options_.init_yaw_std_rad * options_.init_yaw_std_rad;
    P(kRbVx, kRbVx) = P(kRbVy, kRbVy) = sv * sv;
    P(kRbYawRate, kRbYawRate) = options_.init_yaw_rate_std_radps * options_.init_yaw_rate_std_radps;
    P(kRbAx, kRbAx) = P(kRbAy, kRbAy) = sa * sa;
    start(x, P, g.t_s);
    UpdateResult<double> r;
    r.status = UpdateStatus::accepted;
    r.dof = 2;
    r.gate = gate_[index(SensorId::gnss_position)];
    return r;
  }

  /// Applies one sample at t >= core_.t_s to core_.
  UpdateResult<double> apply(const SensorSample& s) noexcept {
    const SensorId id = sample_sensor(s);
    const double t = sample_time(s);
    UpdateResult<double> r;
    if (!core_.initialized) {
      if (id == SensorId::gnss_position) {
        r = initialize_from_fix(std::get<GnssPositionSample>(s));
      } else if (id == SensorId::steering) {
        core_.steer_rad = std::get<SteeringSample>(s).steer_rad;
        r = rejected(UpdateStatus::buffered, "", 1);
      } else {
        r = rejected(UpdateStatus::rejected_uninitialized, "waiting for a GNSS fix or initialize()", measurement_dof(id));
      }
      book(id, r, t);
      return r;
    }
    predict(core_, t);
    switch (id) {
      case SensorId::gnss_position: {
        const auto& v = std::get<GnssPositionSample>(s);
        r = fuse(GnssPositionModel{}, v.position_m, v.cov_m2, id, t);
        break;
      }
      case SensorId::gnss_heading: r = apply_heading(std::get<GnssHeadingSample>(s), t); break;
      case SensorId::gnss_velocity: {
        const auto& v = std::get<GnssVelocitySample>(s);
        r = fuse(GnssVelocityModel{}, v.velocity_mps, v.cov_m2ps2, id, t);
        break;
      }
      case SensorId::imu_accel: {
        const auto& v = std::get<ImuAccelSample>(s);
        if (core_.has_last_imu && t - core_.last_imu_t_s <= options_.timeout_s[index(id)])
          core_.imu_dv_mps += v.accel_mps2[0] * (t - core_.last_imu_t_s);
        core_.has_last_imu = true;
        core_.last_imu_t_s = t;
        r = fuse(ImuAccelModel{}, v.accel_mps2, v.cov_m2ps4, id, t);
        break;
      }
      case SensorId::imu_yaw_rate: {
        const auto& v = std::get<ImuYawRateSample>(s);
        r = fuse(ImuYawRateModel{}, Eigen::Matrix<double, 1, 1>(v.yaw_rate_radps),
                 Eigen::Matrix<double, 1, 1>(v.var_rad2ps2), id, t);
        break;
      }
      case SensorId::gss: r = apply_gss(std::get<GssSample>(s), t); break;
      case SensorId::steering: {
        core_.steer_rad = std::get<SteeringSample>(s).steer_rad;
        r = rejected(UpdateStatus::buffered, "", 1);
        break;
      }
    }
    book(id, r, t);
    update_mode(core_, t);
    return r;
  }

  // GNSS heading, unless it changed since the previous heading sample by more than the
  // estimated yaw rate explains (heading_jump_rad): a jump the car's rotation cannot make.
  UpdateResult<double> apply_heading(const GnssHeadingSample& v, double t) noexcept {
    const SensorId id = SensorId::gnss_heading;
    bool jump = false;
    if (core_.has_last_heading && t - core_.last_heading_t_s <= options_.timeout_s[index(id)]) {
      const double expected = core_.ekf.x()[kRbYawRate] * (t - core_.last_heading_t_s);
      jump = std::abs(angle_diff(v.yaw_rad, core_.last_heading_rad) - expected) > options_.heading_jump_rad;
    }
    core_.has_last_heading = true;
    core_.last_heading_rad = v.yaw_rad;
    core_.last_heading_t_s = t;
    core_.health[index(id)].heading_jump = jump;
    if (jump) return rejected(UpdateStatus::rejected_unhealthy, "GNSS heading jumped against the yaw rate", 1);
    return fuse(GnssHeadingModel{}, Eigen::Matrix<double, 1, 1>(v.yaw_rad), Eigen::Matrix<double, 1, 1>(v.var_rad2),
                id, t);
  }

  // GSS velocity, unless its value stays constant while the IMU integrates a speed change
  // of more than gss_stuck_delta_v_mps: the car's speed changed, so the sensor is stuck.
  UpdateResult<double> apply_gss(const GssSample& v, double t) noexcept {
    const SensorId id = SensorId::gss;
    SensorHealth& h = core_.health[index(id)];
    if (!core_.has_gss_ref || std::abs(v.velocity_mps[0] - core_.gss_ref_vx_mps) > options_.gss_stuck_tolerance_mps) {
      core_.has_gss_ref = true;
      core_.gss_ref_vx_mps = v.velocity_mps[0];
      core_.gss_ref_dv_mps = core_.imu_dv_mps;
      h.stuck = false;
    } else if (std::abs(core_.imu_dv_mps - core_.gss_ref_dv_mps) > options_.gss_stuck_delta_v_mps) {
      h.stuck = true;
    }
    if (h.stuck) return rejected(UpdateStatus::rejected_unhealthy, "GSS value stuck while the IMU measures a speed change", 2);
    return fuse(GssVelocityModel{options_.gss_x_m, options_.gss_y_m}, v.velocity_mps, v.cov_m2ps2, id, t);
  }

  void book(SensorId id, const UpdateResult<double>& r, double t) noexcept {
    record_update(core_.health[index(id)], r.status, t);
  }

  // --- history ring buffer (storage allocated once in the constructor) ---
  Entry& entry(std::size_t i) noexcept { return history_[(head_ + i) % history_.size()]; }
  void pop_front() noexcept {
    head_ = (head_ + 1) % history_.size();
    --size_;
  }
  void history_push_back(const SensorSample& s) noexcept {
    if (size_ == history_.size()) pop_front();
    Entry& e = entry(size_);
    e.sample = s;
    e.before = core_;
    ++size_;
  }
  /// Inserts s at position i (< size_, not full); `before` is filled by the caller's replay.
  void insert(std::size_t i, const SensorSample& s) noexcept {
    ++size_;
    for (std::size_t j = size_ - 1; j > i; --j) entry(j) = entry(j - 1);
    entry(i).sample = s;
    entry(i).before = core_;
  }
  void prune() noexcept {
    while (size_ > 1 && sample_time(entry(0).sample) < core_.t_s - options_.oosm_horizon_s) pop_front();
  }

  VehicleEkfOptions options_;
  std::array<double, kSensorCount> gate_{};
  Eigen::Matrix<double, 8, 1> q_rigid_;
  Eigen::Matrix<double, 8, 1> q_kinematic_;
  Core core_{};
  std::vector<Entry> history_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace fsd::estimation
