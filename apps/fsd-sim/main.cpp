// SPDX-License-Identifier: MIT
// fsd-sim: the closed-loop simulator, the project's main job.
#include <unistd.h>

#include <CLI/CLI.hpp>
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

constexpr int kExitOk = 0, kExitDnf = 1, kExitBadInput = 2;

// The flags' meaning beyond their one-line descriptions (printed after the option list).
const char* kNotes =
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
    "--detector classical|net (with --perception camera, either driver): the colour detector (default)\n"
    "or the CenterNet model through cv::dnn (--model FILE, default the shipped models/cone_centernet.onnx).\n"
    "--record DIR (with --driver stack): the stack runs on the car's CAN frames (fsd.dbc) and\n"
    "cone frames; writes DIR/can.log, cones.csv, states.csv, record.yaml, fsd.dbc for fsd-car --replay\n"
    "(with --perception camera also the rendered frames, DIR/cameras/left|right).\n"
    "Writes DIR/report.png, DIR/timeseries.csv, DIR/summary.json; with the stack also\n"
    "DIR/stack_trace.csv (its pose vs the truth per control step) and DIR/slam_map.csv (its\n"
    "final map, each cone matched to the true cones), which the report shows, and\n"
    "DIR/true_cones.csv (the cones the simulator drove with, by slam_map.csv's true_index).\n"
    "--config FILE.yaml: vehicle, sensors, detector and stack options (docs/sim.md; config/sim/);\n"
    "--print-config prints the effective configuration (after --config) as YAML and exits.\n"
    "Exit codes: 0 finished, 1 DNF, 2 usage error or bad input (nothing written), or --out /\n"
    "--record cannot be written (checked before the run; the message names the path and why).\n";

