// SPDX-License-Identifier: MIT
#include "fsd/car/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "fsd/car/config_builder.hpp"
#include "fsd/car/config_schema.hpp"

namespace fsd::car {
namespace {

using namespace detail;  // the schema builder and its scalar helpers (config_builder.hpp)

// ---------------------------------------------------------------------------------------
// The key tree, module by module.

void describe(Builder& b, TireCoefficients& t) {
  FSD_CONFIG_OPT(b, t, B, "stiffness factor");
  FSD_CONFIG_OPT(b, t, C, "shape factor");
  FSD_CONFIG_OPT(b, t, D, "peak factor (peak lateral force / normal load at mu = 1)");
  FSD_CONFIG_OPT(b, t, E, "curvature factor (<= 1)");
}

}  // namespace

void describe(ConfigBuilder& b, VehicleParams& v) {
  FSD_CONFIG_OPT(b, v, mass_kg, "mass with driver kit and autonomous system [kg]");
  FSD_CONFIG_OPT(b, v, yaw_inertia_kgm2, "yaw moment of inertia [kg m^2]");
  FSD_CONFIG_OPT(b, v, lf_m, "CG to front axle [m]");
  FSD_CONFIG_OPT(b, v, lr_m, "CG to rear axle [m]");
  FSD_CONFIG_OPT(b, v, track_width_m, "track width [m]");
  FSD_CONFIG_OPT(b, v, front_overhang_m, "front axle to front wing [m] (footprint for cone hits)");
  FSD_CONFIG_OPT(b, v, rear_overhang_m, "rear axle to the rear of the car [m]");
  FSD_CONFIG_OPT(b, v, overall_width_m, "overall width [m]");
  FSD_CONFIG_OPT(b, v, gravity_mps2, "gravitational acceleration [m/s^2]");
  b.group("tire_front", "Pacejka magic-formula coefficients of the front axle", [&] { describe(b, v.tire_front); });
  b.group("tire_rear", "Pacejka magic-formula coefficients of the rear axle", [&] { describe(b, v.tire_rear); });
  FSD_CONFIG_OPT(b, v, friction_scale, "road friction relative to the tyre data (wet ~ 0.6)");
  FSD_CONFIG_OPT(b, v, air_density_kgpm3, "air density [kg/m^3]");
  FSD_CONFIG_OPT(b, v, drag_area_m2, "drag coefficient times frontal area, Cd*A [m^2]");
  FSD_CONFIG_OPT(b, v, downforce_area_m2, "lift coefficient times area, Cl*A [m^2]");
  FSD_CONFIG_OPT(b, v, aero_balance_front, "share of the downforce on the front axle [0..1]");
  FSD_CONFIG_OPT(b, v, rolling_resistance, "rolling resistance coefficient (times normal load)");
  FSD_CONFIG_OPT(b, v, max_steer_rad, "steering angle limit at the wheels [rad]");
  FSD_CONFIG_OPT(b, v, lock_to_lock_time_s, "steering actuator: full lock to full lock [s]");
  FSD_CONFIG_OPT(b, v, steer_time_constant_s, "first-order lag of the steering column [s]");
  FSD_CONFIG_OPT(b, v, max_drive_force_N, "maximum drive force at the contact patches, all motors [N]");
  FSD_CONFIG_OPT(b, v, max_recuperation_force_N, "maximum braking force of the motors [N]");
  FSD_CONFIG_OPT(b, v, max_brake_force_N, "maximum hydraulic brake force (and EBS) [N]");
  FSD_CONFIG_OPT(b, v, max_power_W, "drivetrain power limit [W]");
  FSD_CONFIG_OPT(b, v, force_time_constant_s, "motor/brake force response, first-order lag [s]");
}

namespace {

void describe(Builder& b, SensorPosition& p, const char* what) {
  b.add("x_m", p.x_m, std::string(what) + ": x (forward) in the vehicle frame [m]");
  b.add("y_m", p.y_m, std::string(what) + ": y (left) [m]");
  b.add("z_m", p.z_m, std::string(what) + ": z (up, above the ground) [m]");
}

void describe(Builder& b, SensorExtrinsics& s) {
  b.group("imu", "inertial measurement unit", [&] {
    b.group("position", "IMU position", [&] { describe(b, s.imu.position, "IMU"); });
    FSD_CONFIG_OPT(b, s.imu, roll_rad, "IMU axes rotated about vehicle x [rad]");
    FSD_CONFIG_OPT(b, s.imu, pitch_rad, "IMU axes rotated about vehicle y [rad]");
    FSD_CONFIG_OPT(b, s.imu, yaw_rad, "IMU axes rotated about vehicle z [rad]");
  });
  b.group("gnss", "GNSS receiver antennas", [&] {
    b.group("antenna", "primary (position) antenna", [&] { describe(b, s.gnss.antenna, "primary antenna"); });
    b.group("secondary_antenna", "second antenna of the dual-antenna heading",
            [&] { describe(b, s.gnss.secondary_antenna, "secondary antenna"); });
  });
  b.group("gss", "optical ground-speed sensor", [&] {
    b.group("position", "GSS position (its velocity is measured here)", [&] { describe(b, s.gss.position, "GSS"); });
    FSD_CONFIG_OPT(b, s.gss, yaw_rad, "GSS x axis relative to vehicle x [rad]");
  });
}

void describe(Builder& b, CanConfig& c) {
  FSD_CONFIG_OPT(b, c, interface, "SocketCAN interface of the car's bus (used when log is empty)");
  FSD_CONFIG_OPT(b, c, log, "candump log to replay instead of the bus (relative to this file); empty = live bus");
  FSD_CONFIG_OPT(b, c, dbc, "the car's DBC file (relative to this file)");
  b.group("dbc_options", "how strictly the DBC is read", [&] {
    FSD_CONFIG_OPT(b, c.dbc_options, lenient,
            "load what cantools' non-strict mode loads (overlaps, signals past the end, odd lengths, "
            "standard ids above 0x7FF), each problem a warning; false: every problem is an error");
  });
  b.group("socketcan", "SocketCAN socket options", [&] {
    FSD_CONFIG_OPT(b, c.socketcan, fd_frames, "enable CAN FD frames (CAN_RAW_FD_FRAMES)");
    FSD_CONFIG_OPT(b, c.socketcan, receive_own, "receive the frames this socket sends (CAN_RAW_RECV_OWN_MSGS)");
  });
  b.group("replay", "replaying a candump log", [&] {
    FSD_CONFIG_OPT(b, c.replay, original_timing, "keep the log's timing (false: as fast as possible)");
    FSD_CONFIG_OPT(b, c.replay, speed, "time-lapse factor with original timing (2 = twice as fast)");
  }, checker(c.replay));
}

bool source_valid(const vision::FrameSourceConfig& s, std::string* why) {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (s.type == vision::FrameSourceType::device ? s.path.empty() && s.pipeline.empty() : s.path.empty())
    return fail("path must name the device, video file or image directory");
  if (s.width < 0 || s.height < 0) return fail("width and height must be >= 0 (0 = the camera's)");
  if (!(std::isfinite(s.frame_rate_hz) && s.frame_rate_hz >= 0.0)) return fail("frame_rate_hz must be finite and >= 0");
  if (!std::isfinite(s.start_time_s)) return fail("start_time_s must be finite");
  return true;
}

void describe(Builder& b, CameraConfig& c) {
  FSD_CONFIG_OPT(b, c, name, "camera name (unique; used in logs)");
  b.group("source", "where the frames come from", [&] {
    b.choice("type", c.source.type,
             {{vision::FrameSourceType::device, "device"}, {vision::FrameSourceType::video, "video"},
              {vision::FrameSourceType::images, "images"}},
             "device (V4L2 or GStreamer), video (file) or images (directory with timestamps.csv)");
    FSD_CONFIG_OPT(b, c.source, path, "device path/index, video file or image directory (files relative to this file)");
    FSD_CONFIG_OPT(b, c.source, pipeline, "device: GStreamer pipeline ending in appsink (overrides path); empty = V4L2");
    FSD_CONFIG_OPT(b, c.source, width, "device: requested image width [px], 0 = the camera's");
    FSD_CONFIG_OPT(b, c.source, height, "device: requested image height [px], 0 = the camera's");
    FSD_CONFIG_OPT(b, c.source, frame_rate_hz,
            "device: requested rate; video: time-stamp rate (0 = the file's); images: rate without timestamps.csv [Hz]");
    FSD_CONFIG_OPT(b, c.source, start_time_s, "video/images: time stamp of the first frame [s]");
  }, [&c](std::string* why) { return source_valid(c.source, why); });
  b.group("intrinsics", "pinhole intrinsics and OpenCV distortion (k1, k2, k3 radial; p1, p2 tangential)", [&] {
    auto& k = c.intrinsics;
    FSD_CONFIG_OPT(b, k, fx, "focal length x [px]");
    FSD_CONFIG_OPT(b, k, fy, "focal length y [px]");
    FSD_CONFIG_OPT(b, k, cx, "principal point x [px]");
    FSD_CONFIG_OPT(b, k, cy, "principal point y [px]");
    FSD_CONFIG_OPT(b, k, k1, "radial distortion k1");
    FSD_CONFIG_OPT(b, k, k2, "radial distortion k2");
    FSD_CONFIG_OPT(b, k, k3, "radial distortion k3");
    FSD_CONFIG_OPT(b, k, p1, "tangential distortion p1");
    FSD_CONFIG_OPT(b, k, p2, "tangential distortion p2");
    FSD_CONFIG_OPT(b, k, width, "image width [px]");
    FSD_CONFIG_OPT(b, k, height, "image height [px]");
  }, checker(c.intrinsics));
  b.group("mount", "camera pose in the vehicle frame", [&] {
    b.group("position", "entry pupil position", [&] { describe(b, c.mount.position, "camera"); });
    FSD_CONFIG_OPT(b, c.mount, yaw_rad, "optical axis left of vehicle x [rad]");
    FSD_CONFIG_OPT(b, c.mount, pitch_down_rad, "optical axis below the horizontal [rad]");
    FSD_CONFIG_OPT(b, c.mount, roll_rad, "roll about the optical axis [rad]");
  });
}

void describe(Builder& b, MissionConfig& m) {
  std::vector<std::string> kinds;
  for (mission::MissionKind k : mission::kAllMissions) kinds.emplace_back(mission::to_string(k));
  ConfigField& kind = b.field(
      "kind",
      "the mission (discipline); laps and distances below default to its rules values",
      FieldKind::choice,
      [&m](const YAML::Node& n) -> std::string {
        if (!n.IsScalar()) return "expected a mission name, got " + node_kind(n);
        auto k = mission::parse_mission(n.Scalar());
        if (!k) return k.error().message();
        m.spec.kind = *k;
        return {};
      },
      [&m] { return std::string(mission::to_string(m.spec.kind)); });
  kind.choices = kinds;
  FSD_CONFIG_OPT(b, m.spec, laps, "laps to drive (lap events; skidpad: 4)");
  FSD_CONFIG_OPT(b, m.spec, finish_distance_m, "distance to the finish line (acceleration, EBS test) [m]");
  FSD_CONFIG_OPT(b, m.spec, ebs_test_speed_mps, "EBS test: trigger the EBS at this speed [m/s]");
  FSD_CONFIG_OPT(b, m.spec, duration_s, "inspection: run time [s]");
  b.group("state_machine", "AS state machine timing (rules)", [&] {
    FSD_CONFIG_OPT(b, m.state_machine, ready_min_s, "time in AS Ready before Go is accepted [s]");
    FSD_CONFIG_OPT(b, m.state_machine, driving_hold_s, "no motion for this long after entering AS Driving [s]");
  }, checker(m.state_machine));
}

void describe(Builder& b, estimation::ProcessNoiseDensity& q) {
  FSD_CONFIG_OPT(b, q, position_m2ps, "position X, Y white-noise density [m^2/s]");
  FSD_CONFIG_OPT(b, q, yaw_rad2ps, "heading [rad^2/s]");
  FSD_CONFIG_OPT(b, q, velocity_m2ps3, "velocity vx, vy [m^2/s^3]");
  FSD_CONFIG_OPT(b, q, yaw_rate_rad2ps3, "yaw rate (random walk) [rad^2/s^3]");
  FSD_CONFIG_OPT(b, q, accel_m2ps5, "acceleration (jerk random walk) [m^2/s^5]");
}

void describe(Builder& b, estimation::VehicleEkfOptions& o) {
  b.group("rigid_body_noise", "process noise of the rigid-body model (GNSS or GSS present)",
          [&] { describe(b, o.rigid_body_noise); });
  b.group("kinematic_noise", "process noise of the kinematic fallback (GNSS and GSS lost)",
          [&] { describe(b, o.kinematic_noise); });
  b.group("gate_probability", "chi-square gate probability per sensor (1 disables the gate)", [&] {
    for (int i = 0; i < estimation::kSensorCount; ++i) {
      const std::string name(estimation::to_string(static_cast<estimation::SensorId>(i)));
      b.add(name, o.gate_probability[static_cast<std::size_t>(i)], name + " gate probability (0..1]");
    }
  });
  b.group("timeout_s", "a sensor counts as available while its last accepted sample is at most this old [s]", [&] {
    for (int i = 0; i < estimation::kSensorCount; ++i) {
      const std::string name(estimation::to_string(static_cast<estimation::SensorId>(i)));
      b.add(name, o.timeout_s[static_cast<std::size_t>(i)], name + " timeout [s]");
    }
  });
  FSD_CONFIG_OPT(b, o, oosm_horizon_s, "late samples up to this age are fused in time order [s]");
  FSD_CONFIG_OPT(b, o, history_capacity, "samples kept for re-processing (>= horizon x total sensor rate)");
  FSD_CONFIG_OPT(b, o, max_predict_step_s, "longer predictions are split into sub-steps [s]");
  FSD_CONFIG_OPT(b, o, max_time_gap_s, "a sample further ahead of the filter time is rejected [s]");
  FSD_CONFIG_OPT(b, o, gss_x_m, "GSS position x [m] (must equal sensors.gss.position.x_m)");
  FSD_CONFIG_OPT(b, o, gss_y_m, "GSS position y [m] (must equal sensors.gss.position.y_m)");
  FSD_CONFIG_OPT(b, o, gss_stuck_delta_v_mps, "GSS constant while the IMU integrates this much: stuck [m/s]");
  FSD_CONFIG_OPT(b, o, gss_stuck_tolerance_mps, "GSS changes smaller than this count as constant [m/s]");
  FSD_CONFIG_OPT(b, o, heading_jump_rad, "heading change beyond yaw rate x dt + this is a jump [rad]");
  FSD_CONFIG_OPT(b, o, gnss_reset_after_s, "GNSS rejected this long with nothing accepted: reset to it [s] (0 = never)");
  FSD_CONFIG_OPT(b, o, lr_m, "CG to rear axle for the kinematic fallback [m] (must equal vehicle.lr_m)");
  FSD_CONFIG_OPT(b, o, wheelbase_m, "wheelbase for the kinematic fallback [m] (must equal vehicle.lf_m + lr_m)");
  FSD_CONFIG_OPT(b, o, kinematic_relaxation_s, "time constant pulling vy, r onto the kinematic values [s]");
  FSD_CONFIG_OPT(b, o, kinematic_max_speed_mps, "the kinematic fallback predicts only below this speed [m/s]");
  FSD_CONFIG_OPT(b, o, init_yaw_std_rad, "heading std at a GNSS initialisation [rad]");
  FSD_CONFIG_OPT(b, o, init_speed_std_mps, "vx, vy std at a GNSS initialisation [m/s]");
  FSD_CONFIG_OPT(b, o, init_yaw_rate_std_radps, "yaw-rate std at initialisation [rad/s]");
  FSD_CONFIG_OPT(b, o, init_accel_std_mps2, "acceleration std at initialisation [m/s^2]");
  FSD_CONFIG_OPT(b, o, init_pose_position_std_m, "position std of initialize(pose) [m]");
  FSD_CONFIG_OPT(b, o, init_pose_yaw_std_rad, "heading std of initialize(pose) [rad]");
  FSD_CONFIG_OPT(b, o, init_pose_speed_std_mps, "speed std of initialize(pose) (car on the line) [m/s]");
}

/// The estimator's copies of geometry must agree with the vehicle and sensor sections.
bool estimation_valid(const FsdCarConfig& c, std::string* why) {
  if (!c.estimation.valid(why)) return false;
  const auto fail = [&](std::string m) { if (why) *why = std::move(m); return false; };
  const auto differ = [](double a, double b) { return !(std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b))); };
  if (differ(c.estimation.gss_x_m, c.sensors.gss.position.x_m) || differ(c.estimation.gss_y_m, c.sensors.gss.position.y_m))
    return fail("gss_x_m, gss_y_m (" + shortest(c.estimation.gss_x_m) + ", " + shortest(c.estimation.gss_y_m) +
                ") differ from sensors.gss.position (" + shortest(c.sensors.gss.position.x_m) + ", " +
                shortest(c.sensors.gss.position.y_m) + "); set both");
  if (differ(c.estimation.lr_m, c.vehicle.lr_m))
    return fail("lr_m (" + shortest(c.estimation.lr_m) + ") differs from vehicle.lr_m (" + shortest(c.vehicle.lr_m) + ")");
  if (differ(c.estimation.wheelbase_m, c.vehicle.wheelbase_m()))
    return fail("wheelbase_m (" + shortest(c.estimation.wheelbase_m) + ") differs from vehicle.lf_m + vehicle.lr_m (" +
                shortest(c.vehicle.wheelbase_m()) + ")");
  return true;
}

