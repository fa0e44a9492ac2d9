// SPDX-License-Identifier: MIT
#pragma once
// The one place where the car's CAN bus (data/can/fsd.dbc) meets the stack: sensor
// readings -> frames (what the sensors put on the bus: the simulator's recorder and the
// tests), frames -> EKF samples and AS inputs (what fsd-car hands AutonomousSystem), and
// the stack's commands -> frames (Steering_Command, Torque_Request, AS_Status). fsd-sim
// --record and fsd-car both use it, so a recorded drive and its replay see the same
// quantised values.
//
// Time: a frame carries no measurement time, only its candump/kernel receive stamp. A
// sample's time is that stamp minus the sensor's configured latency (CarCanOptions).
//
// GNSS: positions travel as WGS84 latitude/longitude; the stack works in a local
// east-north plane around a reference origin (LocalTangentPlane). The position's std
// comes from the latest GNSS_Fix, the vehicle-frame velocity is rotated with the latest
// GNSS_Heading, so a receiver sends Fix, Position, Heading, Velocity in that order.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/can/dbc.hpp"
#include "fsd/can/frame.hpp"
#include "fsd/core/status.hpp"
#include "fsd/estimation/sensor_samples.hpp"
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/mission.hpp"

namespace fsd::car {

/// WGS84 point the local plane is centred on (default: Hockenheimring, FSG).
struct GeoOrigin {
  double latitude_deg = 49.3297;
  double longitude_deg = 8.5660;
  double height_m = 100.0;
};

/// Equirectangular tangent plane at the origin (WGS84 meridian and prime-vertical radii):
/// x east, y north [m]. Exact inverse of itself; its error against a true ENU projection
/// is below 1 mm within 1 km of the origin, well under the GNSS quantisation (1e-7 deg).
class LocalTangentPlane {
 public:
  explicit LocalTangentPlane(const GeoOrigin& o = {});
  void to_geodetic(double east_m, double north_m, double& lat_deg, double& lon_deg) const noexcept;
  void to_local(double lat_deg, double lon_deg, double& east_m, double& north_m) const noexcept;
  const GeoOrigin& origin() const noexcept { return o_; }

 private:
  GeoOrigin o_;
  double m_per_deg_lat_ = 0.0, m_per_deg_lon_ = 0.0;
};

struct CarCanOptions {
  GeoOrigin origin;
  double gnss_latency_s = 0.02;   ///< receive stamp - measurement time (as fsd::sim's GNSS)
  double imu_latency_s = 0.002;
  double gss_latency_s = 0.01;
  double steering_latency_s = 0.0;
  /// Not on the bus (the IMU and GSS send no std): the sensors' data-sheet noise.
  double imu_accel_sigma_mps2 = 0.1;
  double imu_yaw_rate_sigma_radps = 0.005;
  double gss_velocity_sigma_mps = 0.02;
  /// Torque_Request = longitudinal force x this (total at the wheels; < 0 brakes).
  double wheel_radius_m = 0.2;

  bool valid(std::string* why) const;
};

// --- What the sensors put on the bus (physical units, the stack's frames). ---
struct GnssBusReading {
  double t_s = 0.0;             ///< measurement time (the frame is stamped t_s + latency)
  int fix_type = 4;             ///< GNSS_Fix_Type: 0 NONE, 1 SINGLE, 2 DGPS, 3 RTK_FLOAT, 4 RTK_FIXED
  int satellites = 20;
  double east_m = 0.0, north_m = 0.0, height_m = 0.0;  ///< local plane; height above the origin
  double yaw_rad = 0.0;          ///< ENU yaw (counter-clockwise from east); sent as heading from north
  double v_east_mps = 0.0, v_north_mps = 0.0, v_up_mps = 0.0;
  double position_std_m = 0.02, yaw_std_rad = 0.0035, velocity_std_mps = 0.03;
};
struct ImuBusReading {
  double ax_mps2 = 0.0, ay_mps2 = 0.0, az_mps2 = 9.81;
  double wx_radps = 0.0, wy_radps = 0.0, wz_radps = 0.0;
};
struct GssBusReading {
  double vx_mps = 0.0, vy_mps = 0.0;
};
/// ASMS_EBS_Status and RES_Status as the ASB and the RES receiver send them.
struct AsBusSignals {
  bool asms_on = false;
  int ebs_state = 0;  ///< 0 unavailable, 1 armed, 2 activated
  bool sdc_closed = true;
  bool res_go = false;
  bool res_emergency = false;
};

/// What a frame meant to the stack; every received frame gets one and is counted.
enum class FrameStatus : std::uint8_t {
  decoded,       ///< became samples / AS inputs
  own_message,   ///< sent by the DCU itself (its own commands in a candump of the bus)
  not_consumed,  ///< known to the DBC, not used by the stack (diagnostics, brake pressures)
  unknown_id,    ///< not in the DBC
  too_short,     ///< shorter than the DBC's message length
  out_of_order,  ///< stamped before the previous frame: decoded anyway (the EKF sorts late samples), counted
  no_fix,        ///< GNSS position without a fix (GNSS_Fix_Type NONE): no sample
  remote_request,  ///< a remote frame asks for the message; it carries no values
};
inline constexpr std::size_t kFrameStatusCount = 8;
std::string_view to_string(FrameStatus s) noexcept;

/// Counts of every FrameStatus (a replay prints them; nothing is dropped silently).
struct FrameCounts {
  std::array<std::size_t, kFrameStatusCount> by_status{};
  std::size_t operator[](FrameStatus s) const noexcept { return by_status[static_cast<std::size_t>(s)]; }
  std::size_t total() const noexcept;
  std::string summary() const;  ///< "1200 decoded, 300 own_message, 0 unknown_id, ..."
};

/// The decoded bus state accumulated between two stack steps.
struct CarInputs {
  std::vector<estimation::SensorSample> samples;  ///< since the last step (take_samples clears)
  AsBusSignals as;          ///< latest values
  double steer_rad = 0.0;   ///< latest Steering_Feedback angle
  bool have_as = false, have_res = false, have_steer = false;
};

/// One DCU command frame decoded back (for comparing two runs).
struct CommandValues {
  std::string_view message;  ///< DBC message name
  std::vector<std::pair<std::string_view, double>> signals;
};

class CarCanIo {
 public:
  /// Fails (not_found) naming the first message or signal of fsd.dbc's layout the
  /// database lacks, or (invalid_argument) for bad options.
  static Expected<CarCanIo> create(std::shared_ptr<const can::Database> db, const CarCanOptions& o);

