// SPDX-License-Identifier: MIT
#include "fsd/campaign/campaign_spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "fsd/sim/track_families.hpp"

namespace fsd::campaign {
namespace {

bool one_of(const std::string& v, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (v == n) return true;
  return false;
}

std::string check_integer(const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || errno != 0 || *end != '\0' || n < lo || n > hi)
    return "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'";
  return "";
}

std::string check_number(const std::string& v, double lo, double hi, const char* range) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi)
    return std::string("expected a number in ") + range + ", got '" + v + "'";
  return "";
}

}  // namespace

const std::vector<std::string>& sim_setting_keys() {
  static const std::vector<std::string> keys{"laps",       "driver",       "estimator", "slam",
                                             "perception", "camera_scale", "detector",  "model"};
  return keys;
}

const std::vector<std::string>& generator_families() {
  static const std::vector<std::string> families = [] {
    std::vector<std::string> f{"random"};
    for (sim::TrackFamily family : sim::kTrackFamilies) f.emplace_back(sim::to_string(family));
    return f;
  }();
  return families;
}

std::string check_sim_setting(const std::string& key, const std::string& value) {
  if (key == "laps") return check_integer(value, 1, 1000);
  if (key == "driver")
    return one_of(value, {"stack", "oracle", "mpc"}) ? "" : "expected stack, oracle or mpc, got '" + value + "'";
  if (key == "estimator" || key == "slam")
    return one_of(value, {"on", "off"}) ? "" : "expected on or off, got '" + value + "'";
  if (key == "perception")
    return one_of(value, {"sim", "camera"}) ? "" : "expected sim or camera, got '" + value + "'";
  if (key == "camera_scale") return check_number(value, 0.1, 1.0, "[0.1, 1]");
  if (key == "detector")
    return one_of(value, {"classical", "net"}) ? "" : "expected classical or net, got '" + value + "'";
  if (key == "model") return value.empty() ? "expected a model file" : "";
  std::string known;
  for (const auto& k : sim_setting_keys()) known += (known.empty() ? "" : ", ") + k;
  return "not an fsd-sim option (known: " + known + ", or config.<key> for a profile key)";
}

}  // namespace fsd::campaign