void describe(Builder& b, slam::FastSlamOptions& o) {
  FSD_CONFIG_OPT(b, o, particles, "number of particles N");
  FSD_CONFIG_OPT(b, o, position_noise_m_per_sqrt_s, "prediction: position random walk per axis at standstill [m/sqrt(s)]");
  FSD_CONFIG_OPT(b, o, position_noise_per_speed_per_sqrt_s, "added per m/s of speed [m/sqrt(s) per m/s]");
  FSD_CONFIG_OPT(b, o, yaw_noise_rad_per_sqrt_s, "prediction: heading random walk at zero yaw rate [rad/sqrt(s)]");
  FSD_CONFIG_OPT(b, o, yaw_noise_per_yaw_rate_per_sqrt_s, "added per rad/s of yaw rate [rad/sqrt(s) per rad/s]");
  FSD_CONFIG_OPT(b, o, association_radius_m, "only cones this close to the car are association candidates [m]");
  FSD_CONFIG_OPT(b, o, gate_distance_m, "Euclidean gate around an observation [m]");
  FSD_CONFIG_OPT(b, o, gate_chi2, "Mahalanobis gate (chi-square, 2 dof; 9.21 = 99 %)");
  b.choice("association", o.association,
           {{slam::AssociationMode::sample_most_likely, "sample_most_likely"},
            {slam::AssociationMode::maximum_likelihood, "maximum_likelihood"}},
           "sample_most_likely (paper: random among the most likely) or maximum_likelihood");
  FSD_CONFIG_OPT(b, o, ambiguity_chi2, "'most likely': squared distance within this of the best");
  FSD_CONFIG_OPT(b, o, min_variance_m2, "floor added to observation/landmark variances [m^2]");
  FSD_CONFIG_OPT(b, o, max_observation_sigma_m, "observations less certain than this are ignored [m]");
  FSD_CONFIG_OPT(b, o, sensor_min_range_m, "sensor region for the not-observed weights: minimum range [m]");
  FSD_CONFIG_OPT(b, o, sensor_max_range_m, "sensor region: maximum range [m]");
  FSD_CONFIG_OPT(b, o, sensor_fov_rad, "sensor region: full field of view [rad]");
  FSD_CONFIG_OPT(b, o, observation_max_range_m, "farther observations are dropped [m]");
  FSD_CONFIG_OPT(b, o, w_no, "weight: cone in sensor range not observed");
  FSD_CONFIG_OPT(b, o, w_or, "weight: matched cone predicted outside the sensor range");
  FSD_CONFIG_OPT(b, o, w_nc, "weight: new cone inserted");
  FSD_CONFIG_OPT(b, o, delete_low_quality, "delete cones seen in fewer than min_quality of their chances");
  FSD_CONFIG_OPT(b, o, min_quality, "n_seen / (n_seen + n_not_seen) below this deletes a cone [0..1]");
  FSD_CONFIG_OPT(b, o, merge_distance_m, "two cones both likely for one observation and this close are merged [m]");
  FSD_CONFIG_OPT(b, o, landmark_min_sigma_m, "landmark covariance floor [m]");
  FSD_CONFIG_OPT(b, o, resample_threshold, "resample when n_eff < this x N [0..1]");
  FSD_CONFIG_OPT(b, o, exploration_fraction, "share of particles re-spread after resampling [0..1]");
  FSD_CONFIG_OPT(b, o, exploration_position_sigma_m, "re-spread position sigma [m]");
  FSD_CONFIG_OPT(b, o, exploration_yaw_sigma_rad, "re-spread heading sigma [rad]");
  FSD_CONFIG_OPT(b, o, detect_kidnap, "localisation: detect a kidnapped pose and search globally");
  FSD_CONFIG_OPT(b, o, kidnap_match_fraction, "kidnap alarm when fewer observations than this fraction match [0..1]");
  FSD_CONFIG_OPT(b, o, kidnap_updates, "... for this many consecutive updates");
  FSD_CONFIG_OPT(b, o, kidnap_min_observations, "updates with fewer observations do not count");
  FSD_CONFIG_OPT(b, o, relocalise_radius_m, "global search radius around the current estimate [m]");
  FSD_CONFIG_OPT(b, o, prior_cone_sigma_m, "prior maps: how far a cone may stand off the handbook line/circle [m]");
  FSD_CONFIG_OPT(b, o, lane_width_noise_m_per_sqrt_s, "acceleration prior: lane-width random walk [m/sqrt(s)]");
  FSD_CONFIG_OPT(b, o, prior_outlier_distance_m, "farther from every prior line/circle: treated as a new cone [m]");
  FSD_CONFIG_OPT(b, o, seed, "random seed (deterministic runs)");
  FSD_CONFIG_OPT(b, o, cell_size_m, "shared-map grid cell [m] (>= 2 x gate_distance_m)");
}

