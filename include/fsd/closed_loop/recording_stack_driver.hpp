// SPDX-License-Identifier: MIT
#pragma once
// fsd-sim --record DIR: the full stack driven through the car's I/O. Each control step
// the simulated sensor readings become CAN frames (fsd.dbc via CarCanIo: ground speed,
// IMU, GNSS as latitude/longitude on a local plane, steering feedback, ASB and RES
// status) and cone frames become cones.csv lines; the stack receives them only after
// the round trip (frames decoded by CarLoop, CSV lines parsed back), so it sees exactly
// what fsd-car sees when it replays DIR. Its commands go out as the car's frames.
//
// Clock: the loop's clock is the log's: simulated time + kTimeOffset (10 s) in whole
// microseconds (candump's resolution). The AS start sequence (ASMS on, EBS armed; Go
// after the time in Ready; the hold: as_start.hpp, from the stack's AsStateMachineOptions)
// runs on loop ticks before simulated 0 s, so the car may move at 0 s as with the other
// drivers. A reading is stamped at its arrival, never before the previous tick (so a
// replay hands it to the same step).
//
// Writes DIR/can.log (rx and tx, time order), DIR/cones.csv, DIR/states.csv,
// DIR/record.yaml and a copy of the DBC (DIR/fsd.dbc; with the trained net as the cameras'
// detector also a copy of the net, DIR/centernet.onnx).
//
// With rendered cameras (rendered_car_cameras.hpp: --perception camera) the stack's cones come
// from the car's camera pipeline on the rendered frames, which are written to
// DIR/cameras/<name>/; cones.csv then lists what that pipeline produced (the replay
// recomputes it from the frames and writes its own for comparison).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fsd/can/candump.hpp"
#include "fsd/can/dbc.hpp"
#include "fsd/car/car_loop.hpp"
#include "fsd/closed_loop/as_start.hpp"
#include "fsd/closed_loop/rendered_car_cameras.hpp"
#include "fsd/sim/driver.hpp"

namespace fsd::closed_loop {

class RecordingStackDriver {
 public:
  /// Simulated 0 s on the log's clock; the AS start sequence must fit before it.
  static constexpr std::int64_t kTimeOffsetNs = 10'000'000'000;

  /// `meta` carries mission, laps, track and seed; the rest is filled in here.
  static Expected<RecordingStackDriver> create(const mission::AutonomousSystemOptions& o,
                                               const sim::SensorSuiteOptions& sensors, double control_rate_hz,
                                               const std::string& dbc_path, std::filesystem::path dir,
                                               car::RecordMeta meta,
                                               std::optional<RenderedCarCameras> cameras = std::nullopt) {
    can::TextError where;
    auto db = can::read_dbc_file(dbc_path, &where);
    if (!db) return Status(db.error().code(), dbc_path + ": " + db.error().message());
    car::CarCanOptions co;
    co.gnss_latency_s = sensors.gnss.schedule.latency_s;
    co.imu_latency_s = sensors.imu.schedule.latency_s;
    co.gss_latency_s = sensors.gss.schedule.latency_s;
    co.imu_accel_sigma_mps2 = sensors.imu.accel_sigma_mps2;
    co.imu_yaw_rate_sigma_radps = sensors.imu.yaw_rate_sigma_radps;
    co.gss_velocity_sigma_mps = sensors.gss.velocity_sigma_mps;
    auto io = car::CarCanIo::create(std::make_shared<const can::Database>(std::move(*db)), co);
    if (!io) return io.error();
    auto io_copy = *io;  // the encoder side (sensors) and the decoder side (the car) are separate
    auto loop = car::CarLoop::create(o, std::move(*io));
    if (!loop) return loop.error();
    meta.can = co;
    meta.dbc = "fsd.dbc";
    meta.control_period_ns = std::llround(1e9 / control_rate_hz);
    const AsStartTicks start = as_start_ticks(o.as, meta.control_period_ns, kTimeOffsetNs);
    if (start.ready_before_ns > kTimeOffsetNs)
      return Status(StatusCode::invalid_argument,
                    "the AS start sequence (ready_min_s + driving_hold_s) must fit in the recording's 10 s before the start");
    meta.first_tick_ns = kTimeOffsetNs - start.ready_before_ns;
    if (cameras) {
      meta.camera_image_scale = cameras->options().image_scale;
      meta.camera_yaw_rad = cameras->options().yaw_rad;
      meta.camera_latency_s = cameras->options().latency_s;
      meta.camera_detector =
          cameras->options().centernet_model.empty() ? car::DetectorType::colour : car::DetectorType::centernet;
    }
    RecordingStackDriver r(std::move(*loop), std::move(io_copy), std::move(dir), dbc_path, std::move(meta));
    r.go_tick_ns_ = kTimeOffsetNs - start.go_before_ns;
    r.cameras_ = std::move(cameras);
    return r;
  }

