// SPDX-License-Identifier: MIT
#include "fsd/closed_loop/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "fsd/car/config_builder.hpp"

namespace fsd::closed_loop {
namespace {

using namespace car::detail;  // the schema builder's scalar helpers
using car::ConfigBuilder;
using car::ConfigField;
using car::ConfigSchema;
using car::FieldKind;

// ---------------------------------------------------------------------------------------
// The simulator's own sections.

/// A list of [start_s, end_s] windows: an outage or a degraded-fix window.
void describe(ConfigBuilder& b, const std::string& name, std::vector<sim::TimeInterval>& v, std::string doc) {
  b.field(name, std::move(doc), FieldKind::real_list,
          [&v](const YAML::Node& n) -> std::string {
            if (!n.IsSequence()) return "expected a list of [start_s, end_s] pairs, got " + node_kind(n);
            std::vector<sim::TimeInterval> out(n.size());
            for (std::size_t i = 0; i < n.size(); ++i) {
              const YAML::Node e = n[i];
              const bool pair = e.IsSequence() && e.size() == 2 && e[0].IsScalar() && e[1].IsScalar();
              if (!pair || !parse_real(e[0].Scalar(), out[i].start_s) || !parse_real(e[1].Scalar(), out[i].end_s))
                return "element " + std::to_string(i) + ": expected [start_s, end_s], got " + node_kind(e);
            }
            v = std::move(out);
            return {};
          },
          [&v] {
            std::string s = "[";
            for (std::size_t i = 0; i < v.size(); ++i)
              s += (i ? ", [" : "[") + shortest(v[i].start_s) + ", " + shortest(v[i].end_s) + "]";
            return s + "]";
          });
}

void describe(ConfigBuilder& b, sim::ScheduleOptions& s) {
  FSD_CONFIG_OPT(b, s, rate_hz, "sample rate [Hz]");
  FSD_CONFIG_OPT(b, s, latency_s, "sample time to arrival at the stack [s]");
  FSD_CONFIG_OPT(b, s, first_sample_s, "time of the first sample (phase between sensors) [s]");
  describe(b, "outages", s.outages, "no reading for sample times inside these windows: [[start_s, end_s], ...] [s]");
}

void schedule(ConfigBuilder& b, sim::ScheduleOptions& s) {
  b.group("schedule", "when samples are taken and arrive", [&] { describe(b, s); });
}

void describe(ConfigBuilder& b, sim::GnssSimOptions& g) {
  schedule(b, g.schedule);
  FSD_CONFIG_OPT(b, g, position_sigma_m, "position noise with RTK, per ENU axis [m]");
  FSD_CONFIG_OPT(b, g, yaw_sigma_rad, "dual-antenna heading noise [rad]");
  FSD_CONFIG_OPT(b, g, velocity_sigma_mps, "velocity noise per ENU axis [m/s]");
  FSD_CONFIG_OPT(b, g, degraded_position_sigma_m, "position noise without RTK corrections [m]");
  FSD_CONFIG_OPT(b, g, degraded_yaw_sigma_rad, "heading noise without RTK corrections [rad]");
  FSD_CONFIG_OPT(b, g, degraded_velocity_sigma_mps, "velocity noise without RTK corrections [m/s]");
  describe(b, "degraded", g.degraded, "fixes inside these windows lack RTK: [[start_s, end_s], ...] [s]");
}

void describe(ConfigBuilder& b, sim::ImuSimOptions& i) {
  schedule(b, i.schedule);
  FSD_CONFIG_OPT(b, i, accel_sigma_mps2, "acceleration white noise per axis [m/s^2]");
  FSD_CONFIG_OPT(b, i, yaw_rate_sigma_radps, "yaw-rate white noise [rad/s]");
  FSD_CONFIG_OPT(b, i, accel_bias_mps2, "constant acceleration bias [x, y], vehicle frame [m/s^2]");
  FSD_CONFIG_OPT(b, i, yaw_rate_bias_radps, "constant yaw-rate bias [rad/s]");
}

void describe(ConfigBuilder& b, sim::GssSimOptions& g) {
  schedule(b, g.schedule);
  FSD_CONFIG_OPT(b, g, lever_arm_m, "mounting point [x, y] in the vehicle frame [m]");
  FSD_CONFIG_OPT(b, g, velocity_sigma_mps, "velocity white noise per axis [m/s]");
}

void describe(ConfigBuilder& b, sim::ConeCameraOptions& c) {
  FSD_CONFIG_OPT(b, c, enabled, "the camera detects cones");
  FSD_CONFIG_OPT(b, c, mount_m, "camera position [x, y] in the vehicle frame [m]");
  FSD_CONFIG_OPT(b, c, heading_rad, "optical axis relative to vehicle x [rad]");
  FSD_CONFIG_OPT(b, c, fov_rad, "horizontal field of view, (0, 2 pi] [rad]");
  FSD_CONFIG_OPT(b, c, min_range_m, "closer cones are not detected [m]");
  FSD_CONFIG_OPT(b, c, max_range_m, "farther cones are not detected [m]");
  FSD_CONFIG_OPT(b, c, range_sigma_ref_m, "radial noise sigma at ref_range_m [m]");
  FSD_CONFIG_OPT(b, c, ref_range_m, "reference range of the radial noise [m]");
  FSD_CONFIG_OPT(b, c, range_sigma_exponent, "radial sigma grows with (range / ref_range_m)^this, [0, 8]");
  FSD_CONFIG_OPT(b, c, range_sigma_min_m, "floor of the radial sigma [m]");
  FSD_CONFIG_OPT(b, c, bearing_sigma_rad, "tangential sigma = range x this [rad]");
  FSD_CONFIG_OPT(b, c, miss_probability, "a visible cone is not reported, per sighting [0..1]");
}

void describe(ConfigBuilder& b, sim::ConeDetectorSimOptions& d) {
  schedule(b, d.schedule);
  b.group("near_camera", "the two overlapping mono cameras (125 deg together)", [&] { describe(b, d.near_camera); });
  b.group("stereo_camera", "the far-range stereo camera", [&] { describe(b, d.stereo_camera); });
  FSD_CONFIG_OPT(b, d, color_unknown_probability, "a detection's colour is reported unknown [0..1]");
  FSD_CONFIG_OPT(b, d, color_confusion_probability, "a detection is reported as another known colour [0..1]");
  FSD_CONFIG_OPT(b, d, color_swap_probability, "blue is reported yellow and vice versa [0..1]");
  FSD_CONFIG_OPT(b, d, false_positive_mean_per_frame, "false cones per frame, Poisson mean, [0, 100]");
  FSD_CONFIG_OPT(b, d, max_false_positives_per_frame, "at most this many false cones per frame, <= 1000");
  FSD_CONFIG_OPT(b, d, occlusion, "cones behind nearer cones are hidden");
}

template <typename T>
std::function<bool(std::string*)> valid_of(const T& o) {
  return [&o](std::string* why) { return o.valid(why); };
}

/// Every number of the simulator's own sections is a physical quantity: finite. The
/// modules' valid() checks most, this names the key for all of them.
void require_finite(ConfigSchema& s, std::size_t first_field) {
  for (std::size_t i = first_field; i < s.fields.size(); ++i) {
    ConfigField& f = s.fields[i];
    if (f.kind != FieldKind::real && f.kind != FieldKind::real_list) continue;
    f.read = [read = f.read, write = f.write](const YAML::Node& n) -> std::string {
      if (std::string what = read(n); !what.empty()) return what;
      const std::string v = write();
      if (v.find(".nan") != std::string::npos || v.find(".inf") != std::string::npos)
        return "expected a finite number, got " + node_kind(n);
      return {};
    };
  }
}

// ---------------------------------------------------------------------------------------
// The stack section: fsd-car's key tree, restricted to sim_stack_groups().

bool under(const std::string& path, const std::string& root) {
  return path == root || path.starts_with(root + ".");
}

/// `path` is one of the groups or inside one, or a group that leads to one ("planning").
bool stack_key(const std::string& path, bool is_group) {
  for (const std::string& g : sim_stack_groups())
    if (under(path, g) || (is_group && g.starts_with(path + "."))) return true;
  return false;
}

void describe_stack(ConfigBuilder& b, car::FsdCarConfig& c) {
  ConfigSchema car = car::config_schema(c);
  for (const auto& [is_group, index] : car.order) {
    const std::string& path = is_group ? car.groups[index].path : car.fields[index].path;
    if (!stack_key(path, is_group)) continue;
    if (is_group) {
      b.schema.order.emplace_back(true, b.schema.groups.size());
      b.schema.groups.push_back(car.groups[index]);
      b.schema.groups.back().path = "stack." + path;
    } else {
      b.schema.order.emplace_back(false, b.schema.fields.size());
      b.schema.fields.push_back(car.fields[index]);
      b.schema.fields.back().path = "stack." + path;
    }
  }
}

std::string location(std::string_view name, const YAML::Mark& m) {
  if (m.is_null()) return std::string(name);
  return std::string(name) + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::size_t depth_of(const std::string& path) {
  return static_cast<std::size_t>(std::count(path.begin(), path.end(), '.'));
}

}  // namespace

const std::vector<std::string>& sim_stack_groups() {
  static const std::vector<std::string> kGroups{"mission.state_machine", "estimation", "slam",
                                                "planning.centerline.search", "control", "racing"};
  return kGroups;
}

ConfigSchema sim_config_schema(SimConfig& c) {
  ConfigBuilder b;
  b.group("vehicle", "vehicle parameters (fsd::VehicleParams, as fsd-car's vehicle section)",
          [&] { car::describe(b, c.vehicle); }, valid_of(c.vehicle));
  b.group("sensors", "simulated vehicle sensors (fsd::sim)", [&] {
    b.group("gnss", "dual-antenna RTK GNSS (GnssSimOptions)", [&] { describe(b, c.sensors.gnss); },
            valid_of(c.sensors.gnss));
    b.group("imu", "IMU (ImuSimOptions)", [&] { describe(b, c.sensors.imu); }, valid_of(c.sensors.imu));
    b.group("gss", "optical ground-speed sensor (GssSimOptions)", [&] { describe(b, c.sensors.gss); },
            valid_of(c.sensors.gss));
  });
  b.group("detector", "statistical cone detector (ConeDetectorSimOptions)", [&] { describe(b, c.sensors.cones); },
          valid_of(c.sensors.cones));
  require_finite(b.schema, 0);
  b.group("stack", "the stack's module options: fsd-car's keys of these groups", [&] { describe_stack(b, c.stack); });
  return std::move(b.schema);
}

Expected<SimConfig> parse_sim_config(std::string_view yaml, std::string_view name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    return Status(StatusCode::parse_error, location(name, e.mark) + ": malformed YAML: " + e.msg);
  }
  SimConfig config;
  ConfigSchema schema = sim_config_schema(config);
  if (Status s = car::read_config_tree(root, schema, name); !s.ok()) return s;
  return config;
}

Expected<SimConfig> load_sim_config(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::not_found, path.string() + ": cannot open the configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_sim_config(text.str(), path.string());
}

std::string sim_config_yaml(const SimConfig& config) {
  SimConfig bound = config;  // the schema's writers read through non-const bindings
  const ConfigSchema schema = sim_config_schema(bound);
  std::ostringstream out;
  out << "# fsd-sim configuration (fsd-sim --config FILE): every key with its value (docs/sim.md).\n"
         "# A missing key keeps the built-in default; unknown keys, wrong types and\n"
         "# impossible values are errors.\n";
  for (const auto& [is_group, index] : schema.order) {
    const std::string& path = is_group ? schema.groups[index].path : schema.fields[index].path;
    const std::string indent(2 * depth_of(path), ' ');
    const std::string& doc = is_group ? schema.groups[index].doc : schema.fields[index].doc;
    if (is_group && depth_of(path) == 0) out << "\n";
    out << indent << "# " << doc << "\n" << indent << last_component(path) << ":";
    out << (is_group ? std::string() : " " + schema.fields[index].write()) << "\n";
  }
  return out.str();
}

std::string sim_config_hash(const SimConfig& config) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bit
  for (const char ch : sim_config_yaml(config)) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

void apply(const SimConfig& config, sim::RunOptions& run) {
  run.vehicle = config.vehicle;
  run.sensors = config.sensors;
}

void apply(const SimConfig& config, mission::AutonomousSystemOptions& stack) {
  stack.vehicle = config.vehicle;
  stack.ekf = config.stack.estimation;
  stack.slam = config.stack.slam;
  stack.planner = config.stack.planning.centerline.search;
  stack.mpc = config.stack.control;
  stack.racing = config.stack.racing;
  stack.as = config.stack.mission.state_machine;
}

}  // namespace fsd::closed_loop