void describe(Builder& b, planning::OneBoundaryOptions& o) {
  FSD_CONFIG_OPT(b, o, offset_m, "the path runs this far inside the row [m]");
  FSD_CONFIG_OPT(b, o, first_cone_radius_m, "the row starts at a cone this close to the car [m]");
  FSD_CONFIG_OPT(b, o, max_spacing_m, "farther cones are not the row's next cone [m]");
  FSD_CONFIG_OPT(b, o, max_turn_rad, "sharper bends end the row [rad]");
  FSD_CONFIG_OPT(b, o, first_step_max_turn_rad, "the row's first step may turn this far from the car's heading [rad]");
  FSD_CONFIG_OPT(b, o, min_clearance_m, "a path point closer than this to any cone ends the path [m]");
  FSD_CONFIG_OPT(b, o, min_cones, "shorter rows give no path");
  FSD_CONFIG_OPT(b, o, max_cones, "the row stops after this many cones");
  FSD_CONFIG_OPT(b, o, tight_row_spacing_m,
          "a tight row's cones stand closer than this: it overrides a gate path that crosses it, and it is the "
          "colour-blind fallback (<= min_gate_width_m; 0: off) [m]");
  FSD_CONFIG_OPT(b, o, tight_row_min_cones, "shorter chains are no tight row");
}

