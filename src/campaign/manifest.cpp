// SPDX-License-Identifier: MIT
#include "fsd/campaign/manifest.hpp"

#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atomic_file.hpp"

namespace fsd::campaign {
namespace {

using Json = nlohmann::ordered_json;

Json optional_json(const std::optional<int>& v) { return v ? Json(*v) : Json(nullptr); }
Json optional_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

template <typename T>
void read_optional(const Json& j, const char* key, std::optional<T>& out) {
  if (!j.contains(key) || j[key].is_null()) out.reset();
  else out = j[key].get<T>();
}

Json criteria_json(const Criteria& c) {
  Json j;
  j["finished"] = c.finished;
  j["max_doo"] = optional_json(c.max_doo);
  j["max_off_course"] = optional_json(c.max_off_course);
  j["max_lap1_ratio"] = optional_json(c.max_lap1_ratio);
  j["max_lap_ratio"] = optional_json(c.max_lap_ratio);
  j["max_mpc_restarts"] = optional_json(c.max_mpc_restarts);
  j["max_map_rmse_m"] = optional_json(c.max_map_rmse_m);
  return j;
}

Criteria criteria_of(const Json& j) {
  Criteria c;
  c.finished = j.at("finished").get<bool>();
  read_optional(j, "max_doo", c.max_doo);
  read_optional(j, "max_off_course", c.max_off_course);
  read_optional(j, "max_lap1_ratio", c.max_lap1_ratio);
  read_optional(j, "max_lap_ratio", c.max_lap_ratio);
  read_optional(j, "max_mpc_restarts", c.max_mpc_restarts);
  read_optional(j, "max_map_rmse_m", c.max_map_rmse_m);
  return c;
}

}  // namespace

CaseParams params_of(const PreparedCase& pc) {
  const Case& c = pc.c;
  return {c.index, c.id, pc.hash, c.layout.name, c.mission, c.seed, c.seed_offset,
          c.profile ? c.profile->name : std::string(), c.sweep_values};
}

Manifest make_manifest(const CampaignSpec& spec, const std::vector<PreparedCase>& cases) {
  Manifest m;
  m.name = spec.name;
  m.campaign_file = spec.file;
  m.criteria = spec.criteria;
  for (const auto& s : spec.sweeps) m.sweep_keys.push_back(s.key);
  for (const auto& pc : cases) m.cases.push_back(params_of(pc));
  return m;
}

std::string manifest_json(const Manifest& m) {
  Json j;
  j["format"] = "fsd-campaign manifest 1";
  j["name"] = m.name;
  j["campaign_file"] = m.campaign_file.string();
  j["criteria"] = criteria_json(m.criteria);
  j["sweep_keys"] = m.sweep_keys;
  Json cases = Json::array();
  for (const auto& c : m.cases) {
    Json e;
    e["index"] = c.index;
    e["id"] = c.id;
    e["hash"] = c.hash;
    e["layout"] = c.layout;
    e["mission"] = c.mission;
    e["seed"] = c.seed;
    e["seed_offset"] = c.seed_offset ? Json(*c.seed_offset) : Json(nullptr);
    e["profile"] = c.profile;
    Json sweep = Json::object();
    for (const auto& s : c.sweep_values) sweep[s.key] = s.value;
    e["sweep"] = sweep;
    cases.push_back(e);
  }
  j["cases"] = cases;
  return j.dump(1) + "\n";
}

Expected<Manifest> parse_manifest(const std::string& json, const std::string& source) {
  try {
    const Json j = Json::parse(json);
    if (j.at("format") != "fsd-campaign manifest 1") return Status(StatusCode::parse_error, source + ": not an fsd-campaign manifest");
    Manifest m;
    m.name = j.at("name").get<std::string>();
    m.campaign_file = j.at("campaign_file").get<std::string>();
    m.criteria = criteria_of(j.at("criteria"));
    m.sweep_keys = j.at("sweep_keys").get<std::vector<std::string>>();
    for (const auto& e : j.at("cases")) {
      CaseParams c;
      c.index = e.at("index").get<std::size_t>();
      c.id = e.at("id").get<std::string>();
      c.hash = e.at("hash").get<std::string>();
      c.layout = e.at("layout").get<std::string>();
      c.mission = e.at("mission").get<std::string>();
      c.seed = e.at("seed").get<std::int64_t>();
      if (!e.at("seed_offset").is_null()) c.seed_offset = e.at("seed_offset").get<std::int64_t>();
      c.profile = e.at("profile").get<std::string>();
      for (const auto& [k, v] : e.at("sweep").items()) c.sweep_values.push_back({k, v.get<std::string>()});
      m.cases.push_back(std::move(c));
    }
    return m;
  } catch (const Json::exception& e) {
    return Status(StatusCode::parse_error, source + ": " + e.what());
  }
}

Status write_manifest(const Manifest& m, const std::filesystem::path& out_dir) {
  return detail::write_atomically(out_dir / "campaign.json", manifest_json(m));
}

Expected<Manifest> read_manifest(const std::filesystem::path& out_dir) {
  const auto path = out_dir / "campaign.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::not_found, path.string() + ": no campaign here (fsd-campaign run or slurm writes it)");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_manifest(s.str(), path.string());
}

}  // namespace fsd::campaign