  const CarCanOptions& options() const noexcept { return o_; }
  const LocalTangentPlane& plane() const noexcept { return plane_; }
  const can::Database& database() const noexcept { return *db_; }

  // --- sensor side: frames as the sensors send them (out_of_range when a value does
  // not fit its signal's bits). ---
  Status encode_gnss(const GnssBusReading& r, std::vector<can::Frame>& out) const;  ///< Fix, Position, Heading, Velocity
  Status encode_imu(const ImuBusReading& r, std::vector<can::Frame>& out) const;    ///< IMU_Acceleration, IMU_Rate
  Status encode_gss(const GssBusReading& r, std::vector<can::Frame>& out) const;
  Status encode_steering_feedback(double steer_rad, std::vector<can::Frame>& out) const;
  Status encode_as(const AsBusSignals& s, std::vector<can::Frame>& out) const;      ///< ASMS_EBS_Status, RES_Status

  // --- car side ---
  /// Decodes one received frame stamped `time_ns` into `in` (samples appended). The
  /// out-of-order check compares with the previous call's stamp.
  FrameStatus decode(const can::Frame& f, std::int64_t time_ns, CarInputs& in) noexcept;
  /// The AS inputs of the latest bus state (mission_selected: the DCU has a mission).
  static mission::AsInputs as_inputs(const CarInputs& in, double t_s) noexcept;

  /// The stack's command as frames: Steering_Command, Torque_Request, AS_Status (rolling
  /// counters and checksums). Values beyond a signal's [min, max] but within its bits are
  /// sent as they are (the actuator clamps); beyond the bits they saturate.
  void encode_commands(double steer_rad, double force_N, bool steer_enable, mission::AsState state,
                       mission::MissionKind mission, int laps, std::vector<can::Frame>& out);
  /// Decodes a DCU command frame (false for other frames).
  bool decode_command(const can::Frame& f, CommandValues& out) const;
  /// The XOR of the payload bytes other than the checksum byte (byte 5) — the
  /// Steer_/Torque_Checksum rule of fsd.dbc.
  static std::uint8_t checksum(const can::Frame& f) noexcept;

 private:
  struct Msg {
    const can::Message* m = nullptr;
    std::vector<const can::Signal*> s;
  };
  CarCanIo() = default;
  Status encode(const Msg& m, std::initializer_list<double> values, std::vector<can::Frame>& out,
                bool saturate = false) const;

  std::shared_ptr<const can::Database> db_;  // the Msg pointers point into it
  CarCanOptions o_;
  LocalTangentPlane plane_;
  Msg gss_, imu_acc_, imu_rate_, gnss_pos_, gnss_fix_, gnss_head_, gnss_vel_, steer_fb_, asb_, res_;
  Msg steer_cmd_, torque_, as_status_;
  std::int64_t last_time_ns_ = INT64_MIN;
  double fix_std_m_ = -1.0;   // from the latest GNSS_Fix (< 0: none yet)
  int fix_type_ = 0;
  double heading_yaw_ = 0.0;  // from the latest GNSS_Heading
  bool have_heading_ = false;
  unsigned counter_ = 0;
};

/// The car's DBC as shipped (data/can/fsd.dbc in the data folder: fsd/io/data_files.hpp);
/// not_found naming the folders searched.
Expected<std::filesystem::path> default_dbc_path();

}  // namespace fsd::car