void describe(Builder& b, planning::GateTreeOptions& o) {
  FSD_CONFIG_OPT(b, o, search_radius_m, "gates costed around each node [m]");
  FSD_CONFIG_OPT(b, o, branching, "cheapest gates kept per node (1..4)");
  FSD_CONFIG_OPT(b, o, depth, "tree depth (1..4)");
  FSD_CONFIG_OPT(b, o, min_step_m, "gates closer than this to a node are ignored [m]");
  FSD_CONFIG_OPT(b, o, min_gate_width_m, "narrower cone pairs are no gate [m]");
  FSD_CONFIG_OPT(b, o, max_gate_width_m, "wider cone pairs are no gate [m]");
  FSD_CONFIG_OPT(b, o, nominal_gate_width_m, "width with zero width cost [m]");
  FSD_CONFIG_OPT(b, o, max_heading_change_rad, "sharper turns are rejected [rad]");
  FSD_CONFIG_OPT(b, o, max_passage_angle_rad, "more oblique passages are rejected [rad]");
  FSD_CONFIG_OPT(b, o, max_departure_angle_rad, "steps leaving a gate more obliquely are rejected [rad] (pi/2: off)");
  FSD_CONFIG_OPT(b, o, weight_distance, "cost per metre to the previous gate");
  FSD_CONFIG_OPT(b, o, weight_width, "cost per m^2 of width deviation");
  FSD_CONFIG_OPT(b, o, weight_heading, "cost per rad^2 of heading change");
  FSD_CONFIG_OPT(b, o, weight_passage, "cost per rad^2 of passage angle");
  FSD_CONFIG_OPT(b, o, color_correct_cost, "colour cost: blue left, yellow right");
  FSD_CONFIG_OPT(b, o, color_orange_cost, "colour cost: an orange cone with a correct or orange partner");
  FSD_CONFIG_OPT(b, o, color_uncertain_cost, "colour cost: a cone of unknown colour");
  FSD_CONFIG_OPT(b, o, color_same_cost, "colour cost: both cones the same colour, or one on the wrong side");
  FSD_CONFIG_OPT(b, o, color_inverted_cost, "colour cost: yellow left and blue right");
  FSD_CONFIG_OPT(b, o, weight_cone_in_lane, "cost per cone inside the lane piece between two gates");
  FSD_CONFIG_OPT(b, o, weight_cone_near_step, "cost per cone within step_clearance_m of a step between gates");
  FSD_CONFIG_OPT(b, o, step_clearance_m, "a step this close to a cone would touch it [m]");
  FSD_CONFIG_OPT(b, o, boundary_edge_m, "cones closer than this are neighbours in one boundary row; a step crossing them is rejected [m] (0: off)");
  FSD_CONFIG_OPT(b, o, same_color_row_edge_m, "two same-colour cones closer than this are neighbours in one row too [m] (0: off)");
  FSD_CONFIG_OPT(b, o, same_color_edge_m, "a gate of two same-colour cones at most this wide is a boundary edge [m] (0: off)");
  FSD_CONFIG_OPT(b, o, weight_boundary_crossing, "cost per boundary edge crossed (above max_gate_cost: rejected)");
  FSD_CONFIG_OPT(b, o, max_gate_cost, "costlier gates are rejected (ends the path)");
  FSD_CONFIG_OPT(b, o, dead_end_level_cost, "cost per unfilled tree level of a dead end with cones ahead (stopped inside the view)");
  FSD_CONFIG_OPT(b, o, view_end_level_cost, "cost per unfilled tree level of a dead end at the edge of the view (no cone ahead)");
  FSD_CONFIG_OPT(b, o, close_radius_m, "a gate this close to the start closes the loop [m]");
  FSD_CONFIG_OPT(b, o, min_loop_length_m, "the loop may close only after this path length [m]");
  FSD_CONFIG_OPT(b, o, closing_gates, "reaching one of the first N gates also closes the loop");
  FSD_CONFIG_OPT(b, o, min_path_gates, "shorter results are reported as too short");
  FSD_CONFIG_OPT(b, o, max_path_gates, "the search stops after this many gates");
  FSD_CONFIG_OPT(b, o, one_boundary_fallback, "with no gate path, follow the one visible boundary (its colour, or colour-blind a row of close cones, gives the side)");
  b.group("one_boundary", "the one-boundary fallback", [&] { describe(b, o.one_boundary); });
}

void describe(Builder& b, Pose2d& p, const char* what) {
  b.add("x", p.x, std::string(what) + " x in the map [m]");
  b.add("y", p.y, std::string(what) + " y in the map [m]");
  b.add("yaw", p.yaw, std::string(what) + " direction in the map [rad]");
}

void describe(Builder& b, PlanningConfig& p) {
  b.group("centerline", "centerline from the cone map (gate-tree search + spline)", [&] {
    b.group("search", "gate-tree search", [&] { describe(b, p.centerline.search); });
    FSD_CONFIG_OPT(b, p.centerline, spacing_m, "centerline point spacing [m]");
    FSD_CONFIG_OPT(b, p.centerline, spline_reparam_iterations, "arc-length refits of the spline (0..10)");
    b.choice("start", p.centerline.start,
             {{planning::StartPoseMode::track, "track"}, {planning::StartPoseMode::infer, "infer"},
              {planning::StartPoseMode::automatic, "automatic"}},
             "start pose: track (given), infer (from the big orange cones) or automatic");
  }, [&p](std::string* why) { return p.centerline.valid(why); });
  b.group("local_view", "what the planner sees of the map", [&] {
    FSD_CONFIG_OPT(b, p.local_view, range_m, "cones farther than this are not seen [m]");
    FSD_CONFIG_OPT(b, p.local_view, fov_rad, "full field of view, centred on the heading [rad]");
    FSD_CONFIG_OPT(b, p.local_view, colour_blind, "drop every colour (all unknown)");
  }, [&p](std::string* why) { return p.local_view.valid(why); });
  b.group("acceleration", "acceleration path (FS rules layout)", [&] {
    auto& a = p.acceleration;
    FSD_CONFIG_OPT(b, a, length_m, "start line to finish line [m]");
    FSD_CONFIG_OPT(b, a, start_offset_m, "the car starts this far behind the start line [m]");
    FSD_CONFIG_OPT(b, a, braking_length_m, "exit (braking) lane after the finish line [m]");
    FSD_CONFIG_OPT(b, a, spacing_m, "centerline point spacing [m]");
    b.group("origin", "start-line centre and driving direction", [&] { describe(b, a.origin, "start line"); });
  }, [&p](std::string* why) { return p.acceleration.valid(why); });
  b.group("skidpad", "skidpad path (FS rules layout)", [&] {
    auto& s = p.skidpad;
    FSD_CONFIG_OPT(b, s, circle_distance_m, "distance between the circle centres [m]");
    FSD_CONFIG_OPT(b, s, inner_diameter_m, "inner circle diameter [m]");
    FSD_CONFIG_OPT(b, s, outer_diameter_m, "outer circle diameter [m]");
    FSD_CONFIG_OPT(b, s, entry_length_m, "entry lane before the crossing point [m]");
    FSD_CONFIG_OPT(b, s, exit_length_m, "exit lane after the crossing point [m]");
    FSD_CONFIG_OPT(b, s, laps_per_side, "laps of each circle");
    FSD_CONFIG_OPT(b, s, spacing_m, "point spacing [m] (adjusted to divide a lap)");
    b.group("origin", "crossing point and entry direction", [&] { describe(b, s.origin, "crossing point"); });
  }, [&p](std::string* why) { return p.skidpad.valid(why); });
  b.group("sequencer", "progress along a mission path", [&] {
    FSD_CONFIG_OPT(b, p.sequencer, window_m, "projection searched within +- this of the last progress [m]");
  }, [&p](std::string* why) { return p.sequencer.valid(why); });
}

void describe(Builder& b, control::MpcOptions& o) {
  FSD_CONFIG_OPT(b, o, horizon, "stages H");
  FSD_CONFIG_OPT(b, o, dt_s, "stage length [s]");
  FSD_CONFIG_OPT(b, o, rk4_substeps, "RK4 steps per stage for the vehicle model");
  FSD_CONFIG_OPT(b, o, q_contour, "weight per m^2 of squared distance to the centerline");
  FSD_CONFIG_OPT(b, o, q_speed, "reward per m/s of speed");
  FSD_CONFIG_OPT(b, o, q_progress, "reward per m of progress");
  FSD_CONFIG_OPT(b, o, q_steer_rate, "weight per (rad/s)^2 of steering rate");
  FSD_CONFIG_OPT(b, o, q_force_rate, "weight per kN^2 of force change per stage");
  FSD_CONFIG_OPT(b, o, q_slack, "weight per squared slack");
  FSD_CONFIG_OPT(b, o, q_slack_linear, "exact-penalty weight per unit of slack");
  FSD_CONFIG_OPT(b, o, q_yaw_rate, "damping per (rad/s)^2 of yaw rate");
  FSD_CONFIG_OPT(b, o, lane_half_width_m, "|lateral offset| <= this + slack [m]");
  FSD_CONFIG_OPT(b, o, grip_margin, "friction-ellipse radius as a fraction of the grip");
  FSD_CONFIG_OPT(b, o, max_speed_mps, "speed limit [m/s]");
  FSD_CONFIG_OPT(b, o, planned_steer_fraction, "steering bound of the plan from stage 2, fraction of the lock");
  FSD_CONFIG_OPT(b, o, max_progress_step_m, "upper bound of the progress per stage [m]");
  FSD_CONFIG_OPT(b, o, max_force_rate_kNps, "force rate limit [kN/s]");
  b.group("blend", "kinematic/dynamic model blend", [&] {
    FSD_CONFIG_OPT(b, o.blend, kinematic_below_mps, "pure kinematic model below this speed [m/s]");
    FSD_CONFIG_OPT(b, o.blend, dynamic_above_mps, "pure dynamic model above this speed [m/s]");
  });
  FSD_CONFIG_OPT(b, o, kinematic_relaxation_s, "kinematic model: relaxation of vy, r [s]");
  FSD_CONFIG_OPT(b, o, sqp_iterations, "SQP iterations per control step (RTI: 1)");
  FSD_CONFIG_OPT(b, o, cold_start_sqp_iterations, "SQP iterations of the first solve, from the initial guess");
  FSD_CONFIG_OPT(b, o, sqp_tolerance, "stop when the step is this small (scaled units)");
  FSD_CONFIG_OPT(b, o, qp_max_iterations, "interior-point iterations per QP");
  FSD_CONFIG_OPT(b, o, qp_tolerance, "interior point: complementarity and residual tolerance");
  FSD_CONFIG_OPT(b, o, regularisation, "Hessian regularisation");
}