int bad_input(const std::string& why) {
  std::cerr << "fsd-sim: " << why << "\n";
  return kExitBadInput;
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

// The command line, as given; the resolved run (driver, modules) is Plan.
struct SimArgs {
  std::string mission = "trackdrive", track, driver, out_dir = "out";  // driver: empty = the stack
  std::string estimator = "on", slam = "on", perception = "sim";
  std::string detector = "classical", net_model;  // --perception camera: cone detector
  long laps = 10, seed = 1;
  double camera_scale = 0.5;  // --perception camera with the stack: image scale of 1920x1200
  std::string record_dir, record_dbc;  // record_dbc empty: the shipped fsd.dbc
  std::string config_file;             // --config: empty = the built-in configuration
  bool quiet = false, print_config = false;
  bool laps_given = false, estimator_given = false, slam_given = false;
  bool camera_scale_given = false;
};

// The options; a flag that only configures another one `needs` it (CLI11 refuses it alone).
void add_options(CLI::App& app, SimArgs& a) {
  app.add_option("--mission", a.mission, "acceleration|skidpad|autocross|trackdrive (default trackdrive)");
  app.add_option("--track", a.track, "FILE|builtin:NAME|handbook|random|generated:FAMILY:SEED");
  app.add_option("--laps", a.laps, "trackdrive laps (default 10)")->check(fsd::app::integer_in(1, 1000));
  app.add_option("--seed", a.seed, "sensor noise seed (default 1)")->check(fsd::app::integer_in(0, 2147483647L, "[0, 2^31)"));
  app.add_option("--driver", a.driver, "stack|oracle|mpc (default stack)");
  app.add_option("--estimator", a.estimator, "on|off, with --driver oracle")->check(fsd::app::one_of({"on", "off"}));
  app.add_option("--slam", a.slam, "on|off, with --driver oracle")->check(fsd::app::one_of({"on", "off"}));
  auto* perception = app.add_option("--perception", a.perception, "sim|camera (default sim)")
                         ->check(fsd::app::one_of({"sim", "camera"}));
  app.add_option("--camera-scale", a.camera_scale, "camera image scale with the stack (default 0.5)")
      ->check(fsd::app::number_in(0.1, 1.0))
      ->needs(perception);
  auto* detector = app.add_option("--detector", a.detector, "classical|net, with --perception camera")
                       ->check(fsd::app::one_of({"classical", "net"}))
                       ->needs(perception);
  app.add_option("--model", a.net_model, "the --detector net ONNX model")->needs(perception)->needs(detector);
  app.add_option("--out", a.out_dir, "output folder (default out)");
  auto* record = app.add_option("--record", a.record_dir, "record the stack's inputs for fsd-car --replay");
  app.add_option("--dbc", a.record_dbc, "the DBC of the recording (default the shipped fsd.dbc)")->needs(record);
  app.add_flag("--quiet", a.quiet, "no progress on stderr");
  app.add_option("--config", a.config_file, "vehicle, sensors, detector and stack options (YAML)");
  app.add_flag("--print-config", a.print_config, "print the effective configuration as YAML and exit");
}

// The resolved run: which driver and which of the oracle's modules.
struct Plan {
  fsd::sim::Discipline discipline{};
  std::string driver;
  bool stack = false, mpc = false, estimator = false, slam = false, camera = false;
  bool record = false, car_loop = false;
  bool handbook_event() const {
    return discipline == fsd::sim::Discipline::acceleration || discipline == fsd::sim::Discipline::skidpad;
  }
};

// The stack runs its own EKF and FastSLAM: the oracle's module switches do not apply to it;
// the MPC drives on the true state: no estimator, SLAM or camera.
std::string check_driver_switches(const SimArgs& a, const Plan& p) {
  if (p.stack && (a.estimator_given || a.slam_given))
    return std::string(a.driver.empty() ? "the default driver is the stack: " : "") +
           "--estimator and --slam configure --driver oracle (the stack runs its own EKF and FastSLAM)";
  if (p.mpc && ((a.estimator_given && a.estimator == "on") || (a.slam_given && a.slam == "on") || p.camera))
    return "--driver mpc drives on the true state: --estimator on, --slam on and --perception camera do not apply";
  return {};
}

// FastSLAM maps trackdrive/autocross (the acceleration/skidpad priors are not wired here
// yet) on the EKF's velocities; the oracle's camera perception feeds FastSLAM; the image
// scale and --record belong to the stack's car loop; --laps only counts in trackdrive.
std::string check_modules(const SimArgs& a, const Plan& p) {
  if (a.laps_given && p.discipline != fsd::sim::Discipline::trackdrive) return "--laps only applies to trackdrive";
  if (a.slam_given && a.slam == "on" && (!p.estimator || p.handbook_event()))
    return "--slam on needs --estimator on and a trackdrive/autocross mission";
  if (a.camera_scale_given && !(p.stack && p.camera))
    return "--camera-scale applies to --perception camera with --driver stack";
  if (p.camera && !p.stack && !p.slam)
    return "--perception camera with --driver oracle feeds FastSLAM: it needs --slam on (trackdrive/autocross)";
  if (!p.camera && (a.detector != "classical" || !a.net_model.empty()))
    return "--detector and --model apply to --perception camera";
  if (p.record && !p.stack) return "--record DIR records the stack's inputs and commands: it needs --driver stack";
  return {};
}

// The driver and modules the flags select, or why the flags do not fit together.
fsd::Expected<Plan> make_plan(const SimArgs& a) {
  const auto discipline = fsd::sim::parse_discipline(a.mission);
  if (!discipline)
    return fsd::Status(fsd::StatusCode::invalid_argument,
                       "unknown mission '" + a.mission + "' (acceleration, skidpad, autocross, trackdrive)");
  Plan p;
  p.discipline = *discipline;
  p.driver = a.driver.empty() ? "stack" : a.driver;
  if (p.driver != "oracle" && p.driver != "mpc" && p.driver != "stack")
    return fsd::Status(fsd::StatusCode::invalid_argument, "unknown driver '" + p.driver + "' (available: stack, oracle, mpc)");
  p.mpc = p.driver == "mpc";
  p.stack = p.driver == "stack";
  p.camera = a.perception == "camera";
  p.record = !a.record_dir.empty();
  if (const std::string why = check_driver_switches(a, p); !why.empty())
    return fsd::Status(fsd::StatusCode::invalid_argument, why);
  p.estimator = !p.mpc && !p.stack && a.estimator == "on";  // the stack runs its own EKF and FastSLAM
  p.slam = !p.mpc && !p.stack && a.slam == "on" && p.estimator && !p.handbook_event();
  if (const std::string why = check_modules(a, p); !why.empty()) return fsd::Status(fsd::StatusCode::invalid_argument, why);
  // Camera perception with the stack runs through the car's loop, as --record does.
  p.car_loop = p.record || (p.stack && p.camera);
  return p;
}

// Track: a file, a built-in layout, or the discipline's default.
fsd::Expected<fsd::Track> load_track(std::string arg, const Plan& p, long seed) {
  if (arg.empty()) arg = p.handbook_event() ? "handbook" : "builtin:FSG19";
  if (arg == "handbook") {
    if (!p.handbook_event())
      return fsd::Status(fsd::StatusCode::invalid_argument, "'handbook' layouts exist for acceleration and skidpad only");
    return p.discipline == fsd::sim::Discipline::acceleration ? fsd::sim::acceleration_layout() : fsd::sim::skidpad_layout();
  }
  if (arg == "random") {
    auto track = fsd::sim::generate_track(static_cast<std::uint64_t>(seed));
    if (track) track->name = "random-" + std::to_string(seed);
    return track;
  }
  if (arg.rfind("generated:", 0) == 0) return fsd::sim::generated_track(arg);
  if (arg.rfind("builtin:", 0) == 0) return fsd::io::builtin_track(arg.substr(8));
  auto file = fsd::io::read_track_file(arg);
  if (!file) return file.error();
  for (const auto& w : file->warnings) std::cerr << "fsd-sim: warning: " << w << "\n";
  return std::move(file->track);
}

fsd::closed_loop::SimSlamOptions slam_options(const fsd::sim::Scenario& sc) {
  fsd::closed_loop::SimSlamOptions o;
  o.filter.particles = 60;  // as the closed-loop tests (docs/slam.md)
  if (sc.discipline == fsd::sim::Discipline::trackdrive) o.freeze_after_m = sc.path->length_m() + 5.0;
  return o;
}

template <class T>
fsd::Expected<T> not_used() {
  return fsd::Status(fsd::StatusCode::internal, "not used");
}

using Oracle = fsd::sim::OracleDriver;
using RecordingObserver = fsd::app::StackObserver<fsd::closed_loop::RecordingStackDriver>;
using StackObserver = fsd::app::StackObserver<fsd::closed_loop::StackDriver>;

// Every driver the simulator can run, wired to each other (the modules wrap the oracle);
// only the plan's one is driven. Not movable: the wrappers keep references.
struct Drivers {
  Oracle oracle;
  fsd::closed_loop::EstimatingDriver<Oracle> estimating;
  fsd::closed_loop::SlamDriver<Oracle> slamming;
  fsd::closed_loop::CameraPerceptionDriver<fsd::closed_loop::SlamDriver<Oracle>> seeing;
  fsd::Expected<fsd::closed_loop::MpcDriver> mpc = not_used<fsd::closed_loop::MpcDriver>();
  fsd::Expected<fsd::closed_loop::StackDriver> stack = not_used<fsd::closed_loop::StackDriver>();
  fsd::Expected<fsd::closed_loop::RecordingStackDriver> recorder = not_used<fsd::closed_loop::RecordingStackDriver>();
  fsd::mission::AutonomousSystemOptions stack_options;
  // The stack's pose beside the truth and its module failures, for the report.
  std::unique_ptr<StackObserver> observed;
  std::unique_ptr<RecordingObserver> observed_record;
  Drivers(Oracle o, const fsd::sim::Scenario& sc, const fsd::sim::RunOptions& opt,
          const fsd::closed_loop::CameraPerceptionOptions& camera)
      : oracle(std::move(o)),
        estimating(oracle, opt.sensors),
        slamming(oracle, sc.track, opt.sensors, slam_options(sc)),
        seeing(slamming, sc.track, camera) {}
  Drivers(const Drivers&) = delete;
  Drivers& operator=(const Drivers&) = delete;
};

// Everything one run needs, checked: the configuration, track, scenario and options.
struct Setup {
  fsd::closed_loop::SimConfig config;
  Plan plan;
  fsd::Track track;
  fsd::sim::Scenario scenario;
  fsd::sim::RunOptions opt;
};

fsd::Expected<Setup> make_setup(const SimArgs& a, fsd::closed_loop::SimConfig config) {
  auto plan = make_plan(a);
  if (!plan) return plan.error();
  auto track = load_track(a.track, *plan, a.seed);
  if (!track) return track.error();
  fsd::sim::RunOptions opt;
  opt.laps = static_cast<int>(a.laps);
  opt.seed = static_cast<std::uint64_t>(a.seed);
  fsd::closed_loop::apply(config, opt);
  if (std::string why; !opt.valid(&why)) return fsd::Status(fsd::StatusCode::invalid_argument, why);
  auto scenario = fsd::sim::make_scenario(*track, plan->discipline, opt.vehicle);
  if (!scenario) return scenario.error();
  return Setup{std::move(config), *plan, std::move(*track), std::move(*scenario), opt};
}

// The ONNX file of --detector net (default the shipped model); empty for the colour detector.
fsd::Expected<std::string> net_model(const SimArgs& a, const Plan& p) {
  if (!p.camera || a.detector != "net") return std::string();
  if (!a.net_model.empty()) return a.net_model;
  auto shipped = fsd::io::data_file("models/cone_centernet.onnx");
  if (!shipped) return fsd::Status(fsd::StatusCode::not_found, "--detector net: " + shipped.error().message());
  return shipped->string();
}

// The camera perception options of the oracle's pipeline.
fsd::Expected<fsd::closed_loop::CameraPerceptionOptions> camera_options(const SimArgs& a, const Plan& p) {
  fsd::closed_loop::CameraPerceptionOptions o;
  o.seed = static_cast<std::uint32_t>(a.seed);
  auto model = net_model(a, p);
  if (!model) return model.error();
  o.net_model_path = *model;
  return o;
}

// The oracle and its modules, the MPC and the stack as the plan needs them.
fsd::Expected<std::unique_ptr<Drivers>> make_drivers(const SimArgs& a, const Setup& s) {
  const Plan& p = s.plan;
  auto camera = camera_options(a, p);
  if (!camera) return camera.error();
  auto oracle = Oracle::create(*s.scenario.path, s.scenario.profile, s.opt.vehicle).value();
  auto d = std::make_unique<Drivers>(std::move(oracle), s.scenario, s.opt, *camera);
  auto fail = [](const std::string& why) { return fsd::Status(fsd::StatusCode::invalid_argument, why); };
  if (p.camera && !d->seeing.status().ok()) return fail("camera perception: " + d->seeing.status().to_string());
  if (p.mpc) {  // the MPC follows the true centerline, resampled into the spline fsd::planning provides
    auto centerline = fsd::closed_loop::spline_of(*s.scenario.path);
    if (!centerline) return fail("centerline spline: " + centerline.error().message());
    d->mpc = fsd::closed_loop::MpcDriver::create(*centerline, s.opt.vehicle);
    if (!d->mpc) return fail("mpc: " + d->mpc.error().message());
  }
  // The full stack: fsd::mission::AutonomousSystem on the simulated sensors; the
  // simulator's disciplines are named as the stack's missions.
  auto& so = d->stack_options;
  so.mission = fsd::mission::mission_spec(*fsd::mission::parse_mission(fsd::sim::to_string(p.discipline)));
  if (p.discipline == fsd::sim::Discipline::trackdrive) so.mission.laps = static_cast<int>(a.laps);
  fsd::closed_loop::apply(s.config, so);
  if (p.stack && !p.car_loop) {
    d->stack = fsd::closed_loop::StackDriver::create(so, s.opt.sensors);
    if (!d->stack) return fail("stack: " + d->stack.error().message());
    d->observed = std::make_unique<StackObserver>(*d->stack);
  }
  return d;
}

// --record and the stack's camera perception: the stack behind the car's CAN mapping
// (fsd-car --replay DIR repeats it). A new recording holds no frames of an earlier one.
fsd::Status make_car_loop(SimArgs& a, const Setup& s, Drivers& d) {
  auto fail = [](const std::string& why) { return fsd::Status(fsd::StatusCode::invalid_argument, why); };
  std::optional<fsd::closed_loop::RenderedCarCameras> car_cameras;
  if (s.plan.record) {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(a.record_dir) / "cameras", ec);
    if (ec) return fail("--record: cannot clear " + a.record_dir + "/cameras: " + ec.message());
  }
  if (s.plan.camera) {
    fsd::closed_loop::RenderedCarCameraOptions co;
    co.seed = static_cast<std::uint32_t>(a.seed);
    co.image_scale = a.camera_scale;
    co.latency_s = s.opt.sensors.cones.schedule.latency_s + 0.001;  // >= the simulator's (checked per frame)
    auto model = net_model(a, s.plan);
    if (!model) return fail(model.error().message());
    co.centernet_model = *model;
    auto c = fsd::closed_loop::RenderedCarCameras::create(s.scenario.track, co, a.record_dir);
    if (!c) return fail("camera perception: " + c.error().message());
    car_cameras.emplace(std::move(*c));
  }
  fsd::car::RecordMeta meta;
  meta.mission = a.mission;
  meta.laps = d.stack_options.mission.laps;
  meta.track = s.track.name;
  meta.seed = a.seed;
  if (a.record_dbc.empty()) {
    auto shipped = fsd::car::default_dbc_path();
    if (!shipped) return fail("--record: " + shipped.error().message());
    a.record_dbc = shipped->string();
  }
  d.recorder = fsd::closed_loop::RecordingStackDriver::create(d.stack_options, s.opt.sensors, s.opt.control_rate_hz,
                                                              a.record_dbc, a.record_dir, meta, std::move(car_cameras));
  if (!d.recorder) return fail("--record: " + d.recorder.error().message());
  d.observed_record = std::make_unique<RecordingObserver>(*d.recorder);
  return {};
}

