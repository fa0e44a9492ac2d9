// SPDX-License-Identifier: MIT
// fsd-car's YAML configuration: the shipped file, every key's mapping to its C++ field,
// the errors (unknown key, wrong type, impossible value, malformed YAML, missing file).
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "source_dir.hpp"
#include "fsd/car/config.hpp"
#include "fsd/car/config_schema.hpp"

namespace fsd::car {
namespace {
namespace fs = std::filesystem;

const fs::path kShipped = fs::path(fsd::testing::source_dir()) / "config" / "fsd-car.yaml";

std::map<std::string, std::string> values_of(FsdCarConfig& c) {
  std::map<std::string, std::string> out;
  for (const ConfigField& f : config_schema(c).fields) out[f.path] = f.write();
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------------------
// Aggregate member count (the compiler's, independent of the schema): T{a1..aN} compiles
// for N up to the number of members when every ai converts to anything.
struct AnyField {
  template <typename T>
  operator T() const;  // NOLINT: declared only, used in unevaluated requires-expressions
};
template <typename T, std::size_t... I>
constexpr bool brace_init_with(std::index_sequence<I...>) {
  return requires { T{(void(I), AnyField{})...}; };
}
template <typename T, std::size_t N = 0>
constexpr std::size_t member_count() {
  if constexpr (brace_init_with<T>(std::make_index_sequence<N + 1>{}))
    return member_count<T, N + 1>();
  else
    return N;
}

/// Direct children (keys) of a group in the schema.
std::size_t schema_children(const ConfigSchema& s, const std::string& group) {
  std::size_t n = 0;
  const auto child = [&](const std::string& p) {
    if (!p.starts_with(group + ".")) return false;
    return p.find('.', group.size() + 1) == std::string::npos;
  };
  for (const ConfigGroup& g : s.groups) n += child(g.path);
  for (const ConfigField& f : s.fields) n += child(f.path);
  return n;
}

TEST(FsdCarConfig, EveryOptionsFieldHasAKey) {
  FsdCarConfig c;
  c.cameras.resize(1);
  const ConfigSchema s = config_schema(c);
  EXPECT_EQ(schema_children(s, "vehicle"), member_count<VehicleParams>());
  EXPECT_EQ(schema_children(s, "vehicle.tire_front"), member_count<TireCoefficients>());
  EXPECT_EQ(schema_children(s, "estimation"), member_count<estimation::VehicleEkfOptions>());
  EXPECT_EQ(schema_children(s, "estimation.rigid_body_noise"), member_count<estimation::ProcessNoiseDensity>());
  EXPECT_EQ(schema_children(s, "estimation.gate_probability"), static_cast<std::size_t>(estimation::kSensorCount));
  EXPECT_EQ(schema_children(s, "estimation.timeout_s"), static_cast<std::size_t>(estimation::kSensorCount));
  EXPECT_EQ(schema_children(s, "slam"), member_count<slam::FastSlamOptions>());
  EXPECT_EQ(schema_children(s, "planning"), member_count<PlanningConfig>());
  EXPECT_EQ(schema_children(s, "planning.centerline"), member_count<planning::CenterlineOptions>());
  EXPECT_EQ(schema_children(s, "planning.centerline.search"), member_count<planning::GateTreeOptions>());
  EXPECT_EQ(schema_children(s, "planning.local_view"), member_count<planning::LocalViewOptions>());
  EXPECT_EQ(schema_children(s, "planning.acceleration"), member_count<planning::AccelerationOptions>());
  EXPECT_EQ(schema_children(s, "planning.skidpad"), member_count<planning::SkidpadOptions>());
  EXPECT_EQ(schema_children(s, "planning.sequencer"), member_count<planning::MissionSequencerOptions>());
  EXPECT_EQ(schema_children(s, "control"), member_count<control::MpcOptions>());
  EXPECT_EQ(schema_children(s, "control.blend"), member_count<BlendOptions>());
  EXPECT_EQ(schema_children(s, "ebs.checkup"), member_count<ebs::CheckupOptions>());
  EXPECT_EQ(schema_children(s, "ebs.monitor"), member_count<ebs::MonitorOptions>());
  EXPECT_EQ(schema_children(s, "ebs.monitor.tank_sensor"), member_count<ebs::SensorSpec>());
  EXPECT_EQ(schema_children(s, "mission.state_machine"), member_count<mission::AsStateMachineOptions>());
  // MissionSpec: path, slam and stop follow from the kind and are not keys.
  EXPECT_EQ(schema_children(s, "mission"), member_count<mission::MissionSpec>() - 3 + 1);
  EXPECT_EQ(schema_children(s, "perception.colour_detector"), member_count<vision::ColourDetectorOptions>());
  EXPECT_EQ(schema_children(s, "perception.centernet.decoder"), member_count<perception::CenterNetOptions>());
  EXPECT_EQ(schema_children(s, "perception.depth_cluster"), member_count<perception::DepthClusterOptions>());
  EXPECT_EQ(schema_children(s, "perception.cone_fitter"), member_count<perception::ConeFitterOptions>());
  EXPECT_EQ(schema_children(s, "perception.dedup"), member_count<perception::DedupOptions>());
  EXPECT_EQ(schema_children(s, "can.replay"), member_count<can::ReplayOptions>());
  EXPECT_EQ(schema_children(s, "can.socketcan"), member_count<can::SocketCanOptions>());
  EXPECT_EQ(schema_children(s, "can.dbc_options"), member_count<can::DbcOptions>());
  EXPECT_EQ(schema_children(s, "cameras[0].intrinsics"), member_count<perception::CameraIntrinsics>());
  // Members the counting trick cannot see (std::string / Eigen members): counted by hand.
  EXPECT_EQ(schema_children(s, "perception.ground_plane"), 9u);  // GroundPlaneOptions
  EXPECT_EQ(schema_children(s, "perception.centernet"), 6u);     // CenterNetDetectorOptions
  EXPECT_EQ(schema_children(s, "perception"), 11u);              // PerceptionConfig
  for (const ConfigField& f : s.fields) EXPECT_FALSE(f.doc.empty()) << f.path;
  for (const ConfigGroup& g : s.groups) EXPECT_FALSE(g.doc.empty()) << g.path;
}

TEST(FsdCarConfig, ShippedFileLoadsAndEqualsTheDefaults) {
  auto loaded = load_config(kShipped);
  ASSERT_TRUE(loaded) << loaded.error().message();
  FsdCarConfig defaults;
  FsdCarConfig& c = *loaded;
  // The example cameras (the paper's near cameras) and the DBC path relative to config/
  // are the file's only departures from the C++ defaults, as it says.
  ASSERT_EQ(c.cameras.size(), 2u);
  EXPECT_EQ(c.cameras[0].name, "left");
  EXPECT_EQ(c.cameras[1].name, "right");
  EXPECT_DOUBLE_EQ(c.cameras[0].mount.yaw_rad, 0.48);
  EXPECT_DOUBLE_EQ(c.cameras[1].mount.yaw_rad, -0.48);
  EXPECT_DOUBLE_EQ(c.cameras[0].intrinsics.fx, 1371.0);
  EXPECT_EQ(c.cameras[0].source.type, vision::FrameSourceType::device);
  EXPECT_EQ(c.cameras[1].source.path, "/dev/video1");
  EXPECT_EQ(fs::weakly_canonical(c.can.dbc), fs::weakly_canonical(fs::path(fsd::testing::source_dir()) / "data/can/fsd.dbc"));
  EXPECT_TRUE(fs::exists(c.can.dbc));
  c.cameras.clear();
  c.can.dbc = defaults.can.dbc;
  const auto got = values_of(c), want = values_of(defaults);
  ASSERT_EQ(got.size(), want.size());
  for (const auto& [path, value] : want) EXPECT_EQ(got.at(path), value) << path;
  // Spot checks straight on the structs (not through the schema): estimation, slam and
  // control start from the full stack's tunings, which differ from the modules' defaults.
  EXPECT_EQ(c.control.horizon, control::MpcOptions{}.horizon);
  EXPECT_EQ(c.control.lane_half_width_m, mission::stack_mpc_options().lane_half_width_m);
  EXPECT_NE(c.control.lane_half_width_m, control::MpcOptions{}.lane_half_width_m);
  EXPECT_EQ(c.slam.particles, mission::stack_slam_options().particles);
  EXPECT_NE(c.slam.particles, slam::FastSlamOptions{}.particles);
  EXPECT_EQ(c.estimation.rigid_body_noise.accel_m2ps5, mission::stack_ekf_options().rigid_body_noise.accel_m2ps5);
  EXPECT_EQ(c.estimation.gate_probability, estimation::VehicleEkfOptions{}.gate_probability);
  EXPECT_EQ(c.mission.spec.kind, mission::MissionKind::trackdrive);
  EXPECT_EQ(c.mission.spec.laps, 10);
}

TEST(FsdCarConfig, ShippedFileHasEveryKeyAndIsTheGeneratedOne) {
  const std::string text = read_text(kShipped);
  // A changed C++ default makes the shipped file stale: the first differing line is shown.
  const std::string generated = default_config_yaml();
  if (text != generated) {
    std::istringstream a(text), b(generated);
    std::string la, lb;
    int line = 0;
    while (std::getline(a, la) && std::getline(b, lb) && la == lb) ++line;
    ADD_FAILURE() << "config/fsd-car.yaml is stale (line " << line + 1 << ": '" << la << "', generated '" << lb
                  << "'); regenerate: fsd-car --print-default-config > config/fsd-car.yaml";
  }
  const YAML::Node root = YAML::Load(text);
  FsdCarConfig c;
  c.cameras.resize(2);
  for (const ConfigField& f : config_schema(c).fields) {
    YAML::Node n;
    n.reset(root);  // reset(): operator= would assign into the tree (yaml-cpp reference semantics)
    std::string rest = f.path;
    bool found = true;
    while (!rest.empty() && found) {
      const std::size_t dot = rest.find('.');
      std::string key = rest.substr(0, dot);
      rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
      std::size_t index = 0;
      const bool item = key.find('[') != std::string::npos;
      if (item) {
        index = std::stoul(key.substr(key.find('[') + 1));
        key = key.substr(0, key.find('['));
      }
      const YAML::Node child = n[key];
      n.reset(child);
      if (item && n) {
        const YAML::Node element = n[index];
        n.reset(element);
      }
      found = static_cast<bool>(n);
    }
    EXPECT_TRUE(found) << f.path << " missing in config/fsd-car.yaml";
  }
}

/// Nested flow YAML setting one key: "a.b[0].c" -> "{a: {b: [{c: V}]}}".
std::string yaml_setting(const std::string& path, const std::string& value) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  std::string out = value;
  for (std::size_t i = parts.size(); i-- > 0;) {
    const std::size_t br = parts[i].find('[');
    if (br == std::string::npos)
      out = "{" + parts[i] + ": " + out + "}";
    else
      out = "{" + parts[i].substr(0, br) + ": [" + out + "]}";
  }
  return out;
}

struct Perturbed {
  std::string yaml;      // what the YAML says
  std::string expected;  // what the field must write afterwards (reals: compared numerically)
};

Perturbed perturb(const ConfigField& f) {
  const std::string d = f.write();
  switch (f.kind) {
    case FieldKind::real: {
      const double v = std::stod(d) * 1.5 + 0.25;
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      return {buf, buf};
    }
    case FieldKind::integer: return {std::to_string(std::stoll(d) + 3), std::to_string(std::stoll(d) + 3)};
    case FieldKind::unsigned_integer: return {std::to_string(std::stoull(d) + 3), std::to_string(std::stoull(d) + 3)};
    case FieldKind::boolean: return d == "true" ? Perturbed{"false", "false"} : Perturbed{"true", "true"};
    case FieldKind::text: return {"'perturbed value'", "\"perturbed value\""};
    case FieldKind::choice:
      for (const std::string& c : f.choices)
        if (c != d) return {c, c};
      return {d, d};
    case FieldKind::real_list: return {"[1.5, -2.25, 3]", "[1.5, -2.25, 3.0]"};
    case FieldKind::choice_list: {
      std::string s = "[";
      for (std::size_t i = 0; i < f.list_size; ++i) s += (i ? ", " : "") + f.choices[(i + 1) % f.choices.size()];
      return {s + "]", s + "]"};
    }
    case FieldKind::text_list: return {"[a, 'b c']", "[\"a\", \"b c\"]"};
  }
  return {};
}

TEST(FsdCarConfig, EveryOptionRoundTrips) {
  FsdCarConfig base;
  base.cameras.resize(1);
  const std::map<std::string, std::string> defaults = values_of(base);
  std::size_t checked = 0;
  for (const ConfigField& f : config_schema(base).fields) {
    const Perturbed p = perturb(f);
    std::string yaml = yaml_setting(f.path, p.yaml);
    if (!f.path.starts_with("cameras")) yaml.insert(yaml.size() - 1, ", cameras: [{}]");  // keep one camera
    LoadOptions o;
    o.validate = false;  // arbitrary values: only the key -> field mapping is under test
    auto loaded = parse_config(yaml, "<test>", o);
    ASSERT_TRUE(loaded) << yaml << ": " << loaded.error().message();
    const std::map<std::string, std::string> got = values_of(*loaded);
    ASSERT_EQ(got.size(), defaults.size()) << yaml;
    for (const auto& [path, value] : got) {
      if (path == f.path) {
        EXPECT_NE(value, defaults.at(path)) << yaml;
        if (f.kind == FieldKind::real) {
          const double want = std::stod(p.expected), have = std::stod(value);
          EXPECT_NEAR(have, want, 1e-6 * std::max(1.0, std::abs(want))) << yaml;  // floats: 24-bit mantissa
        } else {
          EXPECT_EQ(value, p.expected) << yaml;
        }
      } else if (!(f.path == "mission.kind" && path.starts_with("mission."))) {  // a kind brings its own spec
        EXPECT_EQ(value, defaults.at(path)) << yaml << " changed " << path;
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 300u);
}

// A text value is written as a double-quoted YAML scalar with its quote, backslash,
// newline and control character escaped, and reads back byte for byte.
TEST(FsdCarConfig, TextWithQuoteBackslashNewlineAndControlCharacterRoundTrips) {
  const std::string odd = "can \"0\" \\ bus\nsecond line\x01\t end";
  FsdCarConfig c;
  c.can.interface = odd;
  const ConfigSchema s = config_schema(c);
  const auto f = std::find_if(s.fields.begin(), s.fields.end(), [](const ConfigField& x) { return x.path == "can.interface"; });
  ASSERT_NE(f, s.fields.end());
  const std::string text = f->write();
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;  // one line: the key's line in the file
  const YAML::Node node = YAML::Load("interface: " + text)["interface"];
  EXPECT_EQ(node.as<std::string>(), odd);
  FsdCarConfig back;
  const ConfigSchema b = config_schema(back);
  const auto g = std::find_if(b.fields.begin(), b.fields.end(), [](const ConfigField& x) { return x.path == "can.interface"; });
  ASSERT_NE(g, b.fields.end());
  EXPECT_EQ(g->read(node), "");
  EXPECT_EQ(back.can.interface, odd);
}

TEST(FsdCarConfig, ValuesLandInTheirFields) {
  // Checked on the structs directly, with values the modules accept.
  const char* yaml = R"(
vehicle:
  mass_kg: 245.5
  tire_rear: {D: 1.7}
sensors:
  gss: {position: {x_m: -0.7, y_m: 0.1}}
estimation:
  gss_x_m: -0.7
  gss_y_m: 0.1
  gate_probability: {gss: 0.99}
  timeout_s: {imu_accel: 0.08}
  history_capacity: 2048
slam:
  association: maximum_likelihood
  seed: 1099511627776
  particles: 64
planning:
  centerline:
    start: infer
    search: {branching: 2}
  skidpad: {origin: {yaw: 1.25}}
control: {horizon: 55, blend: {dynamic_above_mps: 7.5}}
ebs:
  monitor: {tank_sensor: {full_scale_bar: 20}, tank_sensor_fitted: false}
perception:
  detector: centernet
  centernet_model: models/cones.onnx
  centernet:
    output_names: [hm, wh, reg]
    decoder: {score_threshold: 0.45, class_colours: [yellow, blue, orange_small, orange_big, unknown]}
  ground_plane: {prior_normal: [0, 0, 1]}
can: {log: logs/drive.log, replay: {original_timing: false}}
mission: {kind: acceleration, finish_distance_m: 80}
cameras:
  - name: front
    source: {type: video, path: rec/front.avi, frame_rate_hz: 25}
    intrinsics: {fx: 800, width: 1280, height: 720}
    mount: {yaw_rad: 0.1, position: {z_m: 1.2}}
)";
  LoadOptions o;
  o.base_dir = "/car";
  auto r = parse_config(yaml, "<test>", o);
  ASSERT_TRUE(r) << r.error().message();
  const FsdCarConfig& c = *r;
  EXPECT_DOUBLE_EQ(c.vehicle.mass_kg, 245.5);
  EXPECT_DOUBLE_EQ(c.vehicle.tire_rear.D, 1.7);
  EXPECT_DOUBLE_EQ(c.vehicle.tire_front.D, 1.5);  // untouched default
  EXPECT_DOUBLE_EQ(c.sensors.gss.position.x_m, -0.7);
  EXPECT_DOUBLE_EQ(c.estimation.gate_probability[static_cast<std::size_t>(estimation::SensorId::gss)], 0.99);
  EXPECT_DOUBLE_EQ(c.estimation.gate_probability[static_cast<std::size_t>(estimation::SensorId::imu_accel)], 0.999);
  EXPECT_DOUBLE_EQ(c.estimation.timeout_s[static_cast<std::size_t>(estimation::SensorId::imu_accel)], 0.08);
  EXPECT_EQ(c.estimation.history_capacity, 2048);
  EXPECT_EQ(c.slam.association, slam::AssociationMode::maximum_likelihood);
  EXPECT_EQ(c.slam.seed, 1099511627776u);
  EXPECT_EQ(c.slam.particles, 64u);
  EXPECT_EQ(c.planning.centerline.start, planning::StartPoseMode::infer);
  EXPECT_EQ(c.planning.centerline.search.branching, 2u);
  EXPECT_DOUBLE_EQ(c.planning.skidpad.origin.yaw, 1.25);
  EXPECT_EQ(c.control.horizon, 55);
  EXPECT_DOUBLE_EQ(c.control.blend.dynamic_above_mps, 7.5);
  EXPECT_DOUBLE_EQ(c.ebs.monitor.tank_sensor.full_scale_bar, 20.0);
  EXPECT_FALSE(c.ebs.monitor.tank_sensor_fitted);
  EXPECT_TRUE(c.ebs.checkup.tank_sensor_fitted);
  EXPECT_EQ(c.perception.detector, DetectorType::centernet);
  EXPECT_EQ(c.perception.centernet_model, "/car/models/cones.onnx");
  EXPECT_EQ(c.perception.centernet.output_names, (std::vector<std::string>{"hm", "wh", "reg"}));
  EXPECT_FLOAT_EQ(c.perception.centernet.decoder.score_threshold, 0.45f);
  EXPECT_EQ(c.perception.centernet.decoder.class_colours[0], ConeColor::yellow);
  EXPECT_EQ(c.perception.ground_plane.prior_normal, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.can.log, "/car/logs/drive.log");
  EXPECT_EQ(c.can.dbc, "/car/data/can/fsd.dbc");
  EXPECT_FALSE(c.can.replay.original_timing);
  EXPECT_EQ(c.mission.spec.kind, mission::MissionKind::acceleration);
  EXPECT_EQ(c.mission.spec.path, mission::PathSource::acceleration_path);  // the rules spec of the kind
  EXPECT_EQ(c.mission.spec.laps, 0);
  EXPECT_DOUBLE_EQ(c.mission.spec.finish_distance_m, 80.0);
  ASSERT_EQ(c.cameras.size(), 1u);
  const CameraConfig& cam = c.cameras[0];
  EXPECT_EQ(cam.name, "front");
  EXPECT_EQ(cam.source.type, vision::FrameSourceType::video);
  EXPECT_EQ(cam.source.path, "/car/rec/front.avi");
  EXPECT_DOUBLE_EQ(cam.source.frame_rate_hz, 25.0);
  EXPECT_EQ(cam.intrinsics.width, 1280);
  const perception::PinholeCamera pin = cam.pinhole();
  EXPECT_TRUE(pin.valid());
  EXPECT_LT((pin.R_vehicle_camera - perception::camera_to_vehicle_rotation(0.1)).norm(), 1e-15);
  EXPECT_EQ(pin.t_vehicle_camera, Eigen::Vector3d(0.5, 0.0, 1.2));
  // The optical axis points 0.1 rad left of vehicle x.
  const Eigen::Vector3d axis = pin.R_vehicle_camera * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(axis.y(), axis.x()), 0.1, 1e-12);

  // A mission kind alone brings the rules' laps.
  auto sk = parse_config("mission: {kind: skidpad}");
  ASSERT_TRUE(sk) << sk.error().message();
  EXPECT_EQ(sk->mission.spec.laps, 4);
  EXPECT_EQ(sk->mission.spec.slam, mission::SlamMode::skidpad_prior);
  // An empty document is the defaults.
  auto empty = parse_config("");
  ASSERT_TRUE(empty) << empty.error().message();
  EXPECT_EQ(empty->control.horizon, 40);
  EXPECT_TRUE(empty->cameras.empty());
}

/// The error message of parsing `yaml` (must fail).
std::string error_of(const std::string& yaml, StatusCode* code = nullptr) {
  auto r = parse_config(yaml, "car.yaml");
  if (r) return "(loaded)";
  if (code) *code = r.error().code();
  return r.error().message();
}

TEST(FsdCarConfig, ErrorsNameTheKeyAndLine) {
  StatusCode code{};
  EXPECT_EQ(error_of("control:\n  horizon: abc\n", &code), "car.yaml:2:12: control.horizon: expected an integer, got 'abc'");
  EXPECT_EQ(code, StatusCode::parse_error);
  EXPECT_EQ(error_of("control:\n  horizon: 1.5\n"), "car.yaml:2:12: control.horizon: expected an integer, got '1.5'");
  EXPECT_EQ(error_of("control:\n  horizon:\n"), "car.yaml:2:3: control.horizon: expected an integer, got nothing");
  EXPECT_EQ(error_of("vehicle:\n  mass_kg: heavy\n"), "car.yaml:2:12: vehicle.mass_kg: expected a number, got 'heavy'");
  EXPECT_EQ(error_of("slam: {particles: -5}"), "car.yaml:1:19: slam.particles: expected a non-negative integer, got '-5'");
  EXPECT_EQ(error_of("slam:\n  detect_kidnap: maybe\n"),
            "car.yaml:2:18: slam.detect_kidnap: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of("slam:\n  association: best\n"),
            "car.yaml:2:16: slam.association: expected one of sample_most_likely, maximum_likelihood, got 'best'");
  EXPECT_EQ(error_of("control: 5\n"), "car.yaml:1:10: control: expected a mapping, got '5'");
  EXPECT_EQ(error_of("perception:\n  ground_plane:\n    prior_normal: [0, 1]\n"),
            "car.yaml:3:19: perception.ground_plane.prior_normal: expected a list of 3 numbers, got a list");
  EXPECT_EQ(error_of("cameras: {name: x}\n"), "car.yaml:1:10: cameras: expected a list, got a mapping");
  EXPECT_EQ(error_of("mission:\n  kind: drag_race\n"),
            "car.yaml:2:9: mission.kind: unknown mission 'drag_race' (acceleration, skidpad, autocross, trackdrive, "
            "ebs_test, inspection)");
  // Unknown keys, with a suggestion when one is close.
  EXPECT_EQ(error_of("control:\n  horizn: 30\n", &code), "car.yaml:2:3: control.horizn: unknown key (did you mean 'horizon'?)");
  EXPECT_EQ(code, StatusCode::parse_error);
  EXPECT_EQ(error_of("planning:\n  centerline:\n    search:\n      brnaching: 2\n"),
            "car.yaml:4:7: planning.centerline.search.brnaching: unknown key (did you mean 'branching'?)");
  EXPECT_EQ(error_of("cameras:\n  - name: a\n    lens: wide\n"), "car.yaml:3:5: cameras[0].lens: unknown key (known: name, source, intrinsics, mount)");
  EXPECT_NE(error_of("frobnicate: 1\n").find("car.yaml:1:1: frobnicate: unknown key (known: vehicle, sensors, can"),
            std::string::npos);
  EXPECT_EQ(error_of("control:\n  horizon: 30\n  horizon: 31\n"), "car.yaml:3:3: control.horizon: duplicate key");
  // Malformed YAML.
  EXPECT_EQ(error_of("control: [1, 2\n", &code).substr(0, 24), "car.yaml:2:1: malformed ");
  EXPECT_EQ(code, StatusCode::parse_error);
  EXPECT_NE(error_of("vehicle:\n  mass_kg: 1\n bad: 2\n").find("car.yaml:3:"), std::string::npos);
  EXPECT_EQ(error_of("- 1\n- 2\n"), "car.yaml:1:1: the file: expected a mapping, got a list");
}

TEST(FsdCarConfig, ImpossibleValuesAreRejectedByTheModules) {
  StatusCode code{};
  EXPECT_EQ(error_of("control:\n  horizon: 1\n", &code), "car.yaml:2:3: control.horizon: horizon must be in [2, 400]");
  EXPECT_EQ(code, StatusCode::invalid_argument);
  EXPECT_EQ(error_of("vehicle: {mass_kg: -3}"), "car.yaml:1:11: vehicle.mass_kg: mass_kg must be finite and > 0");
  EXPECT_EQ(error_of("planning:\n  centerline:\n    search: {branching: 9}\n"),
            "car.yaml:3:14: planning.centerline.search.branching: branching must be in [1, 4]");
  EXPECT_EQ(error_of("slam:\n  min_quality: 2\n"), "car.yaml:2:3: slam.min_quality: min_quality must be in [0, 1]");
  EXPECT_EQ(error_of("estimation:\n  gate_probability: {gss: 1.5}\n"),
            "car.yaml:2:3: estimation.gate_probability: gate_probability must be in (0, 1]");
  EXPECT_EQ(error_of("mission:\n  kind: skidpad\n  laps: 3\n"),
            "car.yaml:3:3: mission.laps: MissionSpec: skidpad drives exactly 4 laps (R, R, L, L)");
  EXPECT_EQ(error_of("ebs:\n  checkup:\n    debounce_s: -1\n").substr(0, 38), "car.yaml:3:5: ebs.checkup.debounce_s: ");
  EXPECT_EQ(error_of("perception:\n  cone_fitter: {max_iterations: 0}\n"),
            "car.yaml:2:17: perception.cone_fitter.max_iterations: max_iterations must be >= 1");
  EXPECT_EQ(error_of("perception: {detector: centernet}\n"),
            "car.yaml:1:14: perception.detector: centernet_model must name the ONNX file when detector is centernet");
  EXPECT_EQ(error_of("perception: {keypoint_sigma_px: 0}\n"),
            "car.yaml:1:14: perception.keypoint_sigma_px: keypoint_sigma_px must be finite and > 0");
  EXPECT_EQ(error_of("perception: {camera_sync_s: -0.1}\n"),
            "car.yaml:1:14: perception.camera_sync_s: camera_sync_s must be finite and >= 0");
  EXPECT_EQ(error_of("perception: {processing_latency_s: .nan}\n"),
            "car.yaml:1:14: perception.processing_latency_s: processing_latency_s must be finite (< 0: measured)");
  EXPECT_EQ(error_of("cameras:\n  - name: a\n    source: {path: /dev/video0}\n    intrinsics: {fx: 0}\n"),
            "car.yaml:4:18: cameras[0].intrinsics.fx: focal lengths must be positive and finite");
  EXPECT_EQ(error_of("cameras:\n  - name: a\n"),
            "car.yaml:2:5: cameras[0].source: path must name the device, video file or image directory");
  EXPECT_EQ(error_of("cameras:\n  - {name: a, source: {path: '0'}}\n  - {name: a, source: {path: '1'}}\n"),
            "car.yaml:3:6: cameras[1].name: name 'a' is already used by cameras[0]");
  // Cross-checks between modules: the estimator's copies of the geometry.
  EXPECT_EQ(error_of("estimation: {gss_x_m: -0.5}\n"),
            "car.yaml:1:14: estimation.gss_x_m: gss_x_m, gss_y_m (-0.5, 0.0) differ from sensors.gss.position "
            "(-0.6, 0.0); set both");
  EXPECT_NE(error_of("vehicle: {lf_m: 0.9}\n").find("estimation: wheelbase_m (1.53) differs from vehicle.lf_m + vehicle.lr_m"),
            std::string::npos);
}

TEST(FsdCarConfig, MissingFile) {
  auto r = load_config("/nonexistent/fsd-car.yaml");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::not_found);
  EXPECT_NE(r.error().message().find("/nonexistent/fsd-car.yaml"), std::string::npos);
}

}  // namespace
}  // namespace fsd::car