void describe(Builder& b, mission::RacingMpcOptions& o) {
  FSD_CONFIG_OPT(b, o, restart_after_s, "cold start after this long at a standstill without progress (0: never) [s]");
  FSD_CONFIG_OPT(b, o, restart_below_mps, "a standstill for the cold start [m/s]");
  FSD_CONFIG_OPT(b, o, stop_speed_margin_mps, "braking at the end: the speed limit this far below the speed [m/s]");
  FSD_CONFIG_OPT(b, o, lane_from_cones, "lane row from the map's cones (false: control.lane_half_width_m)");
  b.group("lane", "the lane from the cones (fsd::planning::RaceLaneOptions)", [&] {
    FSD_CONFIG_OPT(b, o.lane, cone_radius_m, "base radius of a boundary cone [m]");
    FSD_CONFIG_OPT(b, o.lane, margin_m, "kept between the car's side and a cone's base [m]");
    FSD_CONFIG_OPT(b, o.lane, max_half_width_m, "farthest a boundary is searched from the centerline [m]");
    FSD_CONFIG_OPT(b, o.lane, search_step_m, "offset step of the clearance scan [m]");
  });
}

void describe(Builder& b, ebs::SensorSpec& s, const char* what) {
  b.add("full_scale_bar", s.full_scale_bar, std::string(what) + " pressure at 4.5 V [bar]");
  b.add("noise_bar", s.noise_bar, "output noise standard deviation [bar]");
  b.add("nominal_bar", s.nominal_bar, "reading of a healthy sensor when the EBS is ready [bar]");
  b.add("zero_V", s.zero_V, "output at 0 bar [V]");
  b.add("span_V", s.span_V, "output change from 0 bar to full scale [V]");
  b.add("valid_min_V", s.valid_min_V, "below: open circuit / short to ground [V]");
  b.add("valid_max_V", s.valid_max_V, "above: short to supply [V]");
}

template <typename O>
void describe_ebs_sensors(Builder& b, O& o) {
  b.group("tank_sensor", "tank pressure sensor", [&] { describe(b, o.tank_sensor, "tank sensor:"); });
  b.group("line_sensor", "regulated line pressure sensor", [&] { describe(b, o.line_sensor, "line sensor:"); });
  b.group("brake_sensor", "hydraulic brake pressure sensor", [&] { describe(b, o.brake_sensor, "brake sensor:"); });
  FSD_CONFIG_OPT(b, o, tank_sensor_fitted, "the tank-side pneumatic sensor is fitted");
}

void describe(Builder& b, EbsConfig& e) {
  b.group("checkup", "EBS check-up sequence before AS Ready", [&] {
    auto& c = e.checkup;
    describe_ebs_sensors(b, c);
    FSD_CONFIG_OPT(b, c, period_s, "expected step period [s]");
    FSD_CONFIG_OPT(b, c, debounce_s, "a continuous condition must fail this long [s]");
    FSD_CONFIG_OPT(b, c, pressure_free_bar, "manual mode: 'no pressure' below this [bar]");
    FSD_CONFIG_OPT(b, c, vent_hold_s, "manual mode: pressure-free this long ... [s]");
    FSD_CONFIG_OPT(b, c, vent_timeout_s, "... within this time [s]");
    FSD_CONFIG_OPT(b, c, tank_min_bar, "minimum tank pressure [bar]");
    FSD_CONFIG_OPT(b, c, tank_max_bar, "maximum tank pressure [bar]");
    FSD_CONFIG_OPT(b, c, line_min_bar, "minimum regulated line pressure [bar]");
    FSD_CONFIG_OPT(b, c, line_max_bar, "maximum regulated line pressure [bar]");
    FSD_CONFIG_OPT(b, c, line_over_tank_tol_bar, "line may not read more than tank + this [bar]");
    FSD_CONFIG_OPT(b, c, brake_released_max_bar, "brake pressure while released at most [bar]");
    FSD_CONFIG_OPT(b, c, brake_applied_min_bar, "each circuit must reach this when applied [bar]");
    FSD_CONFIG_OPT(b, c, pressurise_hold_s, "pressures in band this long ... [s]");
    FSD_CONFIG_OPT(b, c, pressurise_timeout_s, "... within this time [s]");
    FSD_CONFIG_OPT(b, c, leak_test_s, "leak test duration [s]");
    FSD_CONFIG_OPT(b, c, max_drop_rate_barps, "maximum fitted pressure drop over the leak test [bar/s]");
    FSD_CONFIG_OPT(b, c, build_timeout_s, "valve command to brake_applied_min_bar at most [s]");
    FSD_CONFIG_OPT(b, c, hold_s, "front-only / rear-only hold [s]");
    FSD_CONFIG_OPT(b, c, both_hold_s, "both-circuit hold [s]");
    FSD_CONFIG_OPT(b, c, min_line_dip_bar, "the line must dip this much when the cylinder fills [bar]");
    FSD_CONFIG_OPT(b, c, recover_margin_s, "line back in band at least this long before the hold ends [s]");
    FSD_CONFIG_OPT(b, c, release_timeout_s, "brakes released within this time [s]");
  }, checker(e.checkup));
  b.group("monitor", "EBS monitor while driving", [&] {
    auto& m = e.monitor;
    describe_ebs_sensors(b, m);
    FSD_CONFIG_OPT(b, m, tank_min_bar, "minimum tank pressure (one full stop in reserve) [bar]");
    FSD_CONFIG_OPT(b, m, tank_max_bar, "maximum tank pressure [bar]");
    FSD_CONFIG_OPT(b, m, line_min_bar, "minimum line pressure [bar]");
    FSD_CONFIG_OPT(b, m, line_max_bar, "maximum line pressure [bar]");
    FSD_CONFIG_OPT(b, m, line_over_tank_tol_bar, "line may not read more than tank + this [bar]");
    FSD_CONFIG_OPT(b, m, brake_released_max_bar, "EBS brake pressure while it should be held off [bar]");
    FSD_CONFIG_OPT(b, m, debounce_s, "a violation must last this long [s]");
    FSD_CONFIG_OPT(b, m, max_sample_gap_s, "longer gaps between sensor samples trigger [s]");
  }, checker(e.monitor));
}

const Builder::Names<ConeColor>& cone_colour_names() {
  static const Builder::Names<ConeColor> names = [] {
    Builder::Names<ConeColor> n;
    for (ConeColor c : kAllConeColors) n.emplace_back(c, std::string(to_string(c)));
    return n;
  }();
  return names;
}

bool centernet_valid(const vision::CenterNetDetectorOptions& o, std::string* why) {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (o.input_width < 1 || o.input_height < 1) return fail("input_width and input_height must be >= 1");
  if (!(std::isfinite(o.scale) && o.scale > 0.0)) return fail("scale must be finite and > 0");
  if (o.output_names.size() < 3 || o.output_names.size() > 4)
    return fail("output_names must name 3 or 4 outputs (heatmap, size, offset[, keypoints])");
  return true;
}

