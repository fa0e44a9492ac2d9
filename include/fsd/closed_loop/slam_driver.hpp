// SPDX-License-Identifier: MIT
#pragma once
// Glue between the simulator, the vehicle EKF and FastSLAM (fsd::slam never includes
// fsd::sim). Wraps any driver
// like EstimatingDriver does, feeds the EKF's v_x, v_y, r and the simulated
// cone detections to FastSLAM, applies the GNSS pose weights w_p when GNSS is
// used, freezes the map after lap 1 (localisation mode) and accumulates the
// pose and map errors against the ground truth.
//
// Timing: detections refer to their capture time t_s (perception latency), so
// the filter is kept at the time of the last detection and advanced, with the
// velocity samples stored per control step, exactly to the next detection's
// t_s (and to every GNSS reading's t_s on the way, where w_p is applied).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fsd/slam/fast_slam.hpp"
#include "fsd/sim/cone_contact.hpp"
#include "fsd/closed_loop/estimating_driver.hpp"

namespace fsd::closed_loop {

struct SimSlamOptions {
  slam::FastSlamOptions filter{};
  bool use_gnss_pose = true;       ///< paper: w_p from the GNSS pose when it is valid
  double freeze_after_m = 0.0;     ///< driven distance after which the map is frozen (0: never)
  double skip_first_s = 0.5;       ///< errors are not sampled before this
  double match_radius_m = 1.0;     ///< a mapped cone within this of a true cone maps it
};

/// Map quality of the best particle against the true cones.
struct SlamMapErrors {
  std::size_t mapped = 0, duplicates = 0, missed = 0, false_cones = 0;
  double rmse_m = 0.0;
};

struct SlamErrors {
  std::vector<double> pose_errors_mapping_m, pose_errors_localisation_m;
  std::size_t associations = 0, mis_associations = 0, updates = 0, resamples = 0, resets = 0, kidnap_alarms = 0;
  bool frozen = false;
  SlamMapErrors map_at_freeze{}, map_final{};

  static double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  }
  std::vector<double> all_pose_errors() const {
    std::vector<double> a = pose_errors_mapping_m;
    a.insert(a.end(), pose_errors_localisation_m.begin(), pose_errors_localisation_m.end());
    return a;
  }
  double mis_association_rate() const {
    return associations ? static_cast<double>(mis_associations) / static_cast<double>(associations) : 0.0;
  }
};

/// Compares a map with the world's cones (the track's true cones). `truth_of`, when
/// given, receives per mapped cone the index of its true cone (-1: a false cone).
inline SlamMapErrors score_map(const std::vector<Coned>& map, const std::vector<sim::WorldCone>& truth,
                               double radius_m, std::vector<int>* truth_of = nullptr) {
  SlamMapErrors e;
  e.mapped = map.size();
  if (truth_of) truth_of->assign(map.size(), -1);
  std::vector<int> hits(truth.size(), 0);
  double se = 0.0;
  std::size_t n = 0;
  for (const auto& c : map) {
    double best = radius_m;
    std::size_t bi = truth.size();
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double d = (truth[i].position - c.position).norm();
      if (d < best) best = d, bi = i;
    }
    if (bi == truth.size()) {
      ++e.false_cones;
      continue;
    }
    ++hits[bi];
    if (truth_of) (*truth_of)[static_cast<std::size_t>(&c - map.data())] = static_cast<int>(bi);
    se += best * best;
    ++n;
  }
  // Duplicates: more than one mapped cone for one true cone (two mapped cones
  // closer than radius_m, 1 m in the issue, unless two true cones are that
  // close too, as the big orange pairs at the timekeeping line).
  for (int h : hits) {
    e.missed += h == 0 ? 1 : 0;
    e.duplicates += h > 1 ? static_cast<std::size_t>(h - 1) : 0;
  }
  e.rmse_m = n ? std::sqrt(se / static_cast<double>(n)) : 0.0;
  return e;
}

template <typename Inner>
class SlamDriver {
 public:
  SlamDriver(Inner& inner, const Track& track, const sim::SensorSuiteOptions& sensors,
             const SimSlamOptions& options = {}, const estimation::VehicleEkfOptions& ekf_options = {},
             bool steer_on_estimate = true)
      : est_(inner, sensors, ekf_options, steer_on_estimate), o_(options), slam_(make_filter(options.filter)),
        truth_cones_(sim::world_cones(track)) {
    slam_.reserve_map(2 * truth_cones_.size() + 64);
  }

  sim::VehicleCommand step(const sim::DriverInput& in) {
    const sim::VehicleCommand cmd = est_.step(in);
    truth_.push_back({in.t_s, in.truth.pose});
    while (truth_.size() > 200) truth_.pop_front();
    estimation::VehicleEstimate e;
    if (!est_.ekf().extrapolate(in.t_s, e) || !e.initialized) return cmd;
    if (!started_) {
      // The car waits on the start line: the map's frame is the world's, the
      // first pose the EKF's (from the first GNSS fix).
      (void)slam_.reset(e.pose());
      t_slam_ = in.t_s;
      started_ = true;
    }
    vel_.push_back({in.t_s, e.vx_mps(), e.vy_mps(), e.yaw_rate_radps()});
    distance_m_ += std::hypot(e.vx_mps(), e.vy_mps()) * (in.t_s - last_t_);
    last_t_ = in.t_s;
    if (in.sensors) {
      if (o_.use_gnss_pose)
        for (const auto& g : in.sensors->gnss) gnss_.push_back(g);
      for (const auto& d : in.sensors->cones) on_detection(d);
    }
    if (!errors_.frozen && o_.freeze_after_m > 0.0 && distance_m_ >= o_.freeze_after_m) freeze();
    return cmd;
  }
  void request_stop() { est_.request_stop(); }

