// SPDX-License-Identifier: MIT
// The simulator's configuration file: every key of the schema reaches the options the
// run and the stack get, every key refuses a wrong value naming itself and its line, the
// shipped profiles, and printing then reading gives the same configuration.
#include "fsd/closed_loop/sim_config.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "fsd/car/config_builder.hpp"
#include "source_dir.hpp"

namespace {

using fsd::car::ConfigField;
using fsd::car::FieldKind;
using fsd::closed_loop::SimConfig;

std::filesystem::path shipped(const char* name) {
  return std::filesystem::path(fsd::testing::source_dir()) / "config" / "sim" / name;
}

/// Every key's value as the schema writes it.
std::map<std::string, std::string> values(SimConfig c) {
  std::map<std::string, std::string> out;
  for (const ConfigField& f : fsd::closed_loop::sim_config_schema(c).fields) out[f.path] = f.write();
  return out;
}

/// What the run and the stack are given, put back into a configuration: a key whose value
/// does not reach them reads back as its default. `vehicle_of_stack`: the vehicle the stack
/// gets instead of the run's.
SimConfig effective(const SimConfig& c, bool vehicle_of_stack) {
  fsd::sim::RunOptions run;
  fsd::closed_loop::apply(c, run);
  fsd::mission::AutonomousSystemOptions stack;
  fsd::closed_loop::apply(c, stack);
  SimConfig e;
  e.vehicle = vehicle_of_stack ? stack.vehicle : run.vehicle;
  e.sensors = run.sensors;
  e.stack.estimation = stack.ekf;
  e.stack.slam = stack.slam;
  e.stack.planning.centerline.search = stack.planner;
  e.stack.control = stack.mpc;
  e.stack.racing = stack.racing;
  e.stack.mission.state_machine = stack.as;
  return e;
}

/// A file setting one key, block style: the key sits on line (number of components).
std::string file_setting(const std::string& path, const std::string& value) {
  std::string out, rest = path;
  for (std::size_t depth = 0;; ++depth) {
    const std::size_t dot = rest.find('.');
    out += std::string(2 * depth, ' ') + rest.substr(0, dot) + ":";
    if (dot == std::string::npos) return out + " " + value + "\n";
    out += "\n";
    rest = rest.substr(dot + 1);
  }
}

int line_of(const std::string& path) { return 1 + static_cast<int>(std::count(path.begin(), path.end(), '.')); }

std::string reals(std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + fsd::car::detail::shortest(0.375 + 0.125 * double(i));
  return s + "]";
}

/// A value of the key's type other than `now`, written as the schema writes it.
std::string other_value(const ConfigField& f, const std::string& now) {
  using fsd::car::detail::shortest;
  switch (f.kind) {
    case FieldKind::real: {
      if (now.find("inf") != std::string::npos || now.find("nan") != std::string::npos) return "1.5";
      const double v = std::stod(now);
      return shortest(v != 0.0 ? v * 1.25 : 0.125);
    }
    case FieldKind::integer:
    case FieldKind::unsigned_integer: return std::to_string(std::stoll(now) + 1);
    case FieldKind::boolean: return now == "true" ? "false" : "true";
    case FieldKind::text: return "\"other\"";
    case FieldKind::choice: return f.choices.front() == now ? f.choices.back() : f.choices.front();
    case FieldKind::real_list: return f.list_size ? reals(f.list_size) : "[[1.5, 2.75], [30.0, 31.25]]";
    case FieldKind::choice_list: {
      std::string s = "[";
      for (std::size_t i = 0; i < f.list_size; ++i) s += (i ? ", " : "") + f.choices[(i + 1) % f.choices.size()];
      return s + "]";
    }
    case FieldKind::text_list: return "[\"a\", \"b\"]";
  }
  return {};
}

/// A value of the wrong type for the key.
std::string wrong_value(const ConfigField& f) {
  switch (f.kind) {
    case FieldKind::real: return "fast";
    case FieldKind::integer: return "1.5";
    case FieldKind::unsigned_integer: return "-1";
    case FieldKind::boolean: return "maybe";
    case FieldKind::text: return "{a: 1}";
    case FieldKind::choice: return "no_such_choice";
    case FieldKind::real_list:
    case FieldKind::choice_list:
    case FieldKind::text_list: return "7";
  }
  return {};
}

TEST(SimConfig, EveryKeyReachesTheRunOrTheStack) {
  const std::map<std::string, std::string> defaults = values(SimConfig{});
  ASSERT_GT(defaults.size(), 100u);
  SimConfig probe;
  for (const ConfigField& f : fsd::closed_loop::sim_config_schema(probe).fields) {
    const std::string value = other_value(f, defaults.at(f.path));
    ASSERT_NE(value, defaults.at(f.path)) << f.path;
    // The key -> field mapping alone (validation off: the value need not suit the module).
    SimConfig loaded;
    auto schema = fsd::closed_loop::sim_config_schema(loaded);
    const fsd::Status s = fsd::car::read_config_tree(YAML::Load(file_setting(f.path, value)), schema, "t.yaml", false);
    ASSERT_TRUE(s.ok()) << f.path << ": " << s.to_string();
    for (const bool vehicle_of_stack : {false, true}) {
      if (vehicle_of_stack && !f.path.starts_with("vehicle.")) continue;
      const auto got = values(effective(loaded, vehicle_of_stack));
      EXPECT_EQ(got.at(f.path), value) << f.path << " does not reach the simulation";
      for (const auto& [path, v] : got)
        if (path != f.path) {
          EXPECT_EQ(v, defaults.at(path)) << "setting " << f.path << " changed " << path;
        }
    }
  }
}

TEST(SimConfig, EveryKeyRefusesAWrongTypeNamingItselfAndItsLine) {
  SimConfig probe;
  for (const ConfigField& f : fsd::closed_loop::sim_config_schema(probe).fields) {
    auto r = fsd::closed_loop::parse_sim_config(file_setting(f.path, wrong_value(f)), "bad.yaml");
    ASSERT_FALSE(r.has_value()) << f.path << " took a wrong value";
    EXPECT_NE(r.error().message().find("bad.yaml:" + std::to_string(line_of(f.path)) + ":"), std::string::npos)
        << r.error().message();
    EXPECT_NE(r.error().message().find(f.path), std::string::npos) << r.error().message();
  }
}

TEST(SimConfig, NonFiniteNumbersOfTheSimulatorsSectionsAreRefused) {
  SimConfig probe;
  for (const ConfigField& f : fsd::closed_loop::sim_config_schema(probe).fields) {
    if (f.path.starts_with("stack.") || (f.kind != FieldKind::real && f.kind != FieldKind::real_list)) continue;
    const std::string value = f.kind == FieldKind::real ? ".nan" : f.list_size ? "[.inf, 0.0]" : "[[0.0, .inf]]";
    auto r = fsd::closed_loop::parse_sim_config(file_setting(f.path, value), "nan.yaml");
    ASSERT_FALSE(r.has_value()) << f.path << " took " << value;
    EXPECT_NE(r.error().message().find("nan.yaml:" + std::to_string(line_of(f.path)) + ":"), std::string::npos)
        << r.error().message();
    EXPECT_NE(r.error().message().find(f.path + ": expected a finite number"), std::string::npos)
        << r.error().message();
  }
}

TEST(SimConfig, OutOfRangeValuesNameTheKeyAndLine) {
  const struct {
    const char* path;
    const char* value;
  } cases[] = {
      {"detector.near_camera.miss_probability", "1.5"},
      {"detector.color_unknown_probability", "-0.1"},
      {"detector.false_positive_mean_per_frame", "1000.0"},
      {"detector.max_false_positives_per_frame", "5000"},
      {"detector.stereo_camera.fov_rad", "7.0"},
      {"detector.schedule.rate_hz", "0.0"},
      {"sensors.gnss.schedule.latency_s", "-0.01"},
      {"sensors.imu.accel_sigma_mps2", "-1.0"},
      {"sensors.gss.velocity_sigma_mps", "-0.5"},
      {"sensors.gnss.schedule.outages", "[[20.0, 10.0]]"},
      {"vehicle.mass_kg", "-230.0"},
      {"vehicle.drag_area_m2", "-1.0"},        // "aerodynamic coefficients must be ...": the one key set
      {"vehicle.max_brake_force_N", "-5.0"},
      {"stack.control.horizon", "0"},
      {"stack.racing.lane.margin_m", "-0.1"},
  };
  for (const auto& c : cases) {
    auto r = fsd::closed_loop::parse_sim_config(file_setting(c.path, c.value), "range.yaml");
    ASSERT_FALSE(r.has_value()) << c.path << " took " << c.value;
    EXPECT_EQ(r.error().code(), fsd::StatusCode::invalid_argument) << r.error().message();
    EXPECT_NE(r.error().message().find("range.yaml:" + std::to_string(line_of(c.path)) + ":"), std::string::npos)
        << r.error().message();
    EXPECT_NE(r.error().message().find(c.path), std::string::npos) << r.error().message();
  }
}

TEST(SimConfig, UnknownKeysAndStackGroupsTheSimulatorDoesNotApplyAreRefused) {
  const struct {
    const char* text;
    const char* where;  ///< "line: key path"
  } cases[] = {
      {"detector:\n  false_positives: 2\n", ":2:3: detector.false_positives: unknown key"},
      {"sensors:\n  lidar:\n    rate_hz: 10\n", ":2:3: sensors.lidar: unknown key"},
      {"stack:\n  can:\n    interface: vcan0\n", ":2:3: stack.can: unknown key"},
      {"stack:\n  mission:\n    laps: 3\n", ":3:5: stack.mission.laps: unknown key"},
      {"stack:\n  vehicle:\n    mass_kg: 250.0\n", ":2:3: stack.vehicle: unknown key"},
      {"vehicles:\n  mass_kg: 250.0\n", ":1:1: vehicles: unknown key"},
  };
  for (const auto& c : cases) {
    auto r = fsd::closed_loop::parse_sim_config(c.text, "unknown.yaml");
    ASSERT_FALSE(r.has_value()) << c.text;
    EXPECT_EQ(r.error().code(), fsd::StatusCode::parse_error);
    EXPECT_NE(r.error().message().find(std::string("unknown.yaml") + c.where), std::string::npos)
        << r.error().message();
  }
  auto r = fsd::closed_loop::parse_sim_config("vehicle: {mass_kg: 250.0}\nvehicle: {mass_kg: 260.0}\n", "dup.yaml");
  EXPECT_FALSE(r.has_value());
}

TEST(SimConfig, PlausibleValuesAreTaken) {
  auto r = fsd::closed_loop::parse_sim_config(
      "vehicle:\n  mass_kg: 280.0\n  friction_scale: 0.6\n"
      "sensors:\n  gnss:\n    schedule:\n      outages: [[10.0, 15.0], [40.0, 41.0]]\n    degraded: [[0.0, 5.0]]\n"
      "  gss:\n    schedule:\n      rate_hz: 50.0\n"
      "detector:\n  near_camera:\n    max_range_m: 15.0\n    miss_probability: 0.3\n"
      "  false_positive_mean_per_frame: 3.0\n  color_unknown_probability: 0.4\n"
      "stack:\n  control:\n    horizon: 30\n  slam:\n    particles: 30\n",
      "plausible.yaml");
  ASSERT_TRUE(r.has_value()) << r.error().message();
  EXPECT_EQ(r->vehicle.mass_kg, 280.0);
  ASSERT_EQ(r->sensors.gnss.schedule.outages.size(), 2u);
  EXPECT_EQ(r->sensors.gnss.schedule.outages[1].end_s, 41.0);
  EXPECT_EQ(r->sensors.cones.near_camera.miss_probability, 0.3);
  EXPECT_EQ(r->stack.control.horizon, 30);
}

TEST(SimConfig, AnEmptyFileIsTheBuiltInConfiguration) {
  for (const char* text : {"", "# nothing\n", "detector:\n"}) {
    auto r = fsd::closed_loop::parse_sim_config(text);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    EXPECT_EQ(values(*r), values(SimConfig{}));
  }
}

TEST(SimConfig, PrintedConfigurationReadsBackTheSame) {
  auto harsh = fsd::closed_loop::load_sim_config(shipped("harsh.yaml"));
  ASSERT_TRUE(harsh.has_value()) << harsh.error().message();
  for (const SimConfig& c : {SimConfig{}, *harsh}) {
    auto again = fsd::closed_loop::parse_sim_config(fsd::closed_loop::sim_config_yaml(c), "printed.yaml");
    ASSERT_TRUE(again.has_value()) << again.error().message();
    EXPECT_EQ(values(*again), values(c));
    EXPECT_EQ(fsd::closed_loop::sim_config_yaml(*again), fsd::closed_loop::sim_config_yaml(c));
    EXPECT_EQ(fsd::closed_loop::sim_config_hash(*again), fsd::closed_loop::sim_config_hash(c));
  }
  EXPECT_NE(fsd::closed_loop::sim_config_hash(*harsh), fsd::closed_loop::sim_config_hash(SimConfig{}));
}

TEST(SimConfig, DefaultProfileIsTheBuiltInConfiguration) {
  auto d = fsd::closed_loop::load_sim_config(shipped("default.yaml"));
  ASSERT_TRUE(d.has_value()) << d.error().message();
  EXPECT_EQ(values(*d), values(SimConfig{}));
  // Every key is written out, so the file documents the whole schema.
  std::ifstream in(shipped("default.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, fsd::closed_loop::sim_config_yaml(SimConfig{}))
      << "config/sim/default.yaml is stale: fsd-sim --print-config > config/sim/default.yaml";
}

TEST(SimConfig, HarshProfileIsHarsh) {
  auto h = fsd::closed_loop::load_sim_config(shipped("harsh.yaml"));
  ASSERT_TRUE(h.has_value()) << h.error().message();
  const fsd::sim::ConeDetectorSimOptions today{}, &d = h->sensors.cones;
  EXPECT_GE(d.false_positive_mean_per_frame, 1.0);
  EXPECT_GE(d.color_unknown_probability, 0.1);
  for (const auto* cams : {&today.near_camera, &today.stereo_camera}) {
    const auto& cam = cams == &today.near_camera ? d.near_camera : d.stereo_camera;
    EXPECT_GE(cam.miss_probability, 0.1);
    EXPECT_EQ(cam.range_sigma_ref_m, 2.0 * cams->range_sigma_ref_m);
    EXPECT_EQ(cam.range_sigma_min_m, 2.0 * cams->range_sigma_min_m);
  }
}

// The campaigns' sensor-fault profiles are fsd-sim --config files too: each loads and sets
// what its comment says it sets (a profile the loader refuses would stop its campaign).
TEST(SimConfig, CampaignProfilesLoadAndSetTheirFault) {
  const auto dir = std::filesystem::path(fsd::testing::source_dir()) / "campaigns" / "profiles";
  auto load = [&](const char* name) {
    auto c = fsd::closed_loop::load_sim_config(dir / name);
    EXPECT_TRUE(c.has_value()) << name << ": " << c.error().message();
    return c.has_value() ? *c : fsd::closed_loop::SimConfig{};
  };
  auto only_window = [](const auto& outages, double start_s, double end_s) {
    return outages.size() == 1 && outages[0].start_s == start_s && outages[0].end_s == end_s;
  };
  EXPECT_TRUE(only_window(load("gnss-outage-racing.yaml").sensors.gnss.schedule.outages, 50.0, 70.0));
  EXPECT_TRUE(only_window(load("gnss-outage-mapping.yaml").sensors.gnss.schedule.outages, 10.0, 25.0));
  EXPECT_TRUE(only_window(load("gss-outage.yaml").sensors.gss.schedule.outages, 50.0, 70.0));
  const auto both = load("gnss-gss-outage-racing.yaml");
  EXPECT_TRUE(only_window(both.sensors.gnss.schedule.outages, 50.0, 70.0));
  EXPECT_TRUE(only_window(both.sensors.gss.schedule.outages, 50.0, 70.0));
  const auto both_mapping = load("gnss-gss-outage-mapping.yaml");
  EXPECT_TRUE(only_window(both_mapping.sensors.gnss.schedule.outages, 10.0, 25.0));
  EXPECT_TRUE(only_window(both_mapping.sensors.gss.schedule.outages, 10.0, 25.0));
  EXPECT_EQ(load("false-positives.yaml").sensors.cones.false_positive_mean_per_frame, 1.5);
  EXPECT_EQ(load("colour-confusion.yaml").sensors.cones.color_confusion_probability, 0.3);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.path().extension() == ".yaml";
  EXPECT_EQ(files, 7u) << "a new profile in campaigns/profiles needs its line above";
}

}  // namespace