void describe(Builder& b, PerceptionConfig& p) {
  b.choice("detector", p.detector,
           {{DetectorType::colour, std::string(to_string(DetectorType::colour))},
            {DetectorType::centernet, std::string(to_string(DetectorType::centernet))}},
           "cone detector: colour (classical segmentation) or centernet (ONNX network)");
  FSD_CONFIG_OPT(b, p, centernet_model, "detector centernet: ONNX model file (relative to this file)");
  FSD_CONFIG_OPT(b, p, keypoint_sigma_px, "keypoint sigma the cone fitter assumes (centernet: ~4 at 960x600) [px]");
  FSD_CONFIG_OPT(b, p, camera_sync_s, "frames of several cameras captured within this are one cone frame, deduplicated [s]");
  FSD_CONFIG_OPT(b, p, processing_latency_s,
          "cone frame reaches the stack at capture + this; < 0: + the measured processing time (live) [s]");
  b.group("colour_detector", "colour-segmentation detector (HSV hue ranges 0..180)", [&] {
    auto& c = p.colour_detector;
    for (auto [name, range] : {std::pair{"blue", &c.blue}, std::pair{"yellow", &c.yellow}, std::pair{"orange", &c.orange}})
      b.group(name, std::string(name) + " hue range", [&, range = range, name = name] {
        b.add("lo", range->lo, std::string(name) + " hue from");
        b.add("hi", range->hi, std::string(name) + " hue to");
      });
    FSD_CONFIG_OPT(b, c, min_saturation, "minimum saturation (0..255)");
    FSD_CONFIG_OPT(b, c, min_value, "minimum value/brightness (0..255)");
    FSD_CONFIG_OPT(b, c, min_part_area_px, "smallest colour blob [px]");
    FSD_CONFIG_OPT(b, c, min_cone_height_px, "smallest cone [px]");
    FSD_CONFIG_OPT(b, c, max_gap_rel, "max vertical gap between parts, relative to the taller part");
    FSD_CONFIG_OPT(b, c, border_margin_px, "cones touching the image border by this are dropped [px]");
  }, checker(p.colour_detector));
  b.group("centernet", "CenterNet network detector", [&] {
    auto& c = p.centernet;
    FSD_CONFIG_OPT(b, c, input_width, "network input width [px]");
    FSD_CONFIG_OPT(b, c, input_height, "network input height [px]");
    FSD_CONFIG_OPT(b, c, scale, "pixel scaling before the network");
    FSD_CONFIG_OPT(b, c, swap_rb, "BGR image -> RGB network input");
    FSD_CONFIG_OPT(b, c, output_names, "network outputs: heatmap, size, offset[, keypoints]");
    b.group("decoder", "heatmap decoding", [&] {
      auto& d = c.decoder;
      FSD_CONFIG_OPT(b, d, score_threshold, "minimum centre score [0..1]");
      FSD_CONFIG_OPT(b, d, max_detections, "at most this many detections per image");
      FSD_CONFIG_OPT(b, d, stride, "input pixels per output pixel");
      FSD_CONFIG_OPT(b, d, heatmap_is_logit, "apply a sigmoid to the heatmap first");
      b.choice_list("class_colours", d.class_colours, cone_colour_names(), "cone colour of each heatmap channel");
    }, checker(c.decoder));
  }, [&p](std::string* why) { return centernet_valid(p.centernet, why); });
  b.group("ground_plane", "RANSAC ground plane from the depth cloud", [&] {
    auto& g = p.ground_plane;
    FSD_CONFIG_OPT(b, g, max_iterations, "RANSAC hypotheses");
    FSD_CONFIG_OPT(b, g, inlier_threshold_m, "point-to-plane distance of an inlier [m]");
    FSD_CONFIG_OPT(b, g, min_inlier_fraction, "fewer inliers than this fraction: no plane (0..1]");
    FSD_CONFIG_OPT(b, g, min_points, "fewer finite points: error");
    FSD_CONFIG_OPT(b, g, score_sample_size, "hypotheses are scored on this many random points");
    FSD_CONFIG_OPT(b, g, refine_iterations, "least-squares refits");
    FSD_CONFIG_OPT(b, g, prior_normal, "expected up direction in the cloud's frame [x, y, z] (zeros: no prior)");
    FSD_CONFIG_OPT(b, g, max_tilt_rad, "allowed deviation from prior_normal [rad]");
    FSD_CONFIG_OPT(b, g, seed, "RANSAC sampling seed");
  }, checker(p.ground_plane));
  b.group("depth_cluster", "depth of a detection by clustering its box's depths", [&] {
    auto& d = p.depth_cluster;
    FSD_CONFIG_OPT(b, d, max_samples, "box pixels are subsampled to at most this many");
    FSD_CONFIG_OPT(b, d, gap_abs_m, "sorted depths further apart than gap_abs_m + gap_rel x depth split [m]");
    FSD_CONFIG_OPT(b, d, gap_rel, "relative part of the split gap");
    FSD_CONFIG_OPT(b, d, midpoint_search_radius_px, "nearest valid depth to the midpoint within this [px]");
    FSD_CONFIG_OPT(b, d, min_cluster_size, "smallest cluster");
    FSD_CONFIG_OPT(b, d, min_height_m, "with a ground-aligned camera: samples below this height are ground [m]");
  }, checker(p.depth_cluster));
  b.group("cone_fitter", "Ceres cone pose fit from keypoints and depth", [&] {
    auto& f = p.cone_fitter;
    FSD_CONFIG_OPT(b, f, depth_weight, "lambda1: (1 / relative depth sigma)^2");
    FSD_CONFIG_OPT(b, f, ground_weight, "lambda2: (1 / relative height sigma)^2");
    FSD_CONFIG_OPT(b, f, box_center_sigma, "depth-only mode: bearing sigma as a fraction of box height");
    FSD_CONFIG_OPT(b, f, max_iterations, "solver iterations");
    FSD_CONFIG_OPT(b, f, min_depth_m, "depths and fits closer than this are rejected [m]");
    FSD_CONFIG_OPT(b, f, max_depth_m, "depths and fits farther than this are rejected [m]");
  }, checker(p.cone_fitter));
  b.group("dedup", "merging the cameras' detections of one cone", [&] {
    FSD_CONFIG_OPT(b, p.dedup, gate_chi2, "chi-square gate, 2 dof (9.21 = 99 %)");
    FSD_CONFIG_OPT(b, p.dedup, require_same_colour, "a blue and a yellow cone are never merged");
    FSD_CONFIG_OPT(b, p.dedup, across_cameras_only, "one camera never sees the same cone twice");
  }, checker(p.dedup));
}

bool can_valid(const CanConfig& c, std::string* why) {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (c.dbc.empty()) return fail("dbc must name the car's DBC file");
  if (c.interface.empty() && c.log.empty()) return fail("need an interface or a log to replay");
  return true;
}

/// Camera i's name: non-empty and not taken by an earlier camera (logs and topics use it).
bool camera_name_valid(const std::vector<CameraConfig>& cams, std::size_t i, std::string* why) {
  const auto fail = [&](std::string m) { if (why) *why = std::move(m); return false; };
  if (cams[i].name.empty()) return fail("name must not be empty");
  for (std::size_t j = 0; j < i; ++j)
    if (cams[j].name == cams[i].name)
      return fail("name '" + cams[i].name + "' is already used by cameras[" + std::to_string(j) + "]");
  return true;
}

bool perception_valid(const PerceptionConfig& p, std::string* why) {
  if (p.detector == DetectorType::centernet && p.centernet_model.empty()) {
    if (why) *why = "centernet_model must name the ONNX file when detector is centernet";
    return false;
  }
  if (!(std::isfinite(p.keypoint_sigma_px) && p.keypoint_sigma_px > 0.0)) {
    if (why) *why = "keypoint_sigma_px must be finite and > 0";
    return false;
  }
  if (!(std::isfinite(p.camera_sync_s) && p.camera_sync_s >= 0.0)) {
    if (why) *why = "camera_sync_s must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(p.processing_latency_s)) {
    if (why) *why = "processing_latency_s must be finite (< 0: measured)";
    return false;
  }
  return true;
}

}  // namespace

