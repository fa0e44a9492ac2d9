// SPDX-License-Identifier: MIT
#pragma once
// The car's main loop without its I/O: received CAN frames and cone frames in,
// AutonomousSystem stepped at the loop's ticks, command frames out. fsd-car (on the bus
// or on a recorded drive) and fsd-sim --record run this same code, so a recording and
// its replay hand the stack the same inputs at the same ticks.
//
// Also here: the cone-frame log (cones.csv: what the car's perception hands the stack)
// and a recording's metadata (record.yaml).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/car/can_io.hpp"
#include "fsd/car/detector_type.hpp"
#include "fsd/mission/autonomous_system.hpp"

namespace fsd::car {

// --- cones.csv ---
/// One cone frame as perception delivered it: received at arrival_ns (the loop's clock),
/// captured at capture_s, cones in the vehicle frame at capture time.
struct ConeFrameRecord {
  std::int64_t arrival_ns = 0;
  double capture_s = 0.0;
  std::vector<slam::ConeObservation> cones;
};

/// Header and the lines of one frame. One line per cone:
///   frame,arrival_s,capture_s,cones,x_m,y_m,cov_xx_m2,cov_xy_m2,cov_yy_m2,colour
/// `cones` is the frame's cone count; a frame without cones is one line with cones 0 and
/// the cone fields empty. colour: blue, yellow, orange_small, orange_big, unknown.
std::string_view cone_csv_header() noexcept;
void append_cone_frame_csv(std::size_t frame_index, const ConeFrameRecord& f, std::string& out);
/// Parses a whole cones.csv (header line and '#' comments skipped). Errors name the file
/// and line: "cones.csv:7: expected 10 comma-separated fields, got 4".
Expected<std::vector<ConeFrameRecord>> parse_cone_csv(std::string_view text, std::string_view name = "cones.csv");

// --- record.yaml ---
/// What a replay needs besides can.log and cones.csv: the loop's ticks, the mission and
/// the CAN mapping's options (origin of the local plane, latencies, sensor noise).
struct RecordMeta {
  std::string mission = "trackdrive";  ///< mission::parse_mission name
  int laps = 10;
  std::string track;                   ///< informational
  long seed = 1;                       ///< informational
  std::string dbc = "fsd.dbc";         ///< relative to the record directory
  std::int64_t control_period_ns = 10'000'000;
  std::int64_t first_tick_ns = 0;
  std::int64_t ticks = 0;
  CarCanOptions can;
  /// Rendered cameras (fsd-sim --record with --perception camera): > 0 is the image scale
  /// of car::recorded_camera_rig(), whose frames replace cones.csv as the replay's input;
  /// 0: no cameras, the cone frames come from cones.csv.
  double camera_image_scale = 0.0;
  double camera_yaw_rad = 0.0;
  double camera_latency_s = 0.0;  ///< the rig's fixed processing latency (recorded_perception_options)
  /// The cone detector the recording's pipeline ran, which the replay runs too; for
  /// centernet, the recorder copied the trained net to DIR/centernet.onnx.
  DetectorType camera_detector = DetectorType::colour;

  bool has_cameras() const noexcept { return camera_image_scale > 0.0; }
  std::string to_yaml() const;
};
/// Reads the flat `key: value` file to_yaml() writes. Unknown keys, bad numbers and
/// missing required keys (ticks, first_tick_ns) are errors naming file and line.
Expected<RecordMeta> parse_record_meta(std::string_view text, std::string_view name = "record.yaml");

// --- the loop ---
class CarLoop {
 public:
  static Expected<CarLoop> create(const mission::AutonomousSystemOptions& o, CarCanIo io);

  /// A frame from the bus, stamped by the receiver; decoded now, handed to the stack at
  /// the next step.
  FrameStatus receive(const can::Frame& f, std::int64_t time_ns);
  /// A cone frame from perception; handed to the stack at the next step.
  void receive_cones(ConeFrameRecord f);
  /// Steps the stack at tick time t_ns and appends its command frames to `tx`.
  const mission::StackOutput& step(std::int64_t t_ns, std::vector<can::Frame>& tx);

  const FrameCounts& counts() const noexcept { return counts_; }
  const mission::AutonomousSystem& stack() const noexcept { return stack_; }
  const mission::StackOutput& last() const noexcept { return last_; }
  /// states.csv: t_s,x_m,y_m,yaw_rad,vx_mps,phase,fault,as_state,steer_rad,force_N,laps
  static std::string_view state_csv_header() noexcept;
  void append_state_csv(std::string& out) const;

 private:
  CarLoop(mission::AutonomousSystem s, CarCanIo io, mission::MissionKind kind)
      : stack_(std::move(s)), io_(std::move(io)), kind_(kind) {}
  mission::AutonomousSystem stack_;
  CarCanIo io_;
  mission::MissionKind kind_;
  CarInputs in_;
  std::vector<estimation::SensorSample> samples_;
  std::vector<ConeFrameRecord> pending_cones_, stepped_cones_;
  std::vector<mission::ConeFrame> frames_;
  FrameCounts counts_;
  mission::StackOutput last_{};
  double t_last_s_ = 0.0;
};

/// The stack options a recording is replayed with: AutonomousSystemOptions' defaults
/// with the recording's mission and laps (fsd-sim --driver stack builds the same).
Expected<mission::AutonomousSystemOptions> stack_options_for(std::string_view mission, int laps);

/// Reads a whole file (not_found naming it when it cannot be opened).
Expected<std::string> read_text_file(const std::filesystem::path& p);

}  // namespace fsd::car