std::string driver_text(const Plan& p) {
  return p.stack ? "stack (EKF, FastSLAM, gate tree, MPC)" : p.mpc ? "mpc on the true state"
         : p.estimator                                             ? p.driver + " on the EKF estimate"
                                                                   : p.driver;
}

// The closed loop with the plan's driver; a progress bar on a terminal, one line per lap otherwise.
fsd::sim::RunResult drive(const SimArgs& a, const Setup& s, Drivers& d) {
  const Plan& p = s.plan;
  const bool tty = isatty(fileno(stderr));
  int last_laps = -1;
  auto progress = [&](const fsd::sim::Progress& pr) {
    if (a.quiet) return;
    if (tty) {
      const int width = 30;
      const int filled = pr.laps_total > 0 ? width * pr.laps_done / pr.laps_total : 0;
      std::fprintf(stderr, "\r[%s%s] lap %d/%d  t %6.1f s  v %5.1f m/s", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), std::min(pr.laps_done + 1, pr.laps_total),
                   pr.laps_total, pr.t_s, pr.speed_mps);
    } else if (pr.laps_done != last_laps) {
      std::fprintf(stderr, "fsd-sim: t %.0f s, %d/%d laps done\n", pr.t_s, pr.laps_done, pr.laps_total);
    }
    last_laps = pr.laps_done;
  };
  if (!a.quiet)
    std::fprintf(stderr, "fsd-sim: %s on %s (%.0f m centerline, QSS bound %.2f s/lap), %s driver%s\n", a.mission.c_str(),
                 s.track.name.c_str(), s.scenario.path->length_m(), s.scenario.profile.flying_lap_s,
                 driver_text(p).c_str(), p.camera ? ", camera perception" : "");
  const auto& sc = s.scenario;
  fsd::sim::RunResult result = p.car_loop    ? fsd::sim::run(sc, *d.observed_record, s.opt, progress)
                               : p.stack     ? fsd::sim::run(sc, *d.observed, s.opt, progress)
                               : p.camera    ? fsd::sim::run(sc, d.seeing, s.opt, progress)
                               : p.slam      ? fsd::sim::run(sc, d.slamming, s.opt, progress)
                               : p.estimator ? fsd::sim::run(sc, d.estimating, s.opt, progress)
                               : p.mpc       ? fsd::sim::run(sc, *d.mpc, s.opt, progress)
                                             : fsd::sim::run(sc, d.oracle, s.opt, progress);
  if (!a.quiet && tty) std::fprintf(stderr, "\n");
  return result;
}