ConfigSchema config_schema(FsdCarConfig& c) {
  Builder b;
  b.group("vehicle", "vehicle parameters (fsd::VehicleParams)", [&] { describe(b, c.vehicle); }, checker(c.vehicle));
  b.group("sensors", "sensor extrinsics in the vehicle frame (ISO 8855: x forward, y left, z up)",
          [&] { describe(b, c.sensors); });
  b.group("can", "the CAN bus", [&] { describe(b, c.can); }, [&c](std::string* why) { return can_valid(c.can, why); });
  b.group("cameras", "cameras: a list; each with its frame source, intrinsics and mount", [&] {
    for (std::size_t i = 0; i < c.cameras.size(); ++i)
      b.group("[" + std::to_string(i) + "]", "camera " + std::to_string(i), [&] { describe(b, c.cameras[i]); },
              [&c, i](std::string* why) { return camera_name_valid(c.cameras, i, why); });
  });
  b.group("mission", "the mission", [&] { describe(b, c.mission); }, [&c](std::string* why) {
    const Status s = mission::validate(c.mission.spec);
    if (!s.ok() && why) *why = s.message();
    return s.ok();
  });
  b.group("estimation", "vehicle state EKF (fsd::estimation::VehicleEkfOptions)", [&] { describe(b, c.estimation); },
          [&c](std::string* why) { return estimation_valid(c, why); });
  b.group("slam", "FastSLAM (fsd::slam::FastSlamOptions)", [&] { describe(b, c.slam); }, checker(c.slam));
  b.group("planning", "path planning (fsd::planning)", [&] { describe(b, c.planning); });
  b.group("control", "MPC (fsd::control::MpcOptions)", [&] { describe(b, c.control); }, checker(c.control));
  b.group("racing", "the MPC in the racing laps (fsd::mission::RacingMpcOptions)", [&] { describe(b, c.racing); },
          checker(c.racing));
  b.group("ebs", "emergency brake system supervision (fsd::ebs)", [&] { describe(b, c.ebs); });
  b.group("perception", "cone perception (fsd::perception, fsd::vision)", [&] { describe(b, c.perception); },
          [&c](std::string* why) { return perception_valid(c.perception, why); });
  // "cameras" + "." + "[0]" -> "cameras[0]": list items have no dot.
  for (ConfigGroup& g : b.schema.groups) {
    const std::size_t at = g.path.find(".[");
    if (at != std::string::npos) g.path.erase(at, 1);
  }
  for (ConfigField& f : b.schema.fields) {
    const std::size_t at = f.path.find(".[");
    if (at != std::string::npos) f.path.erase(at, 1);
  }
  return std::move(b.schema);
}

// ---------------------------------------------------------------------------------------
// Loading.

namespace {

std::string location(std::string_view name, const YAML::Mark& m) {
  if (m.is_null()) return std::string(name);
  return std::string(name) + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

class Loader {
 public:
  Loader(ConfigSchema& schema, std::string_view name) : schema_(schema), name_(name) {
    for (std::size_t i = 0; i < schema_.groups.size(); ++i) group_at_[schema_.groups[i].path] = i;
    for (std::size_t i = 0; i < schema_.fields.size(); ++i) field_at_[schema_.fields[i].path] = i;
  }

  Status walk(const YAML::Node& node, const std::string& prefix) {
    if (node.IsNull()) return Status::ok_status();  // "control:" with everything commented out
    if (!node.IsMap())
      return error(StatusCode::parse_error, node.Mark(), prefix.empty() ? "the file" : prefix,
                   "expected a mapping, got " + node_kind(node));
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        return error(StatusCode::parse_error, kv.first.Mark(), prefix.empty() ? "the file" : prefix,
                     "keys must be plain names");
      const std::string key = kv.first.Scalar();
      const std::string path = join_path(prefix, key);
      if (!seen.insert(key).second) return error(StatusCode::parse_error, kv.first.Mark(), path, "duplicate key");
      if (path == "cameras" && group_at_.count("cameras")) {
        if (Status s = walk_cameras(kv.second); !s.ok()) return s;
      } else if (group_at_.count(path)) {
        marks_[path] = kv.first.Mark();
        if (Status s = walk(kv.second, path); !s.ok()) return s;
      } else if (const auto f = field_at_.find(path); f != field_at_.end()) {
        marks_[path] = kv.first.Mark();
        const std::string what = schema_.fields[f->second].read(kv.second);
        if (!what.empty()) {
          // A missing value's mark is wherever the parser went next: point at the key then.
          const YAML::Mark m = kv.second.IsNull() || kv.second.Mark().is_null() ? kv.first.Mark() : kv.second.Mark();
          return error(StatusCode::parse_error, m, path, what);
        }
      } else {
        return error(StatusCode::parse_error, kv.first.Mark(), path, "unknown key" + suggestion(prefix, key));
      }
    }
    return Status::ok_status();
  }

  /// Each module's valid(), in file order; the error points at the key its message names.
  Status validate() {
    for (const ConfigGroup& g : schema_.groups) {
      if (!g.valid) continue;
      std::string why;
      if (g.valid(&why)) continue;
      // The key the message names first, among the keys (and sub-groups) the file sets
      // below this group; else the group itself, at its own or its nearest parent's line.
      // A key named beside one of its groups ("near_camera.miss_probability") is the key.
      std::string path = g.path;
      YAML::Mark mark = nearest_mark(g.path);
      std::size_t best = std::string::npos;
      const auto named = [&](const std::string& p) {
        return (p.starts_with(g.path + ".") || p.starts_with(g.path + "[")) &&
               find_word(why, last_component(p)) != std::string::npos;
      };
      for (const auto& entry : marks_) {
        const std::string& p = entry.first;  // a plain reference: lambdas below capture it
        const YAML::Mark& m = entry.second;
        if (!named(p)) continue;
        const bool inner_named = std::any_of(marks_.begin(), marks_.end(), [&](const auto& q) {
          return (q.first.starts_with(p + ".") || q.first.starts_with(p + "[")) && named(q.first);
        });
        if (inner_named) continue;
        const std::size_t at = find_word(why, last_component(p));
        if (at < best || (at == best && at != std::string::npos && p.size() > path.size())) {
          best = at;
          path = p;
          mark = m;
        }
      }
      // The message names no key the file sets ("force limits must be >= 0"): the defaults
      // are valid, so when the file sets one value below the group, that value is it.
      if (path == g.path) {
        std::vector<std::string> set;
        for (const auto& [p, m] : marks_)
          if (p.starts_with(g.path + ".") && field_at_.count(p)) set.push_back(p);
        if (set.size() == 1) {
          path = set.front();
          mark = marks_.at(path);
        }
      }
      return error(StatusCode::invalid_argument, mark, path, why);
    }
    return Status::ok_status();
  }

 private:
  Status walk_cameras(const YAML::Node& node) {
    marks_["cameras"] = node.Mark();
    if (node.IsNull()) return Status::ok_status();
    if (!node.IsSequence()) return error(StatusCode::parse_error, node.Mark(), "cameras", "expected a list, got " + node_kind(node));
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = "cameras[" + std::to_string(i) + "]";
      marks_[path] = node[i].Mark();
      if (node[i].IsNull()) return error(StatusCode::parse_error, node[i].Mark(), path, "empty camera entry");
      if (Status s = walk(node[i], path); !s.ok()) return s;
    }
    return Status::ok_status();
  }

  YAML::Mark nearest_mark(std::string path) const {
    for (;;) {
      if (const auto it = marks_.find(path); it != marks_.end()) return it->second;
      if (path.empty()) return YAML::Mark::null_mark();
      const std::size_t dot = path.rfind('.'), bracket = path.rfind('[');
      const std::size_t cut = dot == std::string::npos ? bracket
                              : bracket == std::string::npos ? dot : std::max(dot, bracket);
      path = cut == std::string::npos ? std::string() : path.substr(0, cut);
    }
  }

