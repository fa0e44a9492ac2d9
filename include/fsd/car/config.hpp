// SPDX-License-Identifier: MIT
#pragma once
// fsd-car's configuration: everything the car needs besides the code — vehicle
// parameters, where the sensors sit, the CAN bus, the cameras, the mission and the
// Options of every module — read from one YAML file (config/fsd-car.yaml documents every
// key). Keys mirror the C++ field names; a missing key keeps the C++ default, an unknown
// key, a value of the wrong type or an impossible value (each module's valid()) is an
// error naming the full key path and its file:line:column.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/car/detector_type.hpp"
#include "fsd/can/dbc.hpp"
#include "fsd/can/replay.hpp"
#include "fsd/can/socketcan.hpp"
#include "fsd/control/mpc_options.hpp"
#include "fsd/core/status.hpp"
#include "fsd/ebs/checkup.hpp"
#include "fsd/ebs/monitor.hpp"
#include "fsd/estimation/vehicle_ekf_options.hpp"
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/mission.hpp"
#include "fsd/mission/racing_mpc_options.hpp"
#include "fsd/mission/stack_defaults.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/dedup.hpp"
#include "fsd/perception/depth_cluster.hpp"
#include "fsd/perception/ground_plane.hpp"
#include "fsd/planning/centerline.hpp"
#include "fsd/planning/mission_paths.hpp"
#include "fsd/slam/fast_slam_options.hpp"
#include "fsd/vision/centernet_detector.hpp"
#include "fsd/vision/colour_detector.hpp"
#include "fsd/vision/frame_source.hpp"

namespace fsd::car {

/// A sensor position in the vehicle frame (ISO 8855: x forward, y left, z up; origin at
/// the CG projected on the ground, like the estimator's).
struct SensorPosition {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
};

struct ImuMount {
  SensorPosition position{0.0, 0.0, 0.3};
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  ///< sensor axes relative to the vehicle's
};

struct GnssMount {
  SensorPosition antenna{0.0, 0.0, 1.1};            ///< primary (position) antenna
  SensorPosition secondary_antenna{-0.6, 0.0, 1.1};  ///< dual-antenna heading: second antenna
};

struct GssMount {
  SensorPosition position{-0.6, 0.0, 0.3};  ///< ground-speed sensor (measures the velocity here)
  double yaw_rad = 0.0;                     ///< sensor x axis relative to vehicle x
};

struct SensorExtrinsics {
  ImuMount imu;
  GnssMount gnss;
  GssMount gss;
};

/// Camera pose in the vehicle frame, as perception::camera_to_vehicle_rotation() takes it.
struct CameraMount {
  SensorPosition position{0.5, 0.0, 1.0};  ///< entry pupil
  double yaw_rad = 0.0;         ///< optical axis left of vehicle x
  double pitch_down_rad = 0.0;  ///< optical axis below the horizontal
  double roll_rad = 0.0;        ///< about the optical axis
};

struct CameraConfig {
  std::string name = "camera";
  vision::FrameSourceConfig source;
  perception::CameraIntrinsics intrinsics;
  CameraMount mount;