// What the report and summary.json show besides the run: the modules' figures, the stack's view.
struct Outcome {
  fsd::app::RunInfo info;
  fsd::app::StackView stack_view;
  const fsd::mission::AutonomousSystem* stack = nullptr;
  const fsd::closed_loop::ModuleFailureLog* failures = nullptr;
};

void collect(const SimArgs& a, const Setup& s, Drivers& d, Outcome& out) {
  const Plan& p = s.plan;
  auto& info = out.info;
  info.config = {{"path", a.config_file.empty() ? std::string("built-in") : a.config_file},
                 {"hash", fsd::closed_loop::sim_config_hash(s.config)}};
  info.reference = fsd::app::race_reference(s.scenario, s.opt.vehicle);  // trackdrive/autocross: the minimum-time lap
  if (p.estimator) {
    const auto& est = p.slam ? d.slamming.estimator() : d.estimating;
    info.estimation = fsd::app::estimation_json(est.errors(), est.ekf());
  }
  if (p.slam) {
    info.slam = fsd::app::slam_json(d.slamming.finish(), d.slamming.slam().size());
    d.slamming.slam().for_each_best_landmark([&](const fsd::slam::Landmark& l) {
      if (l.n_seen >= 2) info.slam_map.push_back(l.mean);
    });
  }
  if (p.mpc) info.control = fsd::app::control_json(d.mpc->stats());
  if (p.camera)
    info.perception = p.stack ? fsd::app::car_camera_json(d.recorder->cameras()->counts(), d.recorder->cameras()->detector_name())
                              : fsd::app::camera_perception_json(d.seeing.stats());
  out.stack = p.car_loop ? &d.observed_record->stack() : p.stack ? &d.observed->stack() : nullptr;
  out.failures = p.car_loop ? &d.observed_record->failures() : p.stack ? &d.observed->failures() : nullptr;
  if (out.stack) {
    out.stack_view.trace = p.car_loop ? &d.observed_record->trace() : &d.observed->trace();
    out.stack_view.truth = fsd::sim::world_cones(s.scenario.track);
    fsd::app::score_stack_map(*out.stack, out.stack_view);
    out.stack_view.modules_text = "stack modules:\n" + fsd::app::stack_modules_text(*out.stack, out.failures);
    info.stack = &out.stack_view;
  }
}