  /// Freezes the map (the mission's end-of-lap-1 signal).
  void freeze() {
    errors_.map_at_freeze = current_map_errors();
    slam_.freeze_map();
    errors_.frozen = true;
  }

  SlamMapErrors current_map_errors() const {
    std::vector<Coned> map;
    slam_.copy_best_map(map);
    return score_map(map, truth_cones_, o_.match_radius_m);
  }
  /// Final figures (scores the final map).
  const SlamErrors& finish() {
    errors_.map_final = current_map_errors();
    if (!errors_.frozen) errors_.map_at_freeze = errors_.map_final;
    return errors_;
  }
  const SlamErrors& errors() const noexcept { return errors_; }
  const slam::FastSlam& slam() const noexcept { return slam_; }
  const EstimatingDriver<Inner>& estimator() const noexcept { return est_; }
  const std::vector<sim::WorldCone>& truth_cones() const noexcept { return truth_cones_; }

 private:
  struct Vel {
    double t, vx, vy, r;
  };
  /// The glue's callers pass options they built (fsd-sim, the closed-loop tests): invalid
  /// ones are a programming error of theirs, thrown rather than run with other values.
  static slam::FastSlam make_filter(const slam::FastSlamOptions& o) {
    auto f = slam::FastSlam::create(o);
    if (!f) throw std::invalid_argument(f.error().message());
    return std::move(f).value();
  }
  struct TruthAt {
    double t;
    Pose2d pose;
  };

  void advance_to(double t_target) {
    while (t_slam_ < t_target - 1e-9) {
      double t_next = t_target;
      if (!gnss_.empty() && gnss_.front().t_s > t_slam_ && gnss_.front().t_s < t_next) t_next = gnss_.front().t_s;
      // Velocity in effect: the first control sample at or after t_slam_.
      while (vel_.size() > 1 && vel_[1].t <= t_slam_ + 1e-9) vel_.pop_front();
      const Vel& v = vel_.size() > 1 ? vel_[1] : vel_.front();
      if (vel_.size() > 1 && vel_[1].t < t_next) t_next = std::max(vel_[1].t, t_slam_ + 1e-6);
      (void)slam_.predict(t_next - t_slam_, v.vx, v.vy, v.r);
      t_slam_ = t_next;
      while (!gnss_.empty() && gnss_.front().t_s <= t_slam_ + 1e-9) {
        const auto& g = gnss_.front();
        if (std::abs(g.t_s - t_slam_) < 1e-6 && g.position_sigma_m > 0.0 && g.yaw_sigma_rad > 0.0)
          (void)slam_.update_gnss(Pose2d{g.position_m.x(), g.position_m.y(), g.yaw_rad}, g.position_sigma_m,
                                  g.yaw_sigma_rad);
        gnss_.pop_front();
      }
    }
  }

  void on_detection(const sim::ConeDetection& d) {
    if (d.t_s < t_slam_) return;  // out of order: the filter does not go back
    advance_to(d.t_s);
    obs_.clear();
    for (const auto& c : d.cones) obs_.push_back({c.position_m, c.covariance_m2, c.color});
    const auto r = slam_.update(obs_);
    ++errors_.updates;
    errors_.resamples += r.resampled ? 1 : 0;
    errors_.resets += r.weights_reset ? 1 : 0;
    errors_.kidnap_alarms += r.kidnap_alarm ? 1 : 0;
    score_associations(d);
    if (d.t_s < o_.skip_first_s) return;
    // Truth at the capture time (control-step samples, nearest).
    const TruthAt* best = nullptr;
    for (const auto& t : truth_)
      if (!best || std::abs(t.t - d.t_s) < std::abs(best->t - d.t_s)) best = &t;
    if (!best || std::abs(best->t - d.t_s) > 0.006) return;
    const Pose2d p = slam_.best_pose();
    const double err = std::hypot(p.x - best->pose.x, p.y - best->pose.y);
    (errors_.frozen ? errors_.pose_errors_localisation_m : errors_.pose_errors_mapping_m).push_back(err);
  }

  void score_associations(const sim::ConeDetection& d) {
    const auto a = slam_.best_associations();
    const std::uint32_t upd = slam_.update_count();
    std::vector<int>& truths = birth_truth_[upd];
    truths.assign(std::min(d.cones.size(), a.size()), -1);
    for (std::size_t j = 0; j < truths.size(); ++j) {
      truths[j] = d.cones[j].true_index;
      if (a[j] == slam::FastSlam::kNoAssociation || a[j] == slam::FastSlam::birth_tag(upd, j)) continue;
      if (a[j] & slam::kSeededTag) continue;
      const auto it = birth_truth_.find(a[j] / slam::FastSlam::kMaxObservations);
      const std::size_t bj = a[j] % slam::FastSlam::kMaxObservations;
      if (it == birth_truth_.end() || bj >= it->second.size()) continue;
      if (d.cones[j].true_index < 0 || it->second[bj] < 0) continue;  // false positives are judged by the map
      ++errors_.associations;
      if (it->second[bj] != d.cones[j].true_index) ++errors_.mis_associations;
    }
  }

  EstimatingDriver<Inner> est_;
  SimSlamOptions o_;
  slam::FastSlam slam_;
  std::vector<sim::WorldCone> truth_cones_;
  std::deque<Vel> vel_;
  std::deque<TruthAt> truth_;
  std::deque<sim::GnssReading> gnss_;
  std::vector<slam::ConeObservation> obs_;
  std::map<std::uint32_t, std::vector<int>> birth_truth_;
  SlamErrors errors_;
  double t_slam_ = 0.0, last_t_ = 0.0, distance_m_ = 0.0;
  bool started_ = false;
};

}  // namespace fsd::closed_loop