  sim::VehicleCommand step(const sim::DriverInput& in) {
    if (!started_) {
      // The car on the grid: ASMS on, EBS armed, Go after 5 s in Ready.
      for (std::int64_t t = meta_.first_tick_ns; t < kTimeOffsetNs; t = next_tick()) tick(t, nullptr, 0.0);
      started_ = true;
    }
    truth_.push(in.t_s, in.truth.pose);  // where the rendered cameras look from
    const std::int64_t t = next_tick();
    const double sim_t_ns = (in.t_s * 1e9) + static_cast<double>(kTimeOffsetNs);
    if (std::abs(sim_t_ns - static_cast<double>(t)) > 0.25 * static_cast<double>(meta_.control_period_ns) && status_.ok())
      status_ = Status(StatusCode::internal, "the simulator's control steps are not on the loop's ticks");
    tick(t, in.sensors, in.truth.steer_rad);
    sim::VehicleCommand cmd;
    cmd.steer_rad = loop_.last().steer_rad;
    cmd.force_N = stop_requested_ ? std::min(loop_.last().force_N, 0.0) : loop_.last().force_N;
    return cmd;
  }
  void request_stop() { stop_requested_ = true; }

  /// Writes the directory (nothing without one: the car's loop only, for camera
  /// perception); the first encode error of the run, if any, is returned instead.
  Status finish() {
    if (!status_.ok() || dir_.empty()) return status_;
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) return Status(StatusCode::unavailable, "cannot create " + dir_.string() + ": " + ec.message());
    meta_.ticks = ticks_;
    std::filesystem::copy_file(dbc_path_, dir_ / "fsd.dbc", std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) return Status(StatusCode::unavailable, "cannot copy the DBC to " + dir_.string() + ": " + ec.message());
    if (cameras_ && !cameras_->options().centernet_model.empty()) {
      std::filesystem::copy_file(cameras_->options().centernet_model, dir_ / "centernet.onnx",
                                 std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) return Status(StatusCode::unavailable, "cannot copy the cone net to " + dir_.string() + ": " + ec.message());
    }
    const std::string meta = meta_.to_yaml();
    const std::pair<const char*, const std::string*> files[] = {
        {"can.log", &log_}, {"cones.csv", &cones_}, {"states.csv", &states_}, {"record.yaml", &meta}};
    for (const auto& [name, text] : files) {
      std::ofstream f(dir_ / name, std::ios::binary | std::ios::trunc);
      f << *text;
      if (!f) return Status(StatusCode::unavailable, "cannot write " + (dir_ / name).string());
    }
    return Status::ok_status();
  }

  const car::CarLoop& loop() const noexcept { return loop_; }
  const car::RecordMeta& meta() const noexcept { return meta_; }
  std::size_t cone_frames() const noexcept { return cone_frames_; }
  const RenderedCarCameras* cameras() const noexcept { return cameras_ ? &*cameras_ : nullptr; }