// The stack's and the MPC's lines after the results table; finishes the recording.
fsd::Status print_stack_and_control(const SimArgs& a, const Plan& p, Drivers& d, const Outcome& out) {
  if (p.car_loop) {
    const auto& l = d.recorder->loop();
    print_stack_line("stack (through the car's CAN loop)", l.last(), l.stack());
    if (const auto st = d.recorder->finish(); !st.ok())
      return fsd::Status(fsd::StatusCode::internal, "--record: " + st.to_string());
    if (p.record)
      std::printf("record: %s (%lld ticks, %zu cone frames%s; rx %s)\n", a.record_dir.c_str(),
                  static_cast<long long>(d.recorder->meta().ticks), d.recorder->cone_frames(),
                  p.camera ? ", rendered frames in cameras/" : "", l.counts().summary().c_str());
  } else if (p.stack) {
    print_stack_line("stack", d.stack->last(), d.stack->stack());
  }
  if (out.stack) {
    std::fputs(fsd::app::stack_modules_text(*out.stack, out.failures).c_str(), stdout);
    const fsd::app::PathErrors pe = fsd::app::path_errors(*out.stack_view.trace);
    const auto& m = out.stack_view.map_errors;
    std::printf("stack pose vs truth: RMSE %.3f m, p95 %.3f m, max %.3f m, heading RMSE %.4f rad; map: RMSE %.3f m, "
                "%zu mapped, %zu duplicates, %zu missed, %zu false (of %zu true cones)\n",
                pe.position_rmse_m, pe.position_p95_m, pe.position_max_m, pe.heading_rmse_rad, m.rmse_m, m.mapped,
                m.duplicates, m.missed, m.false_cones, out.stack_view.truth.size());
  }
  if (p.mpc) {
    const auto& c = d.mpc->stats();
    std::printf("control (MPC, RTI-SQP + Riccati interior point, H=40): solve median %.2f ms, max %.2f ms, "
                "%d failures, %d of %zu QPs stopped at the iteration limit\n",
                c.median_ms(), c.max_ms(), c.failures, c.max_iteration_solves, c.solve_ms.size());
  }
  return {};
}