  perception::PinholeCamera pinhole() const {
    perception::PinholeCamera c;
    c.intrinsics = intrinsics;
    c.R_vehicle_camera = perception::camera_to_vehicle_rotation(mount.yaw_rad, mount.pitch_down_rad, mount.roll_rad);
    c.t_vehicle_camera = Eigen::Vector3d(mount.position.x_m, mount.position.y_m, mount.position.z_m);
    return c;
  }
};

struct CanConfig {
  std::string interface = "can0";  ///< SocketCAN interface (used when `log` is empty)
  std::string log;                 ///< candump log to replay instead of the bus
  std::string dbc = "data/can/fsd.dbc";
  can::DbcOptions dbc_options;     ///< strict by default: the car's database must be exact
  can::SocketCanOptions socketcan;
  can::ReplayOptions replay;
};

struct MissionConfig {
  /// The rules' spec of `kind` (mission::mission_spec), with laps and distances overridable.
  mission::MissionSpec spec = mission::mission_spec(mission::MissionKind::trackdrive);
  mission::AsStateMachineOptions state_machine;
};

struct PlanningConfig {
  // The gate tree as the stack runs it (mission::stack_planner_options()).
  planning::CenterlineOptions centerline = [] {
    planning::CenterlineOptions c;
    c.search = mission::stack_planner_options();
    return c;
  }();
  planning::LocalViewOptions local_view;
  planning::AccelerationOptions acceleration;
  planning::SkidpadOptions skidpad;
  planning::MissionSequencerOptions sequencer;
};

struct EbsConfig {
  ebs::CheckupOptions checkup;
  ebs::MonitorOptions monitor;
};

struct PerceptionConfig {
  DetectorType detector = DetectorType::colour;
  std::string centernet_model;  ///< ONNX file for detector: centernet
  /// Keypoint sigma the ConeFitter assumes [px]. The shipped net's keypoints at 960x600
  /// need ~4 px (long error tail, see fsd/closed_loop/camera_perception_driver.hpp); the colour
  /// detector's are within the fitter's default 2 px.
  double keypoint_sigma_px = 2.0;
  /// Frames of different cameras captured within this of the earliest are one cone frame,
  /// deduplicated with `dedup` (hardware-triggered cameras: equal stamps) [s].
  double camera_sync_s = 0.005;
  /// When a cone frame reaches the stack: < 0 = capture + the measured processing time
  /// (live cameras); >= 0 = capture + this, so a replay of recorded images hands the
  /// stack its cones at the same ticks on every run (bit-identical commands) [s].
  double processing_latency_s = -1.0;
  vision::ColourDetectorOptions colour_detector;
  /// The shipped model's settings (data/models/cone_centernet.onnx: 512x320 BGR input,
  /// threshold chosen on the validation split); a team's own model changes them here.
  vision::CenterNetDetectorOptions centernet = vision::cone_net_options();
  perception::GroundPlaneOptions ground_plane;
  perception::DepthClusterOptions depth_cluster;
  perception::ConeFitterOptions cone_fitter;
  perception::DedupOptions dedup;
};

struct FsdCarConfig {
  VehicleParams vehicle;
  SensorExtrinsics sensors;
  CanConfig can;
  std::vector<CameraConfig> cameras;
  MissionConfig mission;
  // The stack's tunings, as the simulator measured them (fsd/mission/stack_defaults.hpp).
  estimation::VehicleEkfOptions estimation = mission::stack_ekf_options();
  slam::FastSlamOptions slam = mission::stack_slam_options();
  PlanningConfig planning;
  control::MpcOptions control = mission::stack_mpc_options();
  mission::RacingMpcOptions racing;  ///< the MPC as the stack drives it in the racing laps
  EbsConfig ebs;
  PerceptionConfig perception;
};

struct LoadOptions {
  /// Run every module's valid() and the cross-checks. Off only for tests that store
  /// arbitrary values to check the key -> field mapping.
  bool validate = true;
  /// Relative paths in the file (can.dbc, can.log, video/image camera paths,
  /// perception.centernet_model) are resolved against this directory; empty keeps them.
  std::filesystem::path base_dir;
};

/// Reads a configuration file; relative paths in it are taken relative to the file's
/// directory. Errors: not_found (missing file), parse_error (malformed YAML, unknown
/// key, wrong type: "file:line:column: key.path: what"), invalid_argument (a value the
/// module rejects, same form).
Expected<FsdCarConfig> load_config(const std::filesystem::path& path);
/// The same from text; `name` stands for the file in messages.
Expected<FsdCarConfig> parse_config(std::string_view yaml, std::string_view name = "<config>",
                                    const LoadOptions& options = {});

/// The defaults as a YAML file with a comment for every key (config/fsd-car.yaml is
/// this, with the paper's two near cameras as the example camera section).
std::string default_config_yaml();

/// A few lines describing the configuration (fsd-car --check-config).
std::string summary(const FsdCarConfig& config);

}  // namespace fsd::car