 private:
  RecordingStackDriver(car::CarLoop loop, car::CarCanIo sensors, std::filesystem::path dir, std::string dbc,
                       car::RecordMeta meta)
      : loop_(std::move(loop)), sensors_(std::move(sensors)), dir_(std::move(dir)), dbc_path_(std::move(dbc)),
        meta_(std::move(meta)) {
    states_ = std::string(car::CarLoop::state_csv_header());
    cones_ = std::string(car::cone_csv_header());
  }

  std::int64_t next_tick() const noexcept { return meta_.first_tick_ns + ticks_ * meta_.control_period_ns; }

  /// A reading's stamp: its arrival on the loop's clock, in (previous tick, this tick].
  std::int64_t stamp(double arrival_s, std::int64_t tick_ns) const noexcept {
    const std::int64_t t = std::llround(arrival_s * 1e6 + static_cast<double>(kTimeOffsetNs / 1000)) * 1000;
    return std::clamp(t, tick_ns - meta_.control_period_ns + 1000, tick_ns);
  }

  void check(const Status& s) {
    if (!s.ok() && status_.ok()) status_ = s;
  }

  /// Simulated times on the loop's clock: shifted by the recording's 10 s.
  static constexpr double kTimeOffsetS = static_cast<double>(kTimeOffsetNs) * 1e-9;

  /// One loop tick: the readings as CAN frames and cone frames, round-tripped into the
  /// car's loop, then its step and its command frames.
  void tick(std::int64_t t_ns, const sim::SensorFrame* f, double steer_rad) {
    rx_.clear();
    buf_.clear();
    if (f) encode_sensor_frames(*f, t_ns);
    encode_status_frames(t_ns, steer_rad);
    receive_rx_frames();
    if (f && cameras_) {
      for (const auto& d : f->cones) check(cameras_->capture(d.t_s + kTimeOffsetS, truth_.at(d.t_s)));
    } else if (f) {
      receive_cone_frames(*f, t_ns);
    }
    if (cameras_) receive_camera_frames(t_ns);
    tx_.clear();
    (void)loop_.step(t_ns, tx_);
    for (const auto& frame : tx_) log_frame(t_ns, frame);
    loop_.append_state_csv(states_);
    ++ticks_;
  }

  /// The frames encoded into buf_ from `first` on are received at t.
  void add_rx(std::int64_t t, std::size_t first) {
    for (std::size_t k = first; k < buf_.size(); ++k) rx_.push_back({t, buf_[k]});
  }

  /// GNSS, IMU and ground-speed readings as the car's frames, each stamped at its arrival.
  void encode_sensor_frames(const sim::SensorFrame& f, std::int64_t t_ns) {
    for (const auto& g : f.gnss) {
      car::GnssBusReading r;
      r.t_s = g.t_s + kTimeOffsetS;
      r.fix_type = g.fix == sim::GnssFix::rtk ? 4 : 1;
      r.east_m = g.position_m.x();
      r.north_m = g.position_m.y();
      r.yaw_rad = g.yaw_rad;
      r.v_east_mps = g.velocity_enu_mps.x();
      r.v_north_mps = g.velocity_enu_mps.y();
      r.position_std_m = g.position_sigma_m;
      r.yaw_std_rad = g.yaw_sigma_rad;
      r.velocity_std_mps = g.velocity_sigma_mps;
      const std::size_t first = buf_.size();
      check(sensors_.encode_gnss(r, buf_));
      add_rx(stamp(g.arrival_s, t_ns), first);
    }
    for (const auto& m : f.imu) {
      car::ImuBusReading r;
      r.ax_mps2 = m.accel_mps2.x();
      r.ay_mps2 = m.accel_mps2.y();
      r.wz_radps = m.yaw_rate_radps;
      const std::size_t first = buf_.size();
      check(sensors_.encode_imu(r, buf_));
      add_rx(stamp(m.arrival_s, t_ns), first);
    }
    for (const auto& v : f.gss) {
      const std::size_t first = buf_.size();
      check(sensors_.encode_gss({v.velocity_mps.x(), v.velocity_mps.y()}, buf_));
      add_rx(stamp(v.arrival_s, t_ns), first);
    }
  }