// The SLAM, perception and estimator lines after the results table.
void print_modules(const SimArgs& a, const Plan& p, Drivers& d) {
  if (p.slam) {
    const auto& s = d.slamming.errors();
    std::printf("slam (FastSLAM, %zu particles, map frozen after lap 1: %s): map RMSE %.3f m, pose error p95 %.3f m, "
                "%zu mapped, %zu duplicates, %zu missed, %zu false\n",
                d.slamming.slam().size(), s.frozen ? "yes" : "no", s.map_at_freeze.rmse_m,
                fsd::closed_loop::SlamErrors::percentile(s.all_pose_errors(), 0.95), s.map_at_freeze.mapped,
                s.map_at_freeze.duplicates, s.map_at_freeze.missed, s.map_at_freeze.false_cones);
  }
  using Stats = fsd::closed_loop::CameraPerceptionStats;
  if (p.camera && p.stack) {
    const auto& n = d.recorder->cameras()->counts();
    std::printf("perception (the car's 2 mono cameras, %s detector + ConeFitter): %ld images, %ld cone frames, "
                "%ld detections, %ld failed fits, %ld cones, processing max %.1f ms\n",
                d.recorder->cameras()->detector_name(), n.frames, n.cone_frames, n.detections, n.failed_fits, n.cones,
                n.max_processing_ms);
  } else if (p.camera) {
    const auto& c = d.seeing.stats();
    std::printf("perception (2 rendered cameras, %s + ConeFitter): %ld frames, recall %.1f %%, "
                "position error median %.2f m p95 %.2f m, %ld false, %ld colour errors, frame median %.1f ms\n",
                a.detector == "net" ? "CenterNet (cv::dnn)" : "colour detector", c.frames, 100.0 * c.recall(),
                Stats::percentile(c.position_error_m, 0.5), Stats::percentile(c.position_error_m, 0.95), c.false_cones,
                c.colour_errors, Stats::percentile(c.frame_ms, 0.5));
  }
  if (p.estimator) {
    const auto& e = p.slam ? d.slamming.estimator().errors() : d.estimating.errors();
    std::printf("estimator (EKF on simulated sensors, oracle steers on it): RMSE vx %.3f m/s, vy %.3f m/s, "
                "r %.4f rad/s, position %.3f m, heading %.4f rad; NEES in 95%% bounds %.0f%%\n",
                e.rmse_vx(), e.rmse_vy(), e.rmse_r(), e.rmse_pos(), e.rmse_yaw(), 100.0 * e.nees_in_bounds_fraction());
  }
}

