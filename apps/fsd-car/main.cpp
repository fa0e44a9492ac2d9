// SPDX-License-Identifier: MIT
// fsd-car: runs the stack on the car (CAN in, AutonomousSystem, commands on CAN), replays
// a recorded drive (fsd-sim --record) and compares the commands of two runs.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "fsd/car/config.hpp"
#include "fsd/can/candump.hpp"
#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"
#include "fsd/can/replay.hpp"
#include "fsd/can/socketcan.hpp"
#include "fsd/car/cameras.hpp"
#include "fsd/car/car_loop.hpp"
#include "fsd/car/perception_worker.hpp"
#include "fsd/vision/live_frame_source.hpp"

namespace {

constexpr int kExitOk = 0, kExitMismatch = 1, kExitBadInput = 2, kExitUsage = fsd::app::kExitUsage;

// The commands in full (printed after the option list): exactly one of them per call.
constexpr const char* kNotes =
    "Commands (exactly one):\n"
    "  --check-config FILE     load FILE (and its DBC), print a summary\n"
    "  --print-default-config  the defaults as a documented YAML file\n"
    "  --run FILE [--out DIR] [--duration S]\n"
    "                          the stack on the CAN bus (or the candump log) FILE names,\n"
    "                          with its cameras' cones; logs DIR/can.log (rx + tx),\n"
    "                          DIR/cones.csv and DIR/states.csv (device cameras: live bus only)\n"
    "  --replay DIR [--out OUTDIR]\n"
    "                          a recorded drive (fsd-sim --record DIR) as fast as possible,\n"
    "                          on the log's clock; writes OUTDIR/can.log, OUTDIR/states.csv and,\n"
    "                          for a camera recording (--perception camera), OUTDIR/cones.csv\n"
    "  --compare-commands DBC A.log B.log [--tolerance LSB]\n"
    "                          the DCU's command frames of two logs, signal by signal;\n"
    "                          exit 1 on the first difference above LSB x the signal's factor\n"
    "Exit codes: 0 ok, 1 the commands differ, 2 usage error, bad input or an --out folder that\n"
    "cannot be written (checked before the run; the message names the path and why).\n";

int fail(const std::string& why) {
  std::cerr << "fsd-car: " << why << "\n";
  return kExitBadInput;
}

int check_config(const std::string& file) {
  auto config = fsd::car::load_config(file);
  if (!config) {
    std::cerr << config.error().message() << "\n";
    return 2;
  }
  // The DBC is part of a working configuration: a broken one is reported here, not on the grid.
  fsd::can::TextError where;
  auto dbc = fsd::can::read_dbc_file(config->can.dbc, &where, config->can.dbc_options);
  if (!dbc) {
    std::cerr << file << ": can.dbc: " << dbc.error().message() << "\n";
    return 2;
  }
  for (const fsd::can::TextError& w : dbc->warnings)
    std::cerr << config->can.dbc << ":" << w.line << ":" << w.column << ": warning: " << w.message << "\n";
  std::cout << file << ": ok\n" << fsd::car::summary(*config);
  std::cout << "dbc: " << dbc->messages.size() << " messages\n";
  return 0;
}

void log_line(std::string& log, std::int64_t t_ns, const fsd::can::Frame& f) {
  fsd::can::LogRecord r;
  r.has_timestamp = true;
  r.time_ns = t_ns;
  (void)r.set_interface("can0");
  r.frame = f;
  fsd::can::append_candump_line(r, &log);
  log += '\n';
}

/// Writes every (name, content) into `dir`; empty on success, else why not.
std::string write_files(const std::filesystem::path& dir,
                        std::initializer_list<std::pair<const char*, const std::string*>> files) {
  for (const auto& [name, content] : files)
    if (content)
      if (std::string why = fsd::app::write_text_file(dir / name, *content); !why.empty()) return why;
  return {};
}

/// A candump log, or the first bad line as "file:line:column: what".
fsd::Expected<fsd::can::CandumpLog> read_log(const std::filesystem::path& p) {
  auto text = fsd::car::read_text_file(p);
  if (!text) return text.error();
  fsd::can::CandumpLog log = fsd::can::parse_candump(*text);
  if (!log.errors.empty()) {
    const auto& e = log.errors.front();
    return fsd::Status(fsd::StatusCode::parse_error, p.string() + ":" + std::to_string(e.line) + ":" +
                                                         std::to_string(e.column) + ": " + e.message);
  }
  return log;
}

void print_stack(const fsd::mission::StackOutput& last) {
  std::printf("stack: phase %s, fault %s (%s), %d laps counted\n", std::string(fsd::mission::to_string(last.phase)).c_str(),
              std::string(fsd::mission::to_string(last.fault)).c_str(), last.reason, last.laps);
}

// A recorded drive, read and checked: the log, the cone frames or the cameras that make
// them again, and the car loop on the recording's DBC and mission.
struct Recording {
  fsd::car::RecordMeta meta;
  fsd::can::CandumpLog log;
  std::vector<fsd::car::ConeFrameRecord> cones;
  std::unique_ptr<fsd::car::CarCameras> cameras;
  std::unique_ptr<fsd::car::CarLoop> loop;
};

// The cone frames: recorded (cones.csv), or made again from the recorded camera frames by
// the pipeline the simulator ran (then cones.csv is only the simulator's account of them).
fsd::Status load_cone_input(const std::filesystem::path& dir, Recording& r) {
  auto fail = [](std::string why) { return fsd::Status(fsd::StatusCode::invalid_argument, std::move(why)); };
  if (r.meta.has_cameras()) {
    std::vector<fsd::car::CarCamera> cams;
    for (auto& rc : fsd::car::recorded_camera_rig(r.meta.camera_image_scale, r.meta.camera_yaw_rad)) {
      auto src = fsd::vision::ImageDirectorySource::open(dir / "cameras" / rc.name);
      if (!src) return fail("camera '" + rc.name + "': " + src.error().message());
      cams.push_back({rc.name, std::move(*src), rc.camera});
    }
    const bool uses_net = r.meta.camera_detector == fsd::car::DetectorType::centernet;
    const std::string net = uses_net ? (dir / "centernet.onnx").string() : std::string();
    auto c = fsd::car::CarCameras::create(std::move(cams), fsd::car::recorded_perception_options(r.meta.camera_latency_s, net));
    if (!c) return fail(c.error().message());
    r.cameras = std::make_unique<fsd::car::CarCameras>(std::move(*c));
    return {};
  }
  auto cones_text = fsd::car::read_text_file(dir / "cones.csv");
  if (!cones_text) return fail(cones_text.error().message());
  auto cones = fsd::car::parse_cone_csv(*cones_text, (dir / "cones.csv").string());
  if (!cones) return fail(cones.error().message());
  r.cones = std::move(*cones);
  return {};
}

fsd::Expected<Recording> load_recording(const std::filesystem::path& dir) {
  auto fail = [](std::string why) { return fsd::Status(fsd::StatusCode::invalid_argument, std::move(why)); };
  if (!std::filesystem::is_directory(dir)) return fail("--replay: " + dir.string() + " is not a directory");
  auto meta_text = fsd::car::read_text_file(dir / "record.yaml");
  if (!meta_text) return fail(meta_text.error().message() + " (a directory fsd-sim --record wrote has it)");
  auto meta = fsd::car::parse_record_meta(*meta_text, (dir / "record.yaml").string());
  if (!meta) return fail(meta.error().message());
  fsd::can::TextError where;
  auto db = fsd::can::read_dbc_file((dir / meta->dbc).string(), &where);
  if (!db) return fail((dir / meta->dbc).string() + ": " + db.error().message());
  auto log = read_log(dir / "can.log");
  if (!log) return fail(log.error().message());
  Recording r;
  r.meta = std::move(*meta);
  r.log = std::move(*log);
  if (auto st = load_cone_input(dir, r); !st.ok()) return st;
  auto options = fsd::car::stack_options_for(r.meta.mission, r.meta.laps);
  if (!options) return fail("record.yaml: " + options.error().message());
  auto io = fsd::car::CarCanIo::create(std::make_shared<const fsd::can::Database>(std::move(*db)), r.meta.can);
  if (!io) return fail(io.error().message());
  auto loop = fsd::car::CarLoop::create(*options, std::move(*io));
  if (!loop) return fail(loop.error().message());
  r.loop = std::make_unique<fsd::car::CarLoop>(std::move(*loop));
  return r;
}

int replay(const std::filesystem::path& dir, const std::filesystem::path& out) {
  auto rec = load_recording(dir);
  if (!rec) return fail(rec.error().message());
  const auto& meta = rec->meta;
  auto& loop = rec->loop;
  auto* cones = &rec->cones;
  auto& cameras = rec->cameras;
  const auto* log = &rec->log;
  // Bad input writes nothing: the output folder is made only once every input is good.
  if (const std::string why = fsd::app::prepare_output_dir(out); !why.empty()) return fail(why);

  std::string out_log, states(fsd::car::CarLoop::state_csv_header()), camera_cones(fsd::car::cone_csv_header());
  std::vector<fsd::can::Frame> tx;
  std::vector<fsd::car::ConeFrameRecord> camera_frames;
  const auto& records = log->records;
  std::size_t ri = 0, ci = 0, tx_frames = 0, camera_frames_in = 0;
  const auto t0 = std::chrono::steady_clock::now();
  // The loop's ticks come from the recording (not the wall clock): each tick gets the
  // frames and cone frames stamped up to it, as on the car.
  for (std::int64_t k = 0; k < meta.ticks; ++k) {
    const std::int64_t t = meta.first_tick_ns + k * meta.control_period_ns;
    for (; ri < records.size() && (!records[ri].has_timestamp || records[ri].time_ns <= t); ++ri) {
      const auto& r = records[ri];
      const std::int64_t stamp = r.has_timestamp ? r.time_ns : t;
      if (loop->receive(r.frame, stamp) != fsd::car::FrameStatus::own_message) log_line(out_log, stamp, r.frame);
    }
    for (; ci < cones->size() && (*cones)[ci].arrival_ns <= t; ++ci) loop->receive_cones(std::move((*cones)[ci]));
    if (cameras) {
      camera_frames.clear();
      if (auto st = cameras->poll(t, camera_frames); !st.ok()) return fail(st.message());
      for (auto& f : camera_frames) {
        fsd::car::append_cone_frame_csv(camera_frames_in++, f, camera_cones);
        loop->receive_cones(std::move(f));
      }
    }
    tx.clear();
    (void)loop->step(t, tx);
    for (const auto& f : tx) log_line(out_log, t, f);
    tx_frames += tx.size();
    loop->append_state_csv(states);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (const std::string why = write_files(out, {{"can.log", &out_log}, {"states.csv", &states},
                                                {"cones.csv", cameras ? &camera_cones : nullptr}});
      !why.empty())
    return fail(why);
  const auto& last = loop->last();
  std::printf("replay: %lld ticks (%.1f s of driving) in %.2f s wall, %zu command frames\n",
              static_cast<long long>(meta.ticks),
              static_cast<double>(meta.ticks * meta.control_period_ns) * 1e-9, wall, tx_frames);
  if (cameras) {
    const auto& n = cameras->counts();
    std::printf("rx frames: %s; cameras: %ld images, %zu cone frames (%ld cones) from the recorded frames\n",
                loop->counts().summary().c_str(), n.frames, camera_frames_in, n.cones);
  } else {
    std::printf("rx frames: %s; %zu of %zu cone frames\n", loop->counts().summary().c_str(), ci, cones->size());
  }
  print_stack(last);
  if (ri < records.size())
    std::printf("note: %zu frames stamped after the last tick were not used\n", records.size() - ri);
  std::string also;
  if (cameras) also.append(", ").append((out / "cones.csv").string());
  std::printf("wrote %s, %s%s\n", (out / "can.log").string().c_str(), (out / "states.csv").string().c_str(),
              also.c_str());
  return kExitOk;
}

struct TimedCommand {
  std::int64_t t_ns;
  fsd::can::Frame frame;
};

int compare_commands(const std::string& dbc_path, const std::string& a, const std::string& b, double tolerance_lsb) {
  fsd::can::TextError where;
  auto db = fsd::can::read_dbc_file(dbc_path, &where);
  if (!db) return fail(dbc_path + ": " + db.error().message());
  auto shared = std::make_shared<const fsd::can::Database>(std::move(*db));
  auto io = fsd::car::CarCanIo::create(shared, {});
  if (!io) return fail(io.error().message());
  std::vector<TimedCommand> cmds[2];
  const std::string files[2] = {a, b};
  for (int i = 0; i < 2; ++i) {
    auto log = read_log(files[i]);
    if (!log) return fail(log.error().message());
    fsd::car::CommandValues v;
    for (const auto& r : log->records)
      if (io->decode_command(r.frame, v)) cmds[i].push_back({r.time_ns, r.frame});
  }
  if (cmds[0].empty()) return fail(a + ": no command frames");
  std::size_t n = std::min(cmds[0].size(), cmds[1].size());
  double max_diff = 0.0;
  fsd::car::CommandValues va, vb;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& x = cmds[0][k];
    const auto& y = cmds[1][k];
    (void)io->decode_command(x.frame, va);
    (void)io->decode_command(y.frame, vb);
    if (va.message != vb.message || x.t_ns != y.t_ns) {
      std::printf("mismatch at command frame %zu: %s at %.6f s vs %s at %.6f s\n", k, std::string(va.message).c_str(),
                  static_cast<double>(x.t_ns) * 1e-9, std::string(vb.message).c_str(), static_cast<double>(y.t_ns) * 1e-9);
      return kExitMismatch;
    }
    const fsd::can::Message* m = shared->find_message(va.message);
    for (std::size_t s = 0; s < va.signals.size(); ++s) {
      const double d = std::abs(va.signals[s].second - vb.signals[s].second);
      const fsd::can::Signal* sig = m->find_signal(va.signals[s].first);
      const double tol = tolerance_lsb * std::abs(sig->factor) + 1e-12;
      if (!(d <= tol)) {
        std::printf("mismatch at command frame %zu (%.6f s): %s.%s %.6g vs %.6g (tolerance %.3g)\n", k,
                    static_cast<double>(x.t_ns) * 1e-9, std::string(va.message).c_str(),
                    std::string(va.signals[s].first).c_str(), va.signals[s].second, vb.signals[s].second, tol);
        return kExitMismatch;
      }
      if (sig->name.find("Counter") == std::string::npos && sig->name.find("Checksum") == std::string::npos)
        max_diff = std::max(max_diff, d);
    }
  }
  if (cmds[0].size() != cmds[1].size()) {
    std::printf("mismatch: %zu command frames in %s, %zu in %s (the first %zu match)\n", cmds[0].size(), a.c_str(),
                cmds[1].size(), b.c_str(), n);
    return kExitMismatch;
  }
  std::printf("commands match: %zu frames, max |difference| %.3g (tolerance %.3g LSB)\n", n, max_diff, tolerance_lsb);
  return kExitOk;
}

/// A device camera's capture thread, for its counts at the end of the run (owned by CarCameras).
struct LiveCamera {
  std::string name;
  const fsd::vision::LiveFrameSource* source;
};

/// The configuration's cameras with their frame sources open and the perception pipeline
/// its `perception` section selects. A device camera runs behind a LiveFrameSource (its
/// own capture thread, newest frame only), so the single-threaded loop never waits in
/// grab(). Its frames are stamped with the host's steady clock, which is the loop's clock
/// only on a live bus: with `bus_on_log_time` (a candump replay) it is refused, before
/// any camera is opened.
fsd::Expected<fsd::car::CarCameras> open_cameras(const fsd::car::FsdCarConfig& config, bool bus_on_log_time,
                                                 std::vector<LiveCamera>& live) {
  std::vector<fsd::car::CarCamera> cams;
  for (std::size_t i = 0; i < config.cameras.size(); ++i) {
    const auto& c = config.cameras[i];
    if (bus_on_log_time && c.source.type == fsd::vision::FrameSourceType::device)
      return fsd::Status(fsd::StatusCode::invalid_argument,
                         "cameras[" + std::to_string(i) + "] '" + c.name +
                             "': a device camera stamps its frames with the host's steady clock, but can.log "
                             "replays the bus on the log's time, so its frames cannot be matched to the ticks; "
                             "use the live bus (can.interface, no can.log) or a recorded camera (images, video)");
  }
  for (std::size_t i = 0; i < config.cameras.size(); ++i) {
    const auto& c = config.cameras[i];
    const std::string key = "cameras[" + std::to_string(i) + "] '" + c.name + "'";
    auto source = fsd::vision::open_frame_source(c.source);
    if (!source) return fsd::Status(source.error().code(), key + ": " + source.error().message());
    if (c.source.type == fsd::vision::FrameSourceType::device) {
      auto threaded = fsd::vision::LiveFrameSource::start(std::move(*source));
      if (!threaded) return fsd::Status(threaded.error().code(), key + ": " + threaded.error().message());
      live.push_back({c.name, threaded->get()});
      cams.push_back({c.name, std::move(*threaded), c.pinhole()});
    } else {
      cams.push_back({c.name, std::move(*source), c.pinhole()});
    }
  }
  const auto& p = config.perception;
  fsd::car::CarPerceptionOptions o;
  if (p.detector == fsd::car::DetectorType::centernet) o.centernet_model = p.centernet_model;
  o.colour_detector = p.colour_detector;
  o.centernet = p.centernet;
  o.cone_fitter = p.cone_fitter;
  o.keypoint_sigma_px = p.keypoint_sigma_px;
  o.dedup = p.dedup;
  o.camera_sync_s = p.camera_sync_s;
  o.processing_latency_s = p.processing_latency_s;
  return fsd::car::CarCameras::create(std::move(cams), o);
}

// The car, set up from its configuration: the loop, the cameras and the bus.
struct Car {
  std::unique_ptr<fsd::car::CarLoop> loop;
  std::unique_ptr<fsd::car::CarCameras> cameras;
  std::vector<LiveCamera> live_cameras;
  std::unique_ptr<fsd::can::Transport> bus;
};

fsd::Status open_bus(const fsd::car::FsdCarConfig& config, Car& car) {
  auto fail = [](std::string why) { return fsd::Status(fsd::StatusCode::invalid_argument, std::move(why)); };
  if (!config.can.log.empty()) {
    auto log = read_log(config.can.log);
    if (!log) return fail(log.error().message());
    auto replay = fsd::can::CandumpReplayTransport::create(std::move(log->records), config.can.replay);
    if (!replay) return fail("can.replay: " + replay.error().message());
    car.bus = std::move(*replay);
  } else {
    auto s = fsd::can::SocketCanTransport::open(config.can.interface, config.can.socketcan);
    if (!s) return fail("can.interface: " + s.error().message());
    car.bus = std::move(*s);
  }
  return {};
}

fsd::Expected<Car> set_up_car(const std::string& config_file) {
  auto fail = [](std::string why) { return fsd::Status(fsd::StatusCode::invalid_argument, std::move(why)); };
  auto config = fsd::car::load_config(config_file);
  if (!config) return fail(config.error().message());
  fsd::can::TextError where;
  auto db = fsd::can::read_dbc_file(config->can.dbc, &where, config->can.dbc_options);
  if (!db) return fail(config_file + ": can.dbc: " + db.error().message());
  fsd::mission::AutonomousSystemOptions o;
  o.mission = config->mission.spec;
  o.vehicle = config->vehicle;
  o.ekf = config->estimation;
  o.slam = config->slam;
  o.planner = config->planning.centerline.search;
  o.mpc = config->control;
  o.racing = config->racing;
  o.as = config->mission.state_machine;
  auto io = fsd::car::CarCanIo::create(std::make_shared<const fsd::can::Database>(std::move(*db)), {});
  if (!io) return fail(io.error().message());
  auto loop = fsd::car::CarLoop::create(o, std::move(*io));
  if (!loop) return fail(loop.error().message());
  Car car;
  car.loop = std::make_unique<fsd::car::CarLoop>(std::move(*loop));
  // Cameras before the bus: a camera that cannot run (a device beside a replayed bus, a
  // missing device or file) is reported whichever bus is configured.
  if (!config->cameras.empty()) {
    auto c = open_cameras(*config, !config->can.log.empty(), car.live_cameras);
    if (!c) return fail(config_file + ": " + c.error().message());
    car.cameras = std::make_unique<fsd::car::CarCameras>(std::move(*c));
  }
  if (auto st = open_bus(*config, car); !st.ok()) return st;
  return car;
}

/// What the run saw: the frames, the cameras' and the perception thread's counts.
void print_run_counts(const Car& car, const fsd::car::PerceptionWorker* perception, std::size_t camera_count,
                      std::size_t cone_frames_in) {
  std::printf("rx frames: %s\n", car.loop->counts().summary().c_str());
  if (!car.cameras && !perception) return;
  const fsd::car::CarCameraCounts n = perception ? perception->counts().cameras : car.cameras->counts();
  std::printf("cameras: %zu, %ld images, %ld cone frames (%zu handed to the stack), %ld detections, %ld failed fits, "
              "%ld cones; max %.1f ms per cone frame\n",
              camera_count, n.frames, n.cone_frames, cone_frames_in, n.detections, n.failed_fits, n.cones,
              n.max_processing_ms);
  if (perception) {
    const auto w = perception->counts();
    std::printf("perception thread: %ld polls, %ld cone frames made, at most %zu waiting for a tick, %ld dropped "
                "(the loop left %zu waiting); max %.1f ms per poll\n",
                w.polls, w.cone_frames, w.max_queue, w.dropped, fsd::car::PerceptionWorkerOptions{}.queue_capacity,
                w.max_poll_ms);
  }
  for (const auto& l : car.live_cameras) {
    const auto k = l.source->counts();
    std::printf("camera '%s' (live): %llu frames captured, %llu taken by the loop, %llu dropped (a newer frame came "
                "first)\n",
                l.name.c_str(), static_cast<unsigned long long>(k.captured),
                static_cast<unsigned long long>(k.handed_out), static_cast<unsigned long long>(k.dropped));
  }
  if (car.cameras && !car.cameras->done() && car.live_cameras.empty())
    std::printf("note: camera frames after the last tick were not used\n");
}

/// On the bus: frames from the configured transport, the loop ticking on their stamps
/// (SocketCAN: the host's steady clock at receive; a candump replay: the log's time);
/// before each tick the cameras' frames captured up to it are processed and the cone
/// frames that have arrived handed to the loop (on this thread, car_camera.hpp; a device
/// camera's grab() runs on its capture thread). With a device camera the processing runs
/// on a PerceptionWorker's thread instead (perception_worker.hpp) and each tick takes the
/// cone frames it has finished, so a new frame does not make the tick late.
int run(const std::string& config_file, const std::filesystem::path& out, double duration_s) {
  auto car = set_up_car(config_file);
  if (!car) return fail(car.error().message());
  auto& loop = car->loop;
  auto& cameras = car->cameras;
  auto& live_cameras = car->live_cameras;
  auto& bus = car->bus;
  // Bad input writes nothing: the output folder is made only once every input is good.
  if (const std::string why = fsd::app::prepare_output_dir(out); !why.empty()) return fail(why);
  // Live cameras: detect/fit/dedup takes longer than a control period, so it runs on a
  // worker's thread, not on the loop's (started at the bus's first frame, below); recorded cameras keep the
  // deterministic poll on the loop's clock.
  std::unique_ptr<fsd::car::PerceptionWorker> perception;
  const std::size_t camera_count = cameras ? cameras->size() : 0;
  std::string cones_csv(fsd::car::cone_csv_header());
  std::vector<fsd::car::ConeFrameRecord> cone_frames;
  std::size_t cone_frames_in = 0;
  const std::int64_t period = 10'000'000;  // 100 Hz, as the simulator's control loop
  std::string log, states(fsd::car::CarLoop::state_csv_header());
  std::vector<fsd::can::Frame> tx;
  std::int64_t next_tick = -1, first_tick = 0;
  fsd::can::Frame f;
  std::int64_t stamp = 0;
  while (true) {
    const auto r = bus->receive(&f, std::chrono::milliseconds(100), &stamp);
    if (r == fsd::can::ReceiveStatus::closed) break;
    if (r == fsd::can::ReceiveStatus::error) return fail("can: " + bus->last_error().to_string());
    if (r == fsd::can::ReceiveStatus::timeout) continue;
    if (next_tick < 0) {
      next_tick = first_tick = (stamp / period + 1) * period;
      // Only now: before the first tick the capture threads keep the newest frames only,
      // as with the poll here, instead of the worker queueing cone frames of a silent bus.
      if (cameras && !live_cameras.empty()) {
        auto w = fsd::car::PerceptionWorker::start(std::move(*cameras));
        cameras.reset();
        if (!w) return fail(w.error().message());
        perception = std::move(*w);
      }
    }
    while (stamp > next_tick) {  // the frames up to a tick are in: step
      if (cameras || perception) {
        cone_frames.clear();
        if (auto s = perception ? perception->take(cone_frames, next_tick) : cameras->poll(next_tick, cone_frames);
            !s.ok())
          return fail(s.message());
        for (auto& c : cone_frames) {
          fsd::car::append_cone_frame_csv(cone_frames_in++, c, cones_csv);
          loop->receive_cones(std::move(c));
        }
      }
      tx.clear();
      (void)loop->step(next_tick, tx);
      for (const auto& c : tx) {
        log_line(log, next_tick, c);
        if (auto s = bus->send(c); !s.ok()) return fail("can: " + s.to_string());
      }
      loop->append_state_csv(states);
      next_tick += period;
    }
    log_line(log, stamp, f);
    (void)loop->receive(f, stamp);
    if (duration_s > 0.0 && static_cast<double>(next_tick - first_tick) * 1e-9 >= duration_s) break;
  }
  if (const std::string why = write_files(out, {{"can.log", &log}, {"states.csv", &states}, {"cones.csv", &cones_csv}});
      !why.empty())
    return fail(why);
  print_run_counts(*car, perception.get(), camera_count, cone_frames_in);
  print_stack(loop->last());
  return kExitOk;
}

}  // namespace