  /// Steering feedback and the AS status (ASMS on, EBS armed, RES Go from go_tick_ns_),
  /// sent every tick.
  void encode_status_frames(std::int64_t t_ns, double steer_rad) {
    const std::size_t first = buf_.size();
    check(sensors_.encode_steering_feedback(steer_rad, buf_));
    car::AsBusSignals as;
    as.asms_on = true;
    as.ebs_state = 1;
    as.res_go = t_ns >= go_tick_ns_;
    check(sensors_.encode_as(as, buf_));
    add_rx(t_ns, first);
  }

  /// The tick's received frames in time order into the log and the car's loop.
  void receive_rx_frames() {
    std::stable_sort(rx_.begin(), rx_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [t, frame] : rx_) {
      log_frame(t, frame);
      (void)loop_.receive(frame, t);  // counted by the loop
    }
  }

  /// The simulator's cone frames as cones.csv lines; the stack gets them as the lines
  /// carry them (parsed back).
  void receive_cone_frames(const sim::SensorFrame& f, std::int64_t t_ns) {
    for (const auto& d : f.cones) {
      car::ConeFrameRecord r;
      r.arrival_ns = stamp(d.arrival_s, t_ns);
      r.capture_s = d.t_s + kTimeOffsetS;
      for (const auto& c : d.cones) r.cones.push_back({c.position_m, c.covariance_m2, c.color});
      std::string lines;
      car::append_cone_frame_csv(cone_frames_++, r, lines);
      cones_ += lines;
      auto back = car::parse_cone_csv(lines, "cones.csv");
      if (!back) {
        check(back.error());
        continue;
      }
      for (auto& frame : *back) loop_.receive_cones(std::move(frame));
    }
  }

  /// The camera pipeline's cone frames due by this tick into cones.csv and the loop.
  void receive_camera_frames(std::int64_t t_ns) {
    camera_frames_.clear();
    check(cameras_->poll(t_ns, camera_frames_));
    for (auto& r : camera_frames_) {
      // Handed out at the first tick on or after its arrival, as the replay does: a frame
      // rendered at this tick must not have been due at an earlier one.
      if (r.arrival_ns <= t_ns - meta_.control_period_ns)
        check(Status(StatusCode::internal, "a camera frame arrives before the simulator delivers its capture: the "
                                           "camera latency is shorter than the simulator's cone latency"));
      car::append_cone_frame_csv(cone_frames_++, r, cones_);
      loop_.receive_cones(std::move(r));
    }
  }

  void log_frame(std::int64_t t_ns, const can::Frame& f) {
    can::LogRecord r;
    r.has_timestamp = true;
    r.time_ns = t_ns;
    (void)r.set_interface("can0");
    r.frame = f;
    can::append_candump_line(r, &log_);
    log_ += '\n';
  }

  car::CarLoop loop_;
  car::CarCanIo sensors_;
  std::filesystem::path dir_;
  std::string dbc_path_;
  car::RecordMeta meta_;
  std::int64_t ticks_ = 0;
  std::int64_t go_tick_ns_ = kTimeOffsetNs;  ///< the RES sends Go from this tick on
  std::vector<can::Frame> buf_, tx_;
  std::vector<std::pair<std::int64_t, can::Frame>> rx_;
  std::string log_, cones_, states_;
  std::size_t cone_frames_ = 0;
  std::optional<RenderedCarCameras> cameras_;
  std::vector<car::ConeFrameRecord> camera_frames_;
  TruthHistory truth_;
  Status status_;
  bool started_ = false, stop_requested_ = false;
};

}  // namespace fsd::closed_loop