// summary.json, timeseries.csv, the stack's CSVs and report.png in --out; "report: ..."
// only once every file was written.
fsd::Status write_outputs(const SimArgs& a, const Setup& s, Drivers& d, const fsd::sim::RunResult& result,
                          const Outcome& out) {
  const std::filesystem::path dir(a.out_dir);
  fsd::app::Json summary = fsd::app::summary_json(s.scenario, result, out.info);
  if (out.stack) {  // per-module timings, failures
    summary["modules"] = fsd::app::stack_modules_json(*out.stack, out.failures);
    summary["stack"] = stack_end_json(s.plan.car_loop ? d.recorder->loop().last() : d.stack->last(), *out.stack);
  }
  std::vector<std::pair<const char*, std::string>> files{{"summary.json", fsd::app::json_text(summary) + "\n"},
                                                         {"timeseries.csv", fsd::app::timeseries_csv(result)}};
  if (out.stack) {
    files.emplace_back("stack_trace.csv", fsd::app::stack_trace_csv(*out.stack_view.trace));
    files.emplace_back("slam_map.csv", fsd::app::slam_map_csv(out.stack_view));
    files.emplace_back("true_cones.csv", fsd::app::true_cones_csv(out.stack_view));
  }
  for (const auto& [name, text] : files)
    if (const std::string why = fsd::app::write_text_file(dir / name, text); !why.empty())
      return fsd::Status(fsd::StatusCode::internal, why);
  if (!fsd::app::write_report_png(s.scenario, result, out.info, dir / "report.png"))
    return fsd::Status(fsd::StatusCode::internal, "cannot write " + (dir / "report.png").string());
  std::cout << "report: " << (dir / "report.png").string() << ", " << (dir / "timeseries.csv").string() << ", "
            << (dir / "summary.json").string() << "\n";
  return {};
}

