// SPDX-License-Identifier: MIT
// The car's CAN <-> stack mapping (fsd/car/can_io.hpp) and the loop's logs
// (cones.csv, record.yaml): round trips against fsd.dbc's quantisation (the factors are
// written out here from the DBC text, not taken from the parser), the local plane against
// the textbook series for a degree of latitude/longitude, and every frame status.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "fsd/car/car_loop.hpp"
#include "fsd/can/codec.hpp"
#include "fsd/can/loopback.hpp"
#include "fsd/core/angle.hpp"

namespace fsd::car {
namespace {

std::shared_ptr<const can::Database> fsd_dbc() {
  static auto db = [] {
    auto d = can::read_dbc_file(default_dbc_path().value().string());
    EXPECT_TRUE(d) << d.error().message();
    return std::make_shared<const can::Database>(std::move(*d));
  }();
  return db;
}

CarCanIo make_io(const CarCanOptions& o = {}) {
  auto io = CarCanIo::create(fsd_dbc(), o);
  EXPECT_TRUE(io) << io.error().message();
  return std::move(*io);
}

double quantise(double v, double factor) { return std::round(v / factor) * factor; }

template <typename T>
const T& only(const CarInputs& in, std::size_t k = 0) {
  EXPECT_LT(k, in.samples.size());
  EXPECT_TRUE(std::holds_alternative<T>(in.samples[k]));
  return std::get<T>(in.samples[k]);
}

TEST(LocalTangentPlane, DegreeLengthsMatchTheWgs84Series) {
  // Length of one degree at latitude phi (WGS84 series, e.g. the NGA/"Length of a degree"
  // formulas): lat 111132.954 - 559.822 cos 2phi + 1.175 cos 4phi, lon 111412.84 cos phi
  // - 93.5 cos 3phi + 0.118 cos 5phi. The plane's origin height adds h/R (0.0016 %) at 100 m.
  for (double lat : {0.0, 30.0, 49.3297, 60.0}) {
    GeoOrigin o;
    o.latitude_deg = lat;
    o.height_m = 0.0;
    LocalTangentPlane p(o);
    const double phi = lat * std::numbers::pi / 180.0;
    const double m_lat = 111132.954 - 559.822 * std::cos(2 * phi) + 1.175 * std::cos(4 * phi);
    const double m_lon = 111412.84 * std::cos(phi) - 93.5 * std::cos(3 * phi) + 0.118 * std::cos(5 * phi);
    double la, lo;
    p.to_geodetic(1000.0, 1000.0, la, lo);
    EXPECT_NEAR((la - lat) * m_lat, 1000.0, 0.01) << lat;
    EXPECT_NEAR((lo - o.longitude_deg) * m_lon, 1000.0, 0.01) << lat;
    double e, n;
    p.to_local(la, lo, e, n);
    EXPECT_NEAR(e, 1000.0, 1e-8);
    EXPECT_NEAR(n, 1000.0, 1e-8);
  }
}

TEST(CarCanIo, GroundSpeedAndImuRoundTripAtTheDbcResolution) {
  CarCanIo io = make_io();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> v(-30.0, 30.0), a(-25.0, 25.0), w(-3.0, 3.0);
  for (int i = 0; i < 2000; ++i) {
    std::vector<can::Frame> frames;
    const GssBusReading g{v(rng), v(rng) * 0.2};
    ImuBusReading m;
    m.ax_mps2 = a(rng);
    m.ay_mps2 = a(rng);
    m.wz_radps = w(rng);
    ASSERT_TRUE(io.encode_gss(g, frames).ok());
    ASSERT_TRUE(io.encode_imu(m, frames).ok());
    ASSERT_EQ(frames.size(), 3u);
    CarInputs in;
    const std::int64_t t_ns = 5'000'000'000 + std::int64_t{i} * 4'000'000;
    for (const auto& f : frames) ASSERT_EQ(io.decode(f, t_ns, in), FrameStatus::decoded);
    ASSERT_EQ(in.samples.size(), 3u);
    const auto& gs = only<estimation::GssSample>(in, 0);
    EXPECT_NEAR(gs.velocity_mps.x(), quantise(g.vx_mps, 0.01), 1e-9);  // GSS_Vx (0.01, 0) m/s
    EXPECT_NEAR(gs.velocity_mps.y(), quantise(g.vy_mps, 0.01), 1e-9);
    EXPECT_LE(std::abs(gs.velocity_mps.x() - g.vx_mps), 0.005 + 1e-12);
    EXPECT_NEAR(gs.t_s, t_ns * 1e-9 - 0.01, 1e-12);  // stamp - GSS latency
    EXPECT_NEAR(gs.cov_m2ps2(0, 0), 0.02 * 0.02, 1e-15);
    const auto& ia = only<estimation::ImuAccelSample>(in, 1);
    EXPECT_NEAR(ia.accel_mps2.x(), quantise(m.ax_mps2, 0.001), 1e-9);  // IMU_Ax (0.001, 0)
    EXPECT_NEAR(ia.accel_mps2.y(), quantise(m.ay_mps2, 0.001), 1e-9);
    EXPECT_NEAR(ia.t_s, t_ns * 1e-9 - 0.002, 1e-12);
    const auto& ir = only<estimation::ImuYawRateSample>(in, 2);
    EXPECT_NEAR(ir.yaw_rate_radps, quantise(m.wz_radps, 0.0002), 1e-9);  // IMU_Wz (0.0002, 0)
  }
}

TEST(CarCanIo, GnssRoundTripThroughLatitudeLongitude) {
  CarCanIo io = make_io();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-400.0, 400.0), yaw(-3.14, 3.14), vel(-25.0, 25.0);
  const double north_lsb_m = 1e-7 * 111210.0, east_lsb_m = 1e-7 * 72640.0;  // 1e-7 deg at 49.33 deg N
  for (int i = 0; i < 2000; ++i) {
    GnssBusReading r;
    r.east_m = pos(rng);
    r.north_m = pos(rng);
    r.yaw_rad = yaw(rng);
    r.v_east_mps = vel(rng);
    r.v_north_mps = vel(rng);
    r.position_std_m = 0.02;
    r.yaw_std_rad = deg_to_rad(0.2);
    r.velocity_std_mps = 0.03;
    std::vector<can::Frame> frames;
    ASSERT_TRUE(io.encode_gnss(r, frames).ok());
    ASSERT_EQ(frames.size(), 4u);  // Fix, Position, Heading, Velocity
    CarInputs in;
    for (const auto& f : frames) {
      const auto s = io.decode(f, 1'000'000'000 + std::int64_t{i} * 50'000'000, in);
      ASSERT_EQ(s, FrameStatus::decoded);
    }
    ASSERT_EQ(in.samples.size(), 3u);
    const auto& p = only<estimation::GnssPositionSample>(in, 0);
    EXPECT_LE(std::abs(p.position_m.x() - r.east_m), 0.5 * east_lsb_m + 1e-6);
    EXPECT_LE(std::abs(p.position_m.y() - r.north_m), 0.5 * north_lsb_m + 1e-6);
    EXPECT_NEAR(p.cov_m2(0, 0), 0.02 * 0.02, 1e-12);  // GNSS_Position_Std (0.001) carries 0.02 exactly
    const auto& h = only<estimation::GnssHeadingSample>(in, 1);
    // GNSS_Heading: clockwise from north, 0.01 deg.
    EXPECT_LE(std::abs(angle_diff(h.yaw_rad, r.yaw_rad)), deg_to_rad(0.005) + 1e-9);
    EXPECT_NEAR(std::sqrt(h.var_rad2), deg_to_rad(0.2), 1e-9);
    const auto& v = only<estimation::GnssVelocitySample>(in, 2);
    // Vehicle frame = the quantised ENU velocity rotated by minus the decoded heading.
    const double ve = quantise(r.v_east_mps, 0.01), vn = quantise(r.v_north_mps, 0.01);
    const double c = std::cos(h.yaw_rad), s = std::sin(h.yaw_rad);
    EXPECT_NEAR(v.velocity_mps.x(), c * ve + s * vn, 1e-9);
    EXPECT_NEAR(v.velocity_mps.y(), -s * ve + c * vn, 1e-9);
    EXPECT_NEAR(p.t_s, h.t_s, 0.0);  // equal stamps pair position and heading in the stack
    EXPECT_NEAR(p.t_s, (1'000'000'000 + std::int64_t{i} * 50'000'000) * 1e-9 - 0.02, 1e-12);
  }
}

TEST(CarCanIo, GnssWithoutFixGivesNoSampleAndSaysSo) {
  CarCanIo io = make_io();
  GnssBusReading r;
  r.fix_type = 0;
  std::vector<can::Frame> frames;
  ASSERT_TRUE(io.encode_gnss(r, frames).ok());
  CarInputs in;
  EXPECT_EQ(io.decode(frames[0], 1, in), FrameStatus::decoded);  // the fix itself
  EXPECT_EQ(io.decode(frames[1], 2, in), FrameStatus::no_fix);
  EXPECT_EQ(io.decode(frames[2], 3, in), FrameStatus::no_fix);
  EXPECT_EQ(io.decode(frames[3], 4, in), FrameStatus::no_fix);
  EXPECT_TRUE(in.samples.empty());
}

TEST(CarCanIo, UnknownShortLateAndOwnFramesHaveTheirStatusAndAreCounted) {
  CarCanIo io = make_io();
  auto loop = CarLoop::create(*stack_options_for("autocross", 1), make_io());
  ASSERT_TRUE(loop) << loop.error().message();
  std::vector<can::Frame> frames;
  ASSERT_TRUE(io.encode_gss({10.0, 0.0}, frames).ok());
  can::Frame unknown;
  unknown.id = 0x7AB;
  unknown.length = 8;
  can::Frame short_gss = frames[0];
  short_gss.length = 4;
  can::Frame remote = frames[0];  // "100#R8": a request for GSS_Velocity, no values
  remote.rtr = true;
  remote.data.fill(0);
  std::vector<can::Frame> cmds;
  io.encode_commands(0.1, 100.0, true, mission::AsState::driving, mission::MissionKind::autocross, 0, cmds);

  EXPECT_EQ(loop->receive(frames[0], 2'000'000), FrameStatus::decoded);
  EXPECT_EQ(loop->receive(unknown, 2'100'000), FrameStatus::unknown_id);
  EXPECT_EQ(loop->receive(short_gss, 2'200'000), FrameStatus::too_short);
  EXPECT_EQ(loop->receive(remote, 2'250'000), FrameStatus::remote_request);  // no zero-speed sample
  EXPECT_EQ(loop->receive(frames[0], 1'000'000), FrameStatus::out_of_order);  // still decoded
  for (const auto& c : cmds) EXPECT_EQ(loop->receive(c, 2'300'000), FrameStatus::own_message);
  const FrameCounts& n = loop->counts();
  EXPECT_EQ(n[FrameStatus::decoded], 1u);
  EXPECT_EQ(n[FrameStatus::unknown_id], 1u);
  EXPECT_EQ(n[FrameStatus::too_short], 1u);
  EXPECT_EQ(n[FrameStatus::out_of_order], 1u);
  EXPECT_EQ(n[FrameStatus::own_message], 3u);
  EXPECT_EQ(n[FrameStatus::remote_request], 1u);
  EXPECT_EQ(n.total(), 8u);
  EXPECT_NE(n.summary().find("1 unknown_id"), std::string::npos) << n.summary();
  EXPECT_NE(n.summary().find("1 out_of_order"), std::string::npos) << n.summary();
  CarInputs in;
  EXPECT_EQ(io.decode(remote, 3'000'000, in), FrameStatus::remote_request);
  EXPECT_TRUE(in.samples.empty());
}

TEST(CarCanIo, AsSignalsBecomeAsInputs) {
  CarCanIo io = make_io();
  CarInputs in;
  EXPECT_FALSE(CarCanIo::as_inputs(in, 0.0).asms_on);
  EXPECT_FALSE(CarCanIo::as_inputs(in, 0.0).emergency);  // nothing heard yet: no emergency, no Go
  std::vector<can::Frame> frames;
  AsBusSignals a;
  a.asms_on = true;
  a.ebs_state = 1;
  a.res_go = true;
  ASSERT_TRUE(io.encode_as(a, frames).ok());
  for (const auto& f : frames) EXPECT_EQ(io.decode(f, 10, in), FrameStatus::decoded);
  auto x = CarCanIo::as_inputs(in, 1.5);
  EXPECT_TRUE(x.asms_on && x.ebs_armed && x.go && x.mission_selected);
  EXPECT_FALSE(x.emergency);
  EXPECT_EQ(x.t_s, 1.5);
  frames.clear();
  a.res_emergency = true;
  ASSERT_TRUE(io.encode_as(a, frames).ok());
  for (const auto& f : frames) (void)io.decode(f, 20, in);
  EXPECT_TRUE(CarCanIo::as_inputs(in, 2.0).emergency);
  frames.clear();
  a.res_emergency = false;
  a.sdc_closed = false;
  ASSERT_TRUE(io.encode_as(a, frames).ok());
  for (const auto& f : frames) (void)io.decode(f, 30, in);
  EXPECT_TRUE(CarCanIo::as_inputs(in, 3.0).emergency);  // open shutdown circuit
}

TEST(CarCanIo, CommandsEncodeQuantisedWithCounterAndChecksum) {
  CarCanIo io = make_io();
  std::vector<can::Frame> f;
  io.encode_commands(0.12345, -1234.56, true, mission::AsState::driving, mission::MissionKind::trackdrive, 3, f);
  io.encode_commands(5.0, 1e6, false, mission::AsState::finished, mission::MissionKind::autocross, 1, f);
  ASSERT_EQ(f.size(), 6u);
  CommandValues v;
  ASSERT_TRUE(io.decode_command(f[0], v));
  EXPECT_EQ(v.message, "Steering_Command");
  EXPECT_NEAR(v.signals[0].second, 0.1235, 1e-9);  // Steer_Angle_Request (0.0001)
  EXPECT_EQ(v.signals[2].second, 1.0);             // enable
  EXPECT_EQ(v.signals[3].second, 0.0);             // counter
  EXPECT_EQ(f[0].data[5], CarCanIo::checksum(f[0]));
  ASSERT_TRUE(io.decode_command(f[1], v));
  EXPECT_EQ(v.message, "Torque_Request");
  EXPECT_NEAR(v.signals[0].second, quantise(-1234.56 * 0.2, 0.1), 1e-9);  // force x wheel radius, 0.1 N*m
  EXPECT_EQ(f[1].data[5], CarCanIo::checksum(f[1]));
  ASSERT_TRUE(io.decode_command(f[2], v));
  EXPECT_EQ(v.message, "AS_Status");
  EXPECT_EQ(v.signals[0].second, 3.0);  // AS_DRIVING
  EXPECT_EQ(v.signals[1].second, 4.0);  // TRACKDRIVE
  EXPECT_EQ(v.signals[2].second, 3.0);  // laps
  // Second step: counter 1, values beyond the signals' bits saturate.
  ASSERT_TRUE(io.decode_command(f[3], v));
  EXPECT_NEAR(v.signals[0].second, 3.2767, 1e-9);
  EXPECT_EQ(v.signals[3].second, 1.0);
  ASSERT_TRUE(io.decode_command(f[4], v));
  EXPECT_NEAR(v.signals[0].second, 3276.7, 1e-9);
  ASSERT_TRUE(io.decode_command(f[5], v));
  EXPECT_EQ(v.signals[0].second, 5.0);  // AS_FINISHED
  EXPECT_EQ(v.signals[1].second, 3.0);  // AUTOCROSS
  // A sensor frame is no command.
  std::vector<can::Frame> g;
  ASSERT_TRUE(io.encode_gss({1.0, 0.0}, g).ok());
  EXPECT_FALSE(io.decode_command(g[0], v));
}

TEST(CarCanIo, ADbcWithoutAMessageTheStackNeedsIsRefusedByName) {
  auto text = read_text_file(default_dbc_path().value());
  ASSERT_TRUE(text);
  std::string t = *text;
  const auto p = t.find("BO_ 256 GSS_Velocity");
  ASSERT_NE(p, std::string::npos);
  t.replace(p, 20, "BO_ 256 GSS_Speed___");
  auto db = can::parse_dbc(t);
  ASSERT_TRUE(db) << db.error().message();
  auto io = CarCanIo::create(std::make_shared<const can::Database>(std::move(*db)), {});
  ASSERT_FALSE(io);
  EXPECT_EQ(io.error().code(), StatusCode::not_found);
  EXPECT_NE(io.error().message().find("GSS_Velocity"), std::string::npos) << io.error().message();
  CarCanOptions bad;
  bad.wheel_radius_m = 0.0;
  auto io2 = CarCanIo::create(fsd_dbc(), bad);
  ASSERT_FALSE(io2);
  EXPECT_NE(io2.error().message().find("wheel_radius_m"), std::string::npos);
}

// The CAN path of the car's loop over an in-process bus: the ASB, the RES and the sensors
// on one endpoint, CarLoop behind the DCU's; the AS_Status and Steering_Command frames the
// ASB reads back must follow the rules' start sequence (Ready needs ASMS on and the
// EBS armed, Go is accepted 5 s after Ready, the car may move 3 s after Driving) and the
// RES stop must brake.
TEST(CarLoop, StartSequenceOverALoopbackBus) {
  auto bus = can::LoopbackBus::create();
  auto car = bus->open();  // the sensors, ASB and RES
  auto dcu = bus->open();
  CarCanIo sensors = make_io();
  auto loop = CarLoop::create(*stack_options_for("autocross", 1), make_io());
  ASSERT_TRUE(loop) << loop.error().message();
  CarCanIo reader = make_io();
  // The stop comes 0.5 s after the enable: without cones (no path) the stack's own
  // supervisor triggers AS Emergency about 2 s after the enable (11.03 s here).
  const double asms_at = 1.0, go_at = 3.0, stop_at = 9.5;
  double ready_t = -1, driving_t = -1, enable_t = -1, emergency_t = -1;
  int last_state = 0;
  std::vector<can::Frame> out, tx;
  can::Frame f;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    const std::int64_t t_ns = static_cast<std::int64_t>(k) * 10'000'000;
    out.clear();
    AsBusSignals as;
    as.asms_on = t >= asms_at;
    as.ebs_state = t >= asms_at ? 1 : 0;
    as.res_go = t >= go_at;  // held from 3 s: accepted only 5 s after Ready
    as.res_emergency = t >= stop_at;
    ASSERT_TRUE(sensors.encode_as(as, out).ok());
    GnssBusReading g;
    g.t_s = t;
    ASSERT_TRUE(sensors.encode_gnss(g, out).ok());
    ASSERT_TRUE(sensors.encode_imu({}, out).ok());
    ASSERT_TRUE(sensors.encode_gss({}, out).ok());
    for (const auto& x : out) ASSERT_TRUE(car->send(x).ok());
    // The DCU: every frame on the bus, stamped on the test's clock, then the tick.
    while (dcu->receive(&f, std::chrono::microseconds(0)) == can::ReceiveStatus::frame)
      EXPECT_EQ(loop->receive(f, t_ns), FrameStatus::decoded);
    tx.clear();
    (void)loop->step(t_ns, tx);
    ASSERT_EQ(tx.size(), 3u);
    for (const auto& x : tx) ASSERT_TRUE(dcu->send(x).ok());
    // The ASB's view: AS_State and Steer_Enable as decoded from the bus.
    CommandValues v;
    while (car->receive(&f, std::chrono::microseconds(0)) == can::ReceiveStatus::frame) {
      ASSERT_TRUE(reader.decode_command(f, v));
      for (const auto& [name, value] : v.signals) {
        if (name == "AS_State" && static_cast<int>(value) != last_state) {
          last_state = static_cast<int>(value);
          if (last_state == 2) ready_t = t;
          if (last_state == 3) driving_t = t;
          if (last_state == 4) emergency_t = t;
        }
        if (name == "Steer_Enable" && value == 1.0 && enable_t < 0) enable_t = t;
      }
    }
  }
  // Each transition at the first tick that sees its cause (frames sent at t are in by t).
  EXPECT_NEAR(ready_t, asms_at, 1e-9);
  EXPECT_NEAR(driving_t, asms_at + 5.0, 1e-9);
  EXPECT_NEAR(enable_t, asms_at + 5.0 + 3.0, 1e-9);
  EXPECT_NEAR(emergency_t, stop_at, 1e-9);
  EXPECT_EQ(last_state, 4);
  EXPECT_EQ(loop->counts()[FrameStatus::decoded], loop->counts().total());
}

TEST(ConeCsv, RoundTripAndEmptyFrames) {
  std::vector<ConeFrameRecord> in(3);
  in[0].arrival_ns = 10'030'000'000;
  in[0].capture_s = 10.0;
  in[0].cones = {{{3.25, -1.5}, (Eigen::Matrix2d() << 0.01, 0.002, 0.002, 0.04).finished(), ConeColor::blue},
                 {{4.0, 1.75}, Eigen::Matrix2d::Identity() * 0.02, ConeColor::orange_big}};
  in[1].arrival_ns = 10'080'000'000;
  in[1].capture_s = 10.05;
  in[2].arrival_ns = 10'130'000'000;
  in[2].capture_s = 10.1;
  in[2].cones = {{{-2.0, 7.5}, Eigen::Matrix2d::Identity() * 0.5, ConeColor::unknown}};
  std::string text(cone_csv_header());
  for (std::size_t k = 0; k < in.size(); ++k) append_cone_frame_csv(k, in[k], text);
  auto out = parse_cone_csv(text);
  ASSERT_TRUE(out) << out.error().message();
  ASSERT_EQ(out->size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ((*out)[k].arrival_ns, in[k].arrival_ns);
    EXPECT_DOUBLE_EQ((*out)[k].capture_s, in[k].capture_s);
    ASSERT_EQ((*out)[k].cones.size(), in[k].cones.size());
    for (std::size_t c = 0; c < in[k].cones.size(); ++c) {
      EXPECT_EQ((*out)[k].cones[c].position_m, in[k].cones[c].position_m);
      EXPECT_EQ((*out)[k].cones[c].covariance_m2, in[k].cones[c].covariance_m2);
      EXPECT_EQ((*out)[k].cones[c].color, in[k].cones[c].color);
    }
  }
}

TEST(ConeCsv, MalformedLinesAreNamed) {
  const std::string head(cone_csv_header());
  auto err = [&](const std::string& body) {
    auto r = parse_cone_csv(head + body, "cones.csv");
    EXPECT_FALSE(r);
    return r ? std::string() : r.error().message();
  };
  EXPECT_EQ(err("0,1.0,0.9,1,2,3,0.01,0,0.01,blue\n0,1.0,0.9,1,2\n"),
            "cones.csv:3: expected 10 comma-separated fields, got 5");
  EXPECT_EQ(err("0,1.0,0.9,1,2x,3,0.01,0,0.01,blue\n"), "cones.csv:2: malformed x_m '2x'");
  EXPECT_EQ(err("0,1.0,0.9,1,2,3,0.01,0,0.01,purple\n"), "cones.csv:2: unknown colour 'purple'");
  EXPECT_EQ(err("0,1.0,0.9,1,2,3,0.01,0.5,0.01,blue\n"), "cones.csv:2: covariance is not positive definite");
  EXPECT_EQ(err("0,2.0,0.9,0,,,,,,\n1,1.0,0.9,0,,,,,,\n"),
            "cones.csv:3: arrival_s goes backwards (frames must be in arrival order)");
  EXPECT_EQ(err("0,1.0,0.9,2,2,3,0.01,0,0.01,blue\n1,1.1,1.0,0,,,,,,\n"),
            "cones.csv:3: frame 0 ended before its cones did");
  EXPECT_NE(err("0,1.0,0.9,2,2,3,0.01,0,0.01,blue\n").find("fewer cone lines"), std::string::npos);
}

// Text values are YAML scalars: a quote, a backslash, a colon, a newline and a control
// character in the track's name or the DBC's path read back unchanged.
TEST(RecordMeta, OddTextRoundTrips) {
  RecordMeta m;
  m.track = "odd \"name\" \\ a: b\nsecond line\x01 # not a comment";
  m.dbc = "dir with: colon/fsd.dbc";
  const std::string yaml = m.to_yaml();
  auto back = parse_record_meta(yaml);
  ASSERT_TRUE(back) << back.error().message() << "\n" << yaml;
  EXPECT_EQ(back->track, m.track);
  EXPECT_EQ(back->dbc, m.dbc);
  m.track.clear();
  auto empty = parse_record_meta(m.to_yaml());
  ASSERT_TRUE(empty) << empty.error().message();
  EXPECT_EQ(empty->track, "");
}

TEST(RecordMeta, RoundTripAndErrors) {
  RecordMeta m;
  m.mission = "autocross";
  m.laps = 1;
  m.first_tick_ns = 2'000'000'000;
  m.ticks = 1234;
  m.can.origin.latitude_deg = 47.123456789;
  m.can.gnss_latency_s = 0.025;
  auto back = parse_record_meta(m.to_yaml());
  ASSERT_TRUE(back) << back.error().message();
  EXPECT_EQ(back->mission, "autocross");
  EXPECT_EQ(back->ticks, 1234);
  EXPECT_EQ(back->first_tick_ns, 2'000'000'000);
  EXPECT_EQ(back->can.origin.latitude_deg, 47.123456789);
  EXPECT_EQ(back->can.gnss_latency_s, 0.025);
  EXPECT_FALSE(back->has_cameras());
  EXPECT_EQ(m.to_yaml().find("camera_"), std::string::npos) << "no camera keys without cameras";
  m.camera_image_scale = 0.25;
  m.camera_yaw_rad = 0.4799655442984406;
  m.camera_latency_s = 0.051;
  auto cams = parse_record_meta(m.to_yaml());
  ASSERT_TRUE(cams) << cams.error().message();
  EXPECT_TRUE(cams->has_cameras());
  EXPECT_EQ(cams->camera_image_scale, 0.25);
  EXPECT_EQ(cams->camera_yaw_rad, 0.4799655442984406) << "17 digits: the replay's rig is the recorder's";
  EXPECT_EQ(cams->camera_latency_s, 0.051);
  EXPECT_EQ(cams->camera_detector, DetectorType::colour);
  m.camera_detector = DetectorType::centernet;
  auto net = parse_record_meta(m.to_yaml());
  ASSERT_TRUE(net) << net.error().message();
  EXPECT_EQ(net->camera_detector, DetectorType::centernet) << "the replay runs the recording's detector";
  const std::string head = "format: fsd-record-1\nticks: 3\nfirst_tick_ns: 0\n";
  auto scale = parse_record_meta(head + "camera_image_scale: 2\n", "r.yaml");
  ASSERT_FALSE(scale);
  EXPECT_EQ(scale.error().message(), "r.yaml:4: camera_image_scale must be in (0, 1], got '2'");
  auto latency = parse_record_meta(head + "camera_latency_s: -0.1\n", "r.yaml");
  ASSERT_FALSE(latency);
  EXPECT_NE(latency.error().message().find("r.yaml:4: camera_latency_s must be finite and >= 0"), std::string::npos);
  auto detector = parse_record_meta(head + "camera_detector: yolo\n", "r.yaml");
  ASSERT_FALSE(detector);
  EXPECT_EQ(detector.error().message(), "r.yaml:4: camera_detector must be colour or centernet, got 'yolo'");
  auto yaw = parse_record_meta(head + "camera_yaw_rad: x\n", "r.yaml");
  ASSERT_FALSE(yaw);
  EXPECT_EQ(yaw.error().message(), "r.yaml:4: camera_yaw_rad: malformed number 'x'");
  auto bad = parse_record_meta("format: fsd-record-1\nticks: 3\nfirst_tick_ns: 0\nlatency: 2\n", "r.yaml");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message(), "r.yaml:4: latency: unknown key");
  auto bad2 = parse_record_meta("format: fsd-record-1\nticks: 3x\n", "r.yaml");
  ASSERT_FALSE(bad2);
  EXPECT_EQ(bad2.error().message(), "r.yaml:2: ticks: malformed integer '3x'");
  auto missing = parse_record_meta("format: fsd-record-1\n", "r.yaml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message().find("ticks are required"), std::string::npos);
}

}  // namespace
}  // namespace fsd::car