namespace {

// The command line: one command (the flags that name one) and its options.
struct CarArgs {
  std::string check_config, run, replay;
  std::vector<std::string> compare;  // DBC A.log B.log
  bool print_default_config = false;
  std::string out = "out";
  double duration_s = 0.0, tolerance_lsb = 1.0;
};

// --out and --duration/--tolerance belong to their commands (`needs`); the commands
// exclude each other.
std::vector<CLI::Option*> add_options(CLI::App& app, CarArgs& a) {
  std::vector<CLI::Option*> cmds{
      app.add_option("--check-config", a.check_config, "load FILE (and its DBC), print a summary"),
      app.add_flag("--print-default-config", a.print_default_config, "the defaults as a documented YAML file"),
      app.add_option("--run", a.run, "the stack on the bus the configuration FILE names"),
      app.add_option("--replay", a.replay, "a recorded drive (fsd-sim --record DIR)"),
      app.add_option("--compare-commands", a.compare, "DBC A.log B.log: the command frames of two logs")
          ->expected(3)
          ->multi_option_policy(CLI::MultiOptionPolicy::Throw)};
  for (std::size_t i = 0; i < cmds.size(); ++i)
    for (std::size_t j = i + 1; j < cmds.size(); ++j) cmds[i]->excludes(cmds[j]);
  app.add_option("--out", a.out, "output folder of --run and --replay (default out)");
  app.add_option("--duration", a.duration_s, "--run: stop after S seconds of bus time")
      ->check(fsd::app::number_in(std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                  "a positive number of seconds"))
      ->needs(cmds[2]);
  app.add_option("--tolerance", a.tolerance_lsb, "--compare-commands: allowed difference [LSB] (default 1)")
      ->check(fsd::app::number_in(0.0, std::numeric_limits<double>::max(), "a number >= 0"))
      ->needs(cmds[4]);
  return cmds;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-car: the stack on the car, a recorded drive replayed, two runs' commands compared", "fsd-car"};
  fsd::app::configure(app, kNotes);
  CarArgs a;
  const auto cmds = add_options(app, a);
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  if (std::none_of(cmds.begin(), cmds.end(), [](const CLI::Option* o) { return o->count() > 0; })) {
    std::cerr << "fsd-car: missing command (--check-config, --print-default-config, --run, --replay or "
                 "--compare-commands)\n";
    return kExitUsage;
  }
  // --out names the output of the commands that write one.
  if (app.count("--out") > 0 && a.run.empty() && a.replay.empty()) {
    std::cerr << "fsd-car: --out applies to --run and --replay\n";
    return kExitUsage;
  }
  if (!a.check_config.empty()) return check_config(a.check_config);
  if (a.print_default_config) {
    std::cout << fsd::car::default_config_yaml();
    return kExitOk;
  }
  if (!a.replay.empty()) return replay(a.replay, a.out);
  if (!a.run.empty()) return run(a.run, a.out, a.duration_s);
  return compare_commands(a.compare[0], a.compare[1], a.compare[2], a.tolerance_lsb);
}