// Output folders that cannot be made fail before any work (check: nothing is created for
// bad input); they are made (prepare) only once every input is good.
std::string output_dirs(const SimArgs& a, bool create) {
  for (const std::string* dir : {&a.out_dir, &a.record_dir})
    if (!dir->empty())
      if (std::string why = create ? fsd::app::prepare_output_dir(*dir) : fsd::app::check_output_dir(*dir); !why.empty())
        return why;
  return {};
}

int run(SimArgs& a, fsd::closed_loop::SimConfig config) {
  if (a.out_dir.empty()) return bad_input("--out needs a folder name");
  if (const std::string why = output_dirs(a, false); !why.empty()) return bad_input(why);
  auto setup = make_setup(a, std::move(config));
  if (!setup) return bad_input(setup.error().message());
  auto drivers = make_drivers(a, *setup);
  if (!drivers) return bad_input(drivers.error().message());
  Drivers& d = **drivers;
  if (const std::string why = output_dirs(a, true); !why.empty()) return bad_input(why);
  if (setup->plan.car_loop)
    if (const auto st = make_car_loop(a, *setup, d); !st.ok()) return bad_input(st.message());
  const auto t0 = std::chrono::steady_clock::now();
  const fsd::sim::RunResult result = drive(a, *setup, d);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Outcome out;
  out.info.mission = a.mission;
  out.info.track = setup->track.name;
  out.info.driver = driver_text(setup->plan);
  out.info.seed = static_cast<unsigned long>(a.seed);
  out.info.realtime_factor = result.sim_time_s / std::max(wall, 1e-9);
  out.info.wall_s = wall;
  collect(a, *setup, d, out);
  std::cout << fsd::app::results_table(result, out.info);
  print_modules(a, setup->plan, d);
  if (const auto st = print_stack_and_control(a, setup->plan, d, out); !st.ok()) return bad_input(st.message());
  if (const auto st = write_outputs(a, *setup, d, result, out); !st.ok()) return bad_input(st.message());
  return result.finished ? kExitOk : kExitDnf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-sim: the closed-loop simulator", "fsd-sim"};
  fsd::app::configure(app, kNotes);
  SimArgs a;
  add_options(app, a);
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  a.laps_given = app.count("--laps") > 0;
  a.estimator_given = app.count("--estimator") > 0;
  a.slam_given = app.count("--slam") > 0;
  a.camera_scale_given = app.count("--camera-scale") > 0;
  fsd::closed_loop::SimConfig config;
  if (!a.config_file.empty()) {
    auto loaded = fsd::closed_loop::load_sim_config(a.config_file);
    if (!loaded) return bad_input(loaded.error().message());
    config = std::move(*loaded);
  }
  if (a.print_config) {
    std::cout << fsd::closed_loop::sim_config_yaml(config);
    return kExitOk;
  }
  return run(a, std::move(config));
}
