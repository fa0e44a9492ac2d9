// SPDX-License-Identifier: MIT
#include "fsd/campaign/case.hpp"

#include <cctype>
#include <map>

namespace fsd::campaign {
namespace {

constexpr std::int64_t kMaxSeed = 2147483647;

bool suits(LayoutKind kind, const std::string& mission) {
  const bool handbook_event = mission == "acceleration" || mission == "skidpad";
  if (kind == LayoutKind::handbook) return handbook_event;      // the rules' layouts of those two
  if (kind == LayoutKind::generator) return !handbook_event;    // generated layouts are closed tracks
  return true;                                                  // fsd-sim checks a file's shape
}

std::string id_part(const std::string& s) {
  std::string out = s;
  for (char& ch : out)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-')) ch = '_';
  return out;
}

/// The sweep values of combination `k` (mixed radix, the last sweep fastest).
std::vector<Setting> combination(const std::vector<Sweep>& sweeps, std::size_t k) {
  std::vector<Setting> out(sweeps.size());
  for (std::size_t i = sweeps.size(); i-- > 0;) {
    out[i] = {sweeps[i].key, sweeps[i].values[k % sweeps[i].values.size()]};
    k /= sweeps[i].values.size();
  }
  return out;
}

Case make_case(const CampaignSpec& spec, const Layout& l, const std::string& mission, const std::optional<Profile>& profile,
               const std::vector<Setting>& sweep, std::int64_t seed, std::optional<std::int64_t> offset) {
  Case c;
  c.layout = l;
  c.mission = mission;
  c.seed = seed;
  c.seed_offset = offset;
  c.profile = profile;
  c.sweep_values = sweep;
  c.id = id_part(l.name) + "_" + mission + "_s" + std::to_string(seed);
  if (profile) c.id += "_" + id_part(profile->name);
  for (const auto& s : sweep) c.id += "_" + id_part(s.key) + "=" + id_part(s.value);
  // fsd-sim's flags in one order: sim: and the swept ones; laps only where fsd-sim takes it.
  for (const auto& key : sim_setting_keys()) {
    if (key == "laps" && mission != "trackdrive") continue;
    for (const auto& s : spec.sim)
      if (s.key == key) c.sim.push_back(s);
    for (const auto& s : sweep)
      if (s.key == key) c.sim.push_back(s);
  }
  for (const auto& s : sweep)
    if (s.key.starts_with("config.")) c.config.push_back({s.key.substr(7), s.value});
  return c;
}

}  // namespace

std::string seed_column(const Case& c) {
  return c.seed_offset ? "+" + std::to_string(*c.seed_offset) : std::to_string(c.seed);
}

namespace {

/// The cases of one layout and mission, appended to `out` (ids checked against `ids`).
Status add_cases(const CampaignSpec& spec, const Layout& l, const std::string& mission,
                 const std::vector<std::optional<Profile>>& profiles, std::vector<Case>& out,
                 std::map<std::string, std::size_t>& ids) {
  const std::string at = spec.file.string() + ":" + std::to_string(l.line) + ": layout '" + l.name + "'";
  if (!suits(l.kind, mission))
    return Status(StatusCode::invalid_argument, at + " does not suit the mission " + mission +
                                                    " (handbook layouts: acceleration and skidpad; generated: "
                                                    "autocross and trackdrive)");
  const SeedSpec& seeds = l.seeds ? *l.seeds : spec.seeds;
  std::size_t combos = 1;
  for (const auto& s : spec.sweeps) combos *= s.values.size();
  for (const auto& profile : profiles)
    for (std::size_t k = 0; k < combos; ++k)
      for (std::int64_t v : seeds.values) {
        const std::int64_t seed = seeds.relative ? l.seed + v : v;
        if (seed < 0 || seed > kMaxSeed)
          return Status(StatusCode::out_of_range, at + " with seed offset " + std::to_string(v) + " gives seed " +
                                                      std::to_string(seed) + ", outside [0, 2^31)");
        const auto offset = seeds.relative ? std::optional<std::int64_t>(v) : std::nullopt;
        Case c = make_case(spec, l, mission, profile, combination(spec.sweeps, k), seed, offset);
        c.index = out.size();
        if (auto [it, fresh] = ids.emplace(c.id, c.index); !fresh)
          return Status(StatusCode::invalid_argument,
                        spec.file.string() + ": cases " + std::to_string(it->second) + " and " + std::to_string(c.index) +
                            " would share the id '" + c.id +
                            "' (two sweep values that differ only in characters other than letters, digits and . _ + -)");
        out.push_back(std::move(c));
      }
  return {};
}

}  // namespace

Expected<std::vector<Case>> expand_cases(const CampaignSpec& spec) {
  std::vector<std::optional<Profile>> profiles;
  for (const auto& p : spec.profiles) profiles.emplace_back(p);
  if (profiles.empty()) profiles.emplace_back(std::nullopt);
  std::vector<Case> out;
  std::map<std::string, std::size_t> ids;
  for (const auto& l : spec.layouts)
    for (const auto& mission : l.missions.empty() ? spec.missions : l.missions)
      if (Status st = add_cases(spec, l, mission, profiles, out, ids); !st.ok()) return st;
  return out;
}

}  // namespace fsd::campaign
