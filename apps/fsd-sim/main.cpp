// SPDX-License-Identifier: MIT
// fsd-sim: the closed-loop simulator, the project's main job.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "fsd/closed_loop/camera_perception_driver.hpp"
#include "fsd/closed_loop/estimating_driver.hpp"
#include "fsd/closed_loop/mpc_driver.hpp"
#include "fsd/closed_loop/recording_stack_driver.hpp"
#include "fsd/closed_loop/rendered_car_cameras.hpp"
#include "fsd/closed_loop/sim_config.hpp"
#include "fsd/closed_loop/slam_driver.hpp"
#include "fsd/closed_loop/stack_driver.hpp"
#include "fsd/io/data_files.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/sim.hpp"
#include "json.hpp"
#include "report.hpp"
#include "stack_observer.hpp"
#include "summary_blocks.hpp"

namespace {

constexpr int kExitOk = 0, kExitDnf = 1, kExitBadInput = 2, kExitUsage = fsd::app::kExitUsage;

const char* kUsage =
    "usage: fsd-sim [--mission acceleration|skidpad|autocross|trackdrive]\n"
    "               [--track FILE|builtin:NAME|handbook|random|generated:FAMILY:SEED]\n"
    "               [--laps N] [--seed N] [--driver stack|oracle|mpc] [--estimator on|off] [--slam on|off]\n"
    "               [--perception sim|camera [--camera-scale K]] [--out DIR] [--record DIR [--dbc FILE]] [--quiet]\n"
    "               [--config FILE.yaml] [--print-config]\n"
    "Defaults: trackdrive, 10 laps, builtin:FSG19, seed 1, stack driver, --out out.\n"
    "Acceleration and skidpad default to the handbook layouts ('handbook'); 'random'\n"
    "generates a rules-compliant closed track from --seed; generated:FAMILY:SEED one layout of a\n"
    "track family (classic, wide, sparse, hairpins, timing_ahead, stray_cones, shuffled, mixed;\n"
    "docs/sim-tracks.md), independent of the sensor seed --seed.\n"
    "--driver oracle: pure pursuit on the true centerline (a reference). With it:\n"
    "  --estimator on (default): the vehicle EKF runs on the simulated sensors and the\n"
    "  oracle steers on its estimate; off: the oracle steers on the truth.\n"
    "  --slam on (default for trackdrive/autocross, needs the estimator): FastSLAM maps the\n"
    "  simulated cone detections with the EKF's velocities (map frozen after lap 1).\n"
    "--driver stack: the full stack (fsd::mission::AutonomousSystem: EKF, FastSLAM, gate tree,\n"
    "MPC from lap 2; the hard-coded path + MPC for acceleration and skidpad) on the simulated sensors.\n"
    "--driver mpc: the MPC (fsd::control) drives on the true state and the true centerline\n"
    "(the reference for the full stack; implies --estimator off --slam off).\n"
    "--perception camera: the cones come from rendered camera images instead of the statistical\n"
    "detector; slower. With the stack: the car's pipeline (fsd-car: two mono cameras, colour detector,\n"
    "ConeFitter) through the car's loop, --camera-scale K (default 0.5: 960x600); with the oracle\n"
    "(needs --slam on): stereo depth + ConeFitter.\n"
    "--detector classical|net (with --perception camera): the colour detector (default) or the\n"
    "CenterNet model through cv::dnn (--model FILE, default the shipped models/cone_centernet.onnx).\n"
    "--record DIR (with --driver stack): the stack runs on the car's CAN frames (fsd.dbc) and\n"
    "cone frames; writes DIR/can.log, cones.csv, states.csv, record.yaml, fsd.dbc for fsd-car --replay\n"
    "(with --perception camera also the rendered frames, DIR/cameras/left|right).\n"
    "Writes DIR/report.png, DIR/timeseries.csv, DIR/summary.json; with the stack also\n"
    "DIR/stack_trace.csv (its pose vs the truth per control step) and DIR/slam_map.csv (its\n"
    "final map, each cone matched to the true cones); the report shows both.\n"
    "--config FILE.yaml: vehicle, sensors, detector and stack options (docs/sim.md; config/sim/);\n"
    "--print-config prints the effective configuration (after --config) as YAML and exits.\n"
    "--help, --version: this text, the version (stdout, exit 0).\n"
    "Exit codes: 0 finished, 1 DNF, 2 usage error or bad input (nothing written), or --out /\n"
    "--record cannot be written (checked before the run; the message names the path and why).\n";

int bad_input(const std::string& why) {
  std::cerr << "fsd-sim: " << why << "\n";
  return kExitBadInput;
}

bool parse_long(const std::string& s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || end == s.c_str() || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

// The stack's end state: phase, fault, laps, map and the MPC's failures and restarts.
void print_stack_line(const char* label, const fsd::mission::StackOutput& last,
                      const fsd::mission::AutonomousSystem& stack) {
  std::printf("%s: phase %s, fault %s (%s), %d laps counted, centerline %zu points, MPC failures %d, restarts %d\n",
              label, std::string(fsd::mission::to_string(last.phase)).c_str(),
              std::string(fsd::mission::to_string(last.fault)).c_str(), last.reason, last.laps,
              stack.centerline().size(), stack.mpc_failures(), stack.mpc_restarts());
}

// The stack's end state for summary.json: what print_stack_line prints.
fsd::app::Json stack_end_json(const fsd::mission::StackOutput& last, const fsd::mission::AutonomousSystem& stack) {
  return {{"phase", fsd::mission::to_string(last.phase)}, {"fault", fsd::mission::to_string(last.fault)},
          {"reason", last.reason}, {"laps_counted", last.laps},
          {"mpc_failures", stack.mpc_failures()}, {"mpc_restarts", stack.mpc_restarts()}};
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto rc = fsd::app::help_or_version(argc, argv, "fsd-sim", kUsage)) return *rc;
  std::string mission = "trackdrive", track_arg, driver, out_dir = "out";  // driver: empty = the stack
  std::string detector = "classical", net_model;  // --perception camera: cone detector
  long laps = 10, seed = 1;
  bool quiet = false, laps_given = false, estimator = true, estimator_given = false, slam = true, slam_given = false;
  bool camera = false, detector_given = false;
  double camera_scale = 0.5;  // --perception camera with the stack: image scale of 1920x1200
  bool camera_scale_given = false;
  std::string record_dir, record_dbc;  // record_dbc empty: the shipped fsd.dbc
  std::string config_file;  // --config: empty = the built-in configuration
  bool print_config = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::cerr << "fsd-sim: " << name << " needs a value\n" << kUsage;
        std::exit(kExitUsage);
      }
      return argv[++i];
    };
    if (a == "--mission") mission = value("--mission");
    else if (a == "--track") track_arg = value("--track");
    else if (a == "--driver") driver = value("--driver");
    else if (a == "--out") out_dir = value("--out");
    else if (a == "--quiet") quiet = true;
    else if (a == "--record") record_dir = value("--record");
    else if (a == "--dbc") record_dbc = value("--dbc");
    else if (a == "--config") config_file = value("--config");
    else if (a == "--print-config") print_config = true;
    else if (a == "--estimator") {
      const std::string v = value("--estimator");
      if (v != "on" && v != "off") return bad_input("--estimator must be on or off");
      estimator = v == "on";
      estimator_given = true;
    }
    else if (a == "--detector") {
      detector = value("--detector");
      detector_given = true;
      if (detector != "classical" && detector != "net") return bad_input("--detector must be classical or net");
    }
    else if (a == "--model") net_model = value("--model");
    else if (a == "--camera-scale") {
      const std::string v = value("--camera-scale");
      char* end = nullptr;
      camera_scale = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(camera_scale >= 0.1 && camera_scale <= 1.0))
        return bad_input("--camera-scale must be a number in [0.1, 1], got '" + v + "'");
      camera_scale_given = true;
    }
    else if (a == "--perception") {
      const std::string v = value("--perception");
      if (v != "sim" && v != "camera") return bad_input("--perception must be sim or camera");
      camera = v == "camera";
    }
    else if (a == "--slam") {
      const std::string v = value("--slam");
      if (v != "on" && v != "off") return bad_input("--slam must be on or off");
      slam = v == "on";
      slam_given = true;
    }
    else if (a == "--laps") {
      if (!parse_long(value("--laps"), 1, 1000, laps)) return bad_input("--laps must be an integer in [1, 1000]");
      laps_given = true;
    } else if (a == "--seed") {
      if (!parse_long(value("--seed"), 0, 2147483647L, seed)) return bad_input("--seed must be an integer in [0, 2^31)");
    } else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return kExitOk;
    } else {
      std::cerr << "fsd-sim: unknown argument '" << a << "'\n" << kUsage;
      return kExitUsage;
    }
  }
  fsd::closed_loop::SimConfig sim_config;
  if (!config_file.empty()) {
    auto loaded = fsd::closed_loop::load_sim_config(config_file);
    if (!loaded) return bad_input(loaded.error().message());
    sim_config = std::move(*loaded);
  }
  if (print_config) {
    std::cout << fsd::closed_loop::sim_config_yaml(sim_config);
    return kExitOk;
  }
  // Output folders that could not be made fail here, before any work; they are created
  // after the input checks below (bad input writes nothing).
  if (out_dir.empty()) return bad_input("--out needs a folder name");
  for (const std::string* dir : {&out_dir, &record_dir})
    if (!dir->empty())
      if (const std::string why = fsd::app::check_output_dir(*dir); !why.empty()) return bad_input(why);
  const auto discipline = fsd::sim::parse_discipline(mission);
  if (!discipline) return bad_input("unknown mission '" + mission + "' (acceleration, skidpad, autocross, trackdrive)");
  const bool driver_given = !driver.empty();
  if (!driver_given) driver = "stack";
  if (driver != "oracle" && driver != "mpc" && driver != "stack")
    return bad_input("unknown driver '" + driver + "' (available: stack, oracle, mpc)");
  const bool mpc = driver == "mpc", stack = driver == "stack";
  // The stack runs its own EKF and FastSLAM: the oracle's module switches do not apply.
  if (stack && (estimator_given || slam_given || detector_given || !net_model.empty()))
    return bad_input(std::string(driver_given ? "" : "the default driver is the stack: ") +
                     "--estimator, --slam, --detector and --model configure --driver oracle "
                     "(the stack runs its own EKF and FastSLAM)");
  if (mpc && ((estimator_given && estimator) || (slam_given && slam) || camera))
    return bad_input("--driver mpc drives on the true state: --estimator on, --slam on and --perception camera do not apply");
  if (mpc) estimator = slam = false;
  if (stack) estimator = slam = false;  // the stack runs its own EKF and FastSLAM
  if (laps_given && *discipline != fsd::sim::Discipline::trackdrive)
    return bad_input("--laps only applies to trackdrive");

  // Track: a file, a built-in layout, or the discipline's default.
  const bool handbook_event =
      *discipline == fsd::sim::Discipline::acceleration || *discipline == fsd::sim::Discipline::skidpad;
  if (track_arg.empty()) track_arg = handbook_event ? "handbook" : "builtin:FSG19";
  fsd::Expected<fsd::Track> track = fsd::Status(fsd::StatusCode::internal, "no track");
  if (track_arg == "handbook") {
    if (!handbook_event) return bad_input("'handbook' layouts exist for acceleration and skidpad only");
    track = *discipline == fsd::sim::Discipline::acceleration ? fsd::sim::acceleration_layout()
                                                              : fsd::sim::skidpad_layout();
  } else if (track_arg == "random") {
    track = fsd::sim::generate_track(static_cast<std::uint64_t>(seed));
    if (track) track->name = "random-" + std::to_string(seed);
  } else if (track_arg.rfind("generated:", 0) == 0) {
    track = fsd::sim::generated_track(track_arg);
  } else if (track_arg.rfind("builtin:", 0) == 0) {
    track = fsd::io::builtin_track(track_arg.substr(8));
  } else if (auto file = fsd::io::read_track_file(track_arg); file) {
    for (const auto& w : file->warnings) std::cerr << "fsd-sim: warning: " << w << "\n";
    track = std::move(file->track);
  } else {
    track = file.error();
  }
  if (!track) return bad_input(track.error().message());

  fsd::sim::RunOptions opt;
  opt.laps = static_cast<int>(laps);
  opt.seed = static_cast<std::uint64_t>(seed);
  fsd::closed_loop::apply(sim_config, opt);
  std::string why;
  if (!opt.valid(&why)) return bad_input(why);
  auto scenario = fsd::sim::make_scenario(*track, *discipline, opt.vehicle);
  if (!scenario) return bad_input(scenario.error().message());

  auto oracle = fsd::sim::OracleDriver::create(*scenario->path, scenario->profile, opt.vehicle).value();
  // FastSLAM maps trackdrive/autocross (the acceleration/skidpad priors are not wired here yet).
  const bool mapping_event = !handbook_event;
  if (slam && slam_given && (!estimator || !mapping_event))
    return bad_input("--slam on needs --estimator on and a trackdrive/autocross mission");
  slam = slam && estimator && mapping_event;
  if (camera_scale_given && !(stack && camera))
    return bad_input("--camera-scale applies to --perception camera with --driver stack");
  if (camera && !stack && !slam)
    return bad_input("--perception camera with --driver oracle feeds FastSLAM: it needs --slam on (trackdrive/autocross)");
  if (!camera && (detector != "classical" || !net_model.empty()))
    return bad_input("--detector and --model apply to --perception camera");
  fsd::closed_loop::EstimatingDriver<fsd::sim::OracleDriver> estimating(oracle, opt.sensors);
  fsd::closed_loop::SimSlamOptions slam_options;
  slam_options.filter.particles = 60;  // as the closed-loop tests (docs/slam.md)
  if (*discipline == fsd::sim::Discipline::trackdrive) slam_options.freeze_after_m = scenario->path->length_m() + 5.0;
  fsd::closed_loop::SlamDriver<fsd::sim::OracleDriver> slamming(oracle, scenario->track, opt.sensors, slam_options);
  fsd::closed_loop::CameraPerceptionOptions camera_options;
  camera_options.seed = static_cast<std::uint32_t>(seed);
  if (camera && detector == "net") {
    if (net_model.empty()) {
      auto shipped = fsd::io::data_file("models/cone_centernet.onnx");
      if (!shipped) return bad_input("--detector net: " + shipped.error().message());
      net_model = shipped->string();
    }
    camera_options.net_model_path = net_model;
  }
  fsd::closed_loop::CameraPerceptionDriver<decltype(slamming)> seeing(slamming, scenario->track, camera_options);
  if (camera && !seeing.status().ok()) return bad_input("camera perception: " + seeing.status().to_string());
  // The MPC follows the true centerline, resampled into the spline fsd::planning provides.
  auto centerline = fsd::closed_loop::spline_of(*scenario->path);
  if (mpc && !centerline) return bad_input("centerline spline: " + centerline.error().message());
  auto mpc_driver = mpc ? fsd::closed_loop::MpcDriver::create(*centerline, opt.vehicle)
                        : fsd::Expected<fsd::closed_loop::MpcDriver>(fsd::Status(fsd::StatusCode::internal, "not used"));
  if (mpc && !mpc_driver) return bad_input("mpc: " + mpc_driver.error().message());
  // The full stack: fsd::mission::AutonomousSystem on the simulated sensors.
  fsd::mission::AutonomousSystemOptions stack_options;
  // The simulator's disciplines are named as the stack's missions.
  stack_options.mission = fsd::mission::mission_spec(*fsd::mission::parse_mission(fsd::sim::to_string(*discipline)));
  if (*discipline == fsd::sim::Discipline::trackdrive) stack_options.mission.laps = static_cast<int>(laps);
  fsd::closed_loop::apply(sim_config, stack_options);
  auto stack_driver = stack ? fsd::closed_loop::StackDriver::create(stack_options, opt.sensors)
                            : fsd::Expected<fsd::closed_loop::StackDriver>(fsd::Status(fsd::StatusCode::internal, "not used"));
  if (stack && !stack_driver) return bad_input("stack: " + stack_driver.error().message());
  // --record: the same stack behind the car's CAN mapping (fsd-car --replay DIR repeats it).
  // Camera perception with the stack runs that way too: the car's camera pipeline feeds the car's loop.
  const bool record = !record_dir.empty();
  if (record && !stack) return bad_input("--record DIR records the stack's inputs and commands: it needs --driver stack");
  const bool car_loop = record || (stack && camera);
  // Bad input writes nothing: the output folders are made only once every input is good.
  for (const std::string* dir : {&out_dir, &record_dir})
    if (!dir->empty())
      if (const std::string why = fsd::app::prepare_output_dir(*dir); !why.empty()) return bad_input(why);
  std::optional<fsd::closed_loop::RenderedCarCameras> car_cameras;
  if (record) {  // a new recording: no frames of an earlier one in DIR/cameras
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(record_dir) / "cameras", ec);
    if (ec) return bad_input("--record: cannot clear " + record_dir + "/cameras: " + ec.message());
  }
  if (stack && camera) {
    fsd::closed_loop::RenderedCarCameraOptions co;
    co.seed = static_cast<std::uint32_t>(seed);
    co.image_scale = camera_scale;
    co.latency_s = opt.sensors.cones.schedule.latency_s + 0.001;  // >= the simulator's (checked per frame)
    auto c = fsd::closed_loop::RenderedCarCameras::create(scenario->track, co, record_dir);
    if (!c) return bad_input("camera perception: " + c.error().message());
    car_cameras.emplace(std::move(*c));
  }
  fsd::car::RecordMeta record_meta;
  record_meta.mission = mission;
  record_meta.laps = stack_options.mission.laps;
  record_meta.track = track->name;
  record_meta.seed = seed;
  if (car_loop && record_dbc.empty()) {
    auto shipped = fsd::car::default_dbc_path();
    if (!shipped) return bad_input("--record: " + shipped.error().message());
    record_dbc = shipped->string();
  }
  auto recorder = car_loop ? fsd::closed_loop::RecordingStackDriver::create(stack_options, opt.sensors, opt.control_rate_hz,
                                                                    record_dbc, record_dir, record_meta,
                                                                    std::move(car_cameras))
                         : fsd::Expected<fsd::closed_loop::RecordingStackDriver>(fsd::Status(fsd::StatusCode::internal, "not used"));
  if (car_loop && !recorder) return bad_input("--record: " + recorder.error().message());

  const bool tty = isatty(fileno(stderr));
  int last_laps = -1;
  auto progress = [&](const fsd::sim::Progress& p) {
    if (quiet) return;
    if (tty) {
      const int width = 30;
      const int filled = p.laps_total > 0 ? width * p.laps_done / p.laps_total : 0;
      std::fprintf(stderr, "\r[%s%s] lap %d/%d  t %6.1f s  v %5.1f m/s", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), std::min(p.laps_done + 1, p.laps_total),
                   p.laps_total, p.t_s, p.speed_mps);
    } else if (p.laps_done != last_laps) {
      std::fprintf(stderr, "fsd-sim: t %.0f s, %d/%d laps done\n", p.t_s, p.laps_done, p.laps_total);
    }
    last_laps = p.laps_done;
  };

  const std::string driver_text = stack       ? "stack (EKF, FastSLAM, gate tree, MPC)"
                                  : mpc       ? "mpc on the true state"
                                  : estimator ? driver + " on the EKF estimate"
                                              : driver;
  if (!quiet)
    std::fprintf(stderr, "fsd-sim: %s on %s (%.0f m centerline, QSS bound %.2f s/lap), %s driver%s\n",
                 mission.c_str(), track->name.c_str(), scenario->path->length_m(), scenario->profile.flying_lap_s,
                 driver_text.c_str(), camera ? ", camera perception" : "");
  // The stack's pose beside the truth and its module failures, for the report.
  std::unique_ptr<fsd::app::StackObserver<fsd::closed_loop::StackDriver>> observed;
  std::unique_ptr<fsd::app::StackObserver<fsd::closed_loop::RecordingStackDriver>> observed_record;
  if (car_loop) observed_record = std::make_unique<fsd::app::StackObserver<fsd::closed_loop::RecordingStackDriver>>(*recorder);
  else if (stack) observed = std::make_unique<fsd::app::StackObserver<fsd::closed_loop::StackDriver>>(*stack_driver);
  const auto t0 = std::chrono::steady_clock::now();
  const fsd::sim::RunResult result = car_loop    ? fsd::sim::run(*scenario, *observed_record, opt, progress)
                                     : stack     ? fsd::sim::run(*scenario, *observed, opt, progress)
                                     : camera    ? fsd::sim::run(*scenario, seeing, opt, progress)
                                     : slam      ? fsd::sim::run(*scenario, slamming, opt, progress)
                                     : estimator ? fsd::sim::run(*scenario, estimating, opt, progress)
                                     : mpc       ? fsd::sim::run(*scenario, *mpc_driver, opt, progress)
                                                 : fsd::sim::run(*scenario, oracle, opt, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet && tty) std::fprintf(stderr, "\n");

  fsd::app::RunInfo info;
  info.mission = mission;
  info.track = track->name;
  info.driver = driver_text;
  info.seed = static_cast<unsigned long>(seed);
  info.realtime_factor = result.sim_time_s / std::max(wall, 1e-9);
  info.wall_s = wall;
  info.config = {{"path", config_file.empty() ? std::string("built-in") : config_file},
                 {"hash", fsd::closed_loop::sim_config_hash(sim_config)}};
  info.reference = fsd::app::race_reference(*scenario, opt.vehicle);  // trackdrive/autocross: the minimum-time lap
  if (estimator) {
    const auto& est = slam ? slamming.estimator() : estimating;
    info.estimation = fsd::app::estimation_json(est.errors(), est.ekf());
  }
  if (slam) {
    info.slam = fsd::app::slam_json(slamming.finish(), slamming.slam().size());
    slamming.slam().for_each_best_landmark([&](const fsd::slam::Landmark& l) {
      if (l.n_seen >= 2) info.slam_map.push_back(l.mean);
    });
  }
  if (mpc) info.control = fsd::app::control_json(mpc_driver->stats());
  if (camera) info.perception = stack ? fsd::app::car_camera_json(recorder->cameras()->counts())
                                      : fsd::app::camera_perception_json(seeing.stats());
  const fsd::mission::AutonomousSystem* the_stack =
      car_loop ? &observed_record->stack() : stack ? &observed->stack() : nullptr;
  const fsd::closed_loop::ModuleFailureLog* failures =
      car_loop ? &observed_record->failures() : stack ? &observed->failures() : nullptr;
  fsd::app::StackView stack_view;
  if (the_stack) {
    stack_view.trace = car_loop ? &observed_record->trace() : &observed->trace();
    stack_view.truth = fsd::sim::world_cones(scenario->track);
    fsd::app::score_stack_map(*the_stack, stack_view);
    stack_view.modules_text = "stack modules:\n" + fsd::app::stack_modules_text(*the_stack, failures);
    info.stack = &stack_view;
  }
  std::cout << fsd::app::results_table(result, info);
  if (slam) {
    const auto& s = slamming.errors();
    std::printf("slam (FastSLAM, %zu particles, map frozen after lap 1: %s): map RMSE %.3f m, pose error p95 %.3f m, "
                "%zu mapped, %zu duplicates, %zu missed, %zu false\n",
                slamming.slam().size(), s.frozen ? "yes" : "no", s.map_at_freeze.rmse_m,
                fsd::closed_loop::SlamErrors::percentile(s.all_pose_errors(), 0.95), s.map_at_freeze.mapped,
                s.map_at_freeze.duplicates, s.map_at_freeze.missed, s.map_at_freeze.false_cones);
  }
  if (car_loop) {
    const auto& l = recorder->loop();
    print_stack_line("stack (through the car's CAN loop)", l.last(), l.stack());
    if (const auto st = recorder->finish(); !st.ok()) return bad_input("--record: " + st.to_string());
    if (record)
      std::printf("record: %s (%lld ticks, %zu cone frames%s; rx %s)\n", record_dir.c_str(),
                  static_cast<long long>(recorder->meta().ticks), recorder->cone_frames(),
                  camera ? ", rendered frames in cameras/" : "", l.counts().summary().c_str());
  } else if (stack) {
    const auto& st = *stack_driver;
    print_stack_line("stack", st.last(), st.stack());
  }
  if (the_stack) {
    std::fputs(fsd::app::stack_modules_text(*the_stack, failures).c_str(), stdout);
    const fsd::app::PathErrors pe = fsd::app::path_errors(*stack_view.trace);
    const auto& m = stack_view.map_errors;
    std::printf("stack pose vs truth: RMSE %.3f m, p95 %.3f m, max %.3f m, heading RMSE %.4f rad; map: RMSE %.3f m, "
                "%zu mapped, %zu duplicates, %zu missed, %zu false (of %zu true cones)\n",
                pe.position_rmse_m, pe.position_p95_m, pe.position_max_m, pe.heading_rmse_rad, m.rmse_m, m.mapped,
                m.duplicates, m.missed, m.false_cones, stack_view.truth.size());
  }
  if (mpc) {
    const auto& c = mpc_driver->stats();
    std::printf("control (MPC, RTI-SQP + Riccati interior point, H=40): solve median %.2f ms, max %.2f ms, "
                "%d failures, %d of %zu QPs stopped at the iteration limit\n",
                c.median_ms(), c.max_ms(), c.failures, c.max_iteration_solves, c.solve_ms.size());
  }
  if (camera && stack) {
    const auto& n = recorder->cameras()->counts();
    std::printf("perception (the car's 2 mono cameras, colour detector + ConeFitter): %ld images, %ld cone frames, "
                "%ld detections, %ld failed fits, %ld cones, processing max %.1f ms\n",
                n.frames, n.cone_frames, n.detections, n.failed_fits, n.cones, n.max_processing_ms);
  } else if (camera) {
    const auto& c = seeing.stats();
    std::printf("perception (2 rendered cameras, %s + ConeFitter): %ld frames, recall %.1f %%, "
                "position error median %.2f m p95 %.2f m, %ld false, %ld colour errors, frame median %.1f ms\n",
                detector == "net" ? "CenterNet (cv::dnn)" : "colour detector", c.frames, 100.0 * c.recall(), fsd::closed_loop::CameraPerceptionStats::percentile(c.position_error_m, 0.5),
                fsd::closed_loop::CameraPerceptionStats::percentile(c.position_error_m, 0.95), c.false_cones, c.colour_errors,
                fsd::closed_loop::CameraPerceptionStats::percentile(c.frame_ms, 0.5));
  }
  if (estimator) {
    const auto& e = slam ? slamming.estimator().errors() : estimating.errors();
    std::printf("estimator (EKF on simulated sensors, oracle steers on it): RMSE vx %.3f m/s, vy %.3f m/s, "
                "r %.4f rad/s, position %.3f m, heading %.4f rad; NEES in 95%% bounds %.0f%%\n",
                e.rmse_vx(), e.rmse_vy(), e.rmse_r(), e.rmse_pos(), e.rmse_yaw(), 100.0 * e.nees_in_bounds_fraction());
  }

  const std::filesystem::path out(out_dir);
  fsd::app::Json summary = fsd::app::summary_json(*scenario, result, info);
  if (the_stack) {  // per-module timings, failures
    summary["modules"] = fsd::app::stack_modules_json(*the_stack, failures);
    summary["stack"] = stack_end_json(car_loop ? recorder->loop().last() : stack_driver->last(), *the_stack);
  }
  std::vector<std::pair<const char*, std::string>> files{{"summary.json", fsd::app::json_text(summary) + "\n"},
                                                         {"timeseries.csv", fsd::app::timeseries_csv(result)}};
  if (the_stack) {
    files.emplace_back("stack_trace.csv", fsd::app::stack_trace_csv(*stack_view.trace));
    files.emplace_back("slam_map.csv", fsd::app::slam_map_csv(stack_view));
    files.emplace_back("true_cones.csv", fsd::app::true_cones_csv(stack_view));
  }
  for (const auto& [name, text] : files)
    if (const std::string why = fsd::app::write_text_file(out / name, text); !why.empty()) return bad_input(why);
  if (!fsd::app::write_report_png(*scenario, result, info, out / "report.png"))
    return bad_input("cannot write " + (out / "report.png").string());
  std::cout << "report: " << (out / "report.png").string() << ", " << (out / "timeseries.csv").string() << ", "
            << (out / "summary.json").string() << "\n";
  return result.finished ? kExitOk : kExitDnf;
}
