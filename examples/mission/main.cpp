// SPDX-License-Identifier: MIT
// The full stack in the simulator: fsd::sim generates a track, drives the true car and
// simulates GNSS, IMU, ground speed and the cone detector; the driver below hands those
// readings to fsd::mission::AutonomousSystem as StackInputs and sends back the steering
// and force of its StackOutput. Trackdrive of 2 laps: lap 1 maps the cones (gate tree on
// the SLAM map), lap 2 races on the MPC; then the stack stops by itself.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/track_generator.hpp"

namespace est = fsd::estimation;

// A fsd::sim driver (step + request_stop) around the stack.
struct StackDriver {
  fsd::mission::AutonomousSystem& stack;
  const fsd::sim::SensorSuiteOptions& sensors;
  fsd::mission::StackOutput out{};
  bool stop_requested = false;
  std::vector<est::SensorSample> samples{};  // this step's inputs (the stack reads them in step())
  std::vector<std::vector<fsd::slam::ConeObservation>> cones{};
  std::vector<fsd::mission::ConeFrame> frames{};

  fsd::sim::VehicleCommand step(const fsd::sim::DriverInput& in) {
    fsd::mission::StackInput x;
    x.t_s = in.t_s;
    x.as.asms_on = x.as.ebs_armed = x.as.mission_selected = x.as.go = true;  // the AS inputs
    x.steer_rad = in.truth.steer_rad;  // the steering angle sensor
    // The readings that arrived since the last step become the EKF's samples (time order)
    // and SLAM's cone frames. Only the sensors are read, never the truth's pose or speed.
    samples.clear();
    frames.clear();
    cones.assign(in.sensors->cones.size(), {});  // (in.sensors: RunOptions::simulate_sensors is on)
    const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
    for (const auto& g : in.sensors->gnss) {  // with the sigmas the receiver reports
      const Eigen::Rotation2Dd to_car(-g.yaw_rad);  // the receiver's velocity is earth-frame
      samples.push_back(est::GnssPositionSample{g.t_s, g.position_m, I * g.position_sigma_m * g.position_sigma_m});
      samples.push_back(est::GnssHeadingSample{g.t_s, g.yaw_rad, g.yaw_sigma_rad * g.yaw_sigma_rad});
      samples.push_back(est::GnssVelocitySample{g.t_s, to_car * g.velocity_enu_mps,
                                                I * g.velocity_sigma_mps * g.velocity_sigma_mps});
    }
    // IMU and ground speed with the noise the simulator was told to add.
    const double sa = sensors.imu.accel_sigma_mps2, sr = sensors.imu.yaw_rate_sigma_radps;
    const double sv = sensors.gss.velocity_sigma_mps;
    for (const auto& m : in.sensors->imu) {
      samples.push_back(est::ImuAccelSample{m.t_s, m.accel_mps2, I * sa * sa});
      samples.push_back(est::ImuYawRateSample{m.t_s, m.yaw_rate_radps, sr * sr});
    }
    for (const auto& v : in.sensors->gss)
      samples.push_back(est::GssSample{v.t_s, v.velocity_mps, I * sv * sv});
    samples.push_back(est::SteeringSample{in.t_s, in.truth.steer_rad});
    std::stable_sort(samples.begin(), samples.end(),
                     [](const auto& a, const auto& b) { return est::sample_time(a) < est::sample_time(b); });
    for (std::size_t k = 0; k < cones.size(); ++k) {
      for (const auto& c : in.sensors->cones[k].cones) cones[k].push_back({c.position_m, c.covariance_m2, c.color});
      frames.push_back({in.sensors->cones[k].t_s, cones[k]});
    }
    x.samples = samples;
    x.cone_frames = frames;
    out = stack.step(x);  // the stack: estimate, map, plan, control
    return {out.steer_rad, stop_requested ? std::min(out.force_N, 0.0) : out.force_N};
  }
  void request_stop() { stop_requested = true; }  // the simulator's run is over: no more drive
};

int main(int argc, char** argv) {
  const auto seed = static_cast<std::uint64_t>(argc > 1 ? std::atoi(argv[1]) : 1);
  // 1. The world: a rules-compliant generated track, the simulated car and its sensors.
  const auto track = fsd::sim::generate_track(seed);
  if (!track) return std::fprintf(stderr, "track: %s\n", track.error().message().c_str()), 1;
  fsd::sim::RunOptions run;  // 500 Hz physics, the stack at 100 Hz, default sensor noise
  run.laps = 2;
  const auto scenario = fsd::sim::make_scenario(*track, fsd::sim::Discipline::trackdrive, run.vehicle);
  if (!scenario) return std::fprintf(stderr, "scenario: %s\n", scenario.error().message().c_str()), 1;

  // 2. The stack: the trackdrive mission of the rules with 2 laps, everything else default.
  fsd::mission::AutonomousSystemOptions options;
  options.mission = fsd::mission::mission_spec(fsd::mission::MissionKind::trackdrive);
  options.mission.laps = run.laps;
  options.vehicle = run.vehicle;
  auto stack = fsd::mission::AutonomousSystem::create(options);
  if (!stack) return std::fprintf(stderr, "stack: %s\n", stack.error().message().c_str()), 1;

  // 3. The AS start sequence before t = 0: ASMS on, EBS armed, mission selected (Ready),
  //    Go after the rules' 5 s in Ready, then the 3 s hold; the car may move at t = 0.
  fsd::mission::StackInput start;
  start.as.asms_on = start.as.ebs_armed = start.as.mission_selected = true;
  start.t_s = -(options.as.ready_min_s + options.as.driving_hold_s);
  (void)stack->step(start);
  start.as.go = true;
  start.t_s = -options.as.driving_hold_s;
  (void)stack->step(start);

  // 4. The run: the simulator calls driver.step() at 100 Hz until the car is at rest after its laps.
  StackDriver driver{*stack, run.sensors};
  const fsd::sim::RunResult r = fsd::sim::run(*scenario, driver, run);
  std::printf("%s: %s, %zu laps timed, %.1f s; stack: phase %s, fault %s, %d laps counted\n",
              track->name.c_str(), r.finished ? "finished" : r.dnf_reason.c_str(), r.laps.size(), r.time_s,
              std::string(to_string(driver.out.phase)).c_str(), std::string(to_string(driver.out.fault)).c_str(),
              driver.out.laps);
  for (std::size_t i = 0; i < r.laps.size(); ++i)
    std::printf("  lap %zu: %.2f s (%s)\n", i + 1, r.laps[i].time_s, i == 0 ? "mapping" : "racing");
  // The simulator's score: laps timed, cones down or out, off-course, distance from the centerline.
  std::printf("result finished %d\nresult laps_completed %zu\nresult cones_hit %d\nresult off_course %d\n"
              "result max_deviation_m %.3f\nresult stack_fault %d\n", r.finished ? 1 : 0, r.laps.size(),
              r.doo_total, r.off_course_total, r.max_lateral_error_m,
              driver.out.fault == fsd::mission::StackFault::none ? 0 : 1);
  return 0;
}