  static std::size_t find_word(const std::string& text, const std::string& word) {
    const auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
      const bool left = at == 0 || !is_word(text[at - 1]);
      const bool right = at + word.size() >= text.size() || !is_word(text[at + word.size()]);
      if (left && right) return at;
    }
    return std::string::npos;
  }

  std::string suggestion(const std::string& prefix, const std::string& key) const {
    std::string best;
    std::size_t best_d = std::max<std::size_t>(3, key.size() / 3) + 1;
    std::vector<std::string> children;
    const auto consider = [&](const std::string& path) {
      if (parent_path(path) != prefix) return;
      const std::string leaf = last_component(path);
      children.push_back(leaf);
      const std::size_t d = edit_distance(key, leaf);
      if (d < best_d) {
        best_d = d;
        best = leaf;
      }
    };
    for (const auto& [is_group, index] : schema_.order) {
      const std::string& path = is_group ? schema_.groups[index].path : schema_.fields[index].path;
      if (is_group && path.find('[') != std::string::npos && prefix.find('[') == std::string::npos) continue;
      consider(path);
    }
    if (!best.empty()) return " (did you mean '" + best + "'?)";
    if (children.empty()) return "";
    std::string s = " (known: ";
    for (std::size_t i = 0; i < children.size() && i < 12; ++i) s += (i ? ", " : "") + children[i];
    return s + (children.size() > 12 ? ", ...)" : ")");
  }

  Status error(StatusCode code, const YAML::Mark& m, const std::string& path, const std::string& what) const {
    return Status(code, location(name_, m) + ": " + path + ": " + what);
  }

  ConfigSchema& schema_;
  std::string name_;
  std::map<std::string, std::size_t> group_at_, field_at_;
  std::map<std::string, YAML::Mark> marks_;
};

void resolve(std::string& path, const std::filesystem::path& base) {
  if (path.empty() || base.empty()) return;
  const std::filesystem::path p(path);
  if (p.is_relative()) path = (base / p).lexically_normal().string();
}

}  // namespace

Status read_config_tree(const YAML::Node& root, ConfigSchema& schema, std::string_view name, bool validate) {
  Loader loader(schema, name);
  if (root.IsDefined() && !root.IsNull())
    if (Status s = loader.walk(root, ""); !s.ok()) return s;
  if (validate)
    if (Status s = loader.validate(); !s.ok()) return s;
  return Status::ok_status();
}

Expected<FsdCarConfig> parse_config(std::string_view yaml, std::string_view name, const LoadOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    return Status(StatusCode::parse_error, location(name, e.mark) + ": malformed YAML: " + e.msg);
  }
  FsdCarConfig config;
  // Two things must be known before the schema is bound: how many cameras, and the
  // mission kind (its rules spec is the default of the mission's other keys).
  if (const YAML::Node& top = root; top.IsMap()) {  // const: operator[] must not insert keys
    if (const YAML::Node cams = top["cameras"]; cams && cams.IsSequence()) config.cameras.resize(cams.size());
    if (const YAML::Node m = top["mission"]; m && m.IsMap())
      if (const YAML::Node kind = m["kind"]; kind && kind.IsScalar())
        if (auto k = mission::parse_mission(kind.Scalar()); k) config.mission.spec = mission::mission_spec(*k);
  }
  ConfigSchema schema = config_schema(config);
  if (Status s = read_config_tree(root, schema, name, options.validate); !s.ok()) return s;
  resolve(config.can.dbc, options.base_dir);
  resolve(config.can.log, options.base_dir);
  for (CameraConfig& c : config.cameras)
    if (c.source.type != vision::FrameSourceType::device) resolve(c.source.path, options.base_dir);
  resolve(config.perception.centernet_model, options.base_dir);
  return config;
}

Expected<FsdCarConfig> load_config(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::not_found, path.string() + ": cannot open the configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  LoadOptions o;
  o.base_dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  return parse_config(text.str(), path.string(), o);
}

// ---------------------------------------------------------------------------------------
// The documented default file.

namespace {

std::vector<CameraConfig> example_cameras() {
  std::vector<CameraConfig> cams(2);
  const char* names[] = {"left", "right"};
  const double yaw[] = {0.48, -0.48};  // +-27.5 deg: 125 deg together (paper)
  for (std::size_t i = 0; i < 2; ++i) {
    CameraConfig& c = cams[i];
    c.name = names[i];
    c.source.type = vision::FrameSourceType::device;
    c.source.path = "/dev/video" + std::to_string(i);
    c.source.frame_rate_hz = 30.0;
    c.intrinsics.fx = c.intrinsics.fy = 1371.0;
    c.intrinsics.cx = 960.0;
    c.intrinsics.cy = 600.0;
    c.intrinsics.k1 = -0.05;
    c.intrinsics.k2 = 0.01;
    c.mount.position = {0.5, 0.0, 1.0};
    c.mount.yaw_rad = yaw[i];
    c.mount.pitch_down_rad = 0.02;
  }
  return cams;
}

std::size_t depth_of(const std::string& path) { return static_cast<std::size_t>(std::count(path.begin(), path.end(), '.')); }

}  // namespace

std::string default_config_yaml() {
  FsdCarConfig config;
  config.cameras = example_cameras();
  config.can.dbc = "../data/can/fsd.dbc";  // the shipped file sits in config/
  FsdCarConfig defaults;  // per-field defaults for the comments
  ConfigSchema schema = config_schema(config);
  std::map<std::string, std::string> default_text;
  {
    ConfigSchema d = config_schema(defaults);
    for (const ConfigField& f : d.fields) default_text[f.path] = f.write();
    FsdCarConfig one;
    one.cameras.resize(1);
    ConfigSchema c = config_schema(one);
    for (const ConfigField& f : c.fields)
      if (f.path.starts_with("cameras[0]")) default_text["camera" + f.path.substr(10)] = f.write();
  }
  std::ostringstream out;
  out << "# fsd-car configuration: every key with its default.\n"
         "# Keys mirror the C++ option fields (docs/car.md); a missing key keeps the default,\n"
         "# unknown keys and wrong types are errors. Relative file paths are taken relative to\n"
         "# this file. Generated by `fsd-car --print-default-config`; the camera section is an\n"
         "# example (the paper's two near cameras), without it the car has no cameras.\n";
  for (const auto& [is_group, index] : schema.order) {
    const std::string& path = is_group ? schema.groups[index].path : schema.fields[index].path;
    const bool in_camera = path.starts_with("cameras[");
    std::size_t indent = 2 * depth_of(path) + (in_camera ? 2 : 0);
    if (is_group) {
      const ConfigGroup& g = schema.groups[index];
      if (in_camera && g.path.find('.') == std::string::npos) {  // "cameras[i]": a list item
        out << "  - # " << g.doc << "\n";
        continue;
      }
      if (depth_of(g.path) == 0) out << "\n";
      out << std::string(indent, ' ') << "# " << g.doc << "\n";
      out << std::string(indent, ' ') << last_component(g.path) << ":\n";
      continue;
    }
    const ConfigField& f = schema.fields[index];
    std::string dflt;
    if (in_camera) {
      const std::size_t close = f.path.find(']');
      dflt = default_text["camera" + f.path.substr(close + 1)];
    } else {
      dflt = default_text[f.path];
    }
    std::string doc = f.doc;
    if (!f.choices.empty() && f.kind == FieldKind::choice) {
      doc += " {";
      for (std::size_t i = 0; i < f.choices.size(); ++i) doc += (i ? ", " : "") + f.choices[i];
      doc += "}";
    }
    doc += "; default " + dflt;
    out << std::string(indent, ' ') << "# " << doc << "\n";
    out << std::string(indent, ' ') << last_component(f.path) << ": " << f.write() << "\n";
  }
  return out.str();
}

std::string summary(const FsdCarConfig& c) {
  std::ostringstream out;
  out << "mission: " << mission::to_string(c.mission.spec.kind) << " (" << c.mission.spec.laps << " laps)\n";
  out << "vehicle: " << c.vehicle.mass_kg << " kg, wheelbase " << c.vehicle.wheelbase_m() << " m\n";
  if (c.can.log.empty())
    out << "can: interface " << c.can.interface << ", dbc " << c.can.dbc << "\n";
  else
    out << "can: replay " << c.can.log << (c.can.replay.original_timing ? " (original timing)" : " (as fast as possible)")
        << ", dbc " << c.can.dbc << "\n";
  out << "cameras: " << c.cameras.size() << "\n";
  for (const CameraConfig& cam : c.cameras) {
    const char* type = cam.source.type == vision::FrameSourceType::device ? "device"
                       : cam.source.type == vision::FrameSourceType::video ? "video" : "images";
    out << "  " << cam.name << ": " << type << " " << (cam.source.pipeline.empty() ? cam.source.path : cam.source.pipeline)
        << ", " << cam.intrinsics.width << "x" << cam.intrinsics.height << " px, fx " << cam.intrinsics.fx << "\n";
  }
  out << "perception: " << to_string(c.perception.detector) << " detector\n";
  out << "slam: " << c.slam.particles << " particles\n";
  out << "control: MPC horizon " << c.control.horizon << " x " << c.control.dt_s << " s\n";
  return out.str();
}

}  // namespace fsd::car
