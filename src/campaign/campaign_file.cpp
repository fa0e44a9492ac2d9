// SPDX-License-Identifier: MIT
#include "fsd/campaign/campaign_file.hpp"

#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "fsd/io/track_io.hpp"
#include "yaml_fields.hpp"

namespace fsd::campaign {
namespace {

using detail::CampaignError;
using detail::fail;
using Path = std::filesystem::path;

const std::vector<std::string> kTopKeys{"name",         "description", "mission",  "missions", "layouts",
                                        "sensor_seeds", "sensor_seed_offsets", "profiles", "sim", "sweep",
                                        "criteria"};
const std::vector<std::string> kMissions{"acceleration", "skidpad", "autocross", "trackdrive"};
constexpr std::int64_t kMaxSeed = 2147483647;

Path resolve(const Path& base, const std::string& p) {
  const Path path(p);
  return (path.is_absolute() ? path : base / path).lexically_normal();
}

/// A layout name as a folder name: letters, digits and . _ + - only.
std::string sanitized(const std::string& s) {
  std::string out = s;
  for (char& ch : out)
    if (!detail::is_name_char(ch)) ch = '_';
  return out;
}

/// The label of a track file: its stem, without the EPFL "_cones" suffix.
std::string file_label(const Path& file) {
  std::string stem = file.stem().string();
  if (stem.size() > 6 && stem.ends_with("_cones")) stem.resize(stem.size() - 6);
  return sanitized(stem);
}

Layout layout(std::string name, LayoutKind kind, Path file, std::string source, std::int64_t seed, int line) {
  Layout l;
  l.name = std::move(name);
  l.kind = kind;
  l.file = std::move(file);
  l.source = std::move(source);
  l.seed = seed;
  l.line = line;
  return l;
}

void check_track_file(const YAML::Node& n, const std::string& key, const std::string& given, const Path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) fail(n, key, "no such track file '" + given + "' (" + file.string() + ")");
  if (auto t = io::read_track(file); !t) fail(n, key, t.error().message());
}

std::string explicit_name(const YAML::Node& n, const std::string& key, const std::string& fallback) {
  if (!n["name"]) return fallback;
  const std::string name = detail::scalar(n["name"], key + ".name");
  if (name.empty() || !std::all_of(name.begin(), name.end(), detail::is_name_char))
    fail(n["name"], key + ".name", "use letters, digits and . _ + - only, got '" + name + "'");
  return name;
}

std::int64_t base_seed(const YAML::Node& n, const std::string& key) {
  return n["seed"] ? detail::integer(n["seed"], key + ".seed", 0, kMaxSeed) : 1;
}

std::vector<std::string> mission_list(const YAML::Node& n, const std::string& key) {
  std::vector<std::string> out = detail::scalar_list(n, key);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::find(kMissions.begin(), kMissions.end(), out[i]) == kMissions.end())
      fail(n.IsSequence() ? n[i] : n, key, "unknown mission '" + out[i] + "' (" + detail::joined(kMissions) + ")");
  return out;
}

/// sensor_seeds: or sensor_seed_offsets: of mapping `n`; none when neither is given.
std::optional<SeedSpec> seed_spec(const YAML::Node& n, const std::string& prefix) {
  if (n["sensor_seeds"] && n["sensor_seed_offsets"])
    fail(n["sensor_seed_offsets"], prefix + "sensor_seed_offsets", "give sensor_seeds: or sensor_seed_offsets:, not both");
  if (n["sensor_seeds"]) return SeedSpec{false, detail::seed_list(n["sensor_seeds"], prefix + "sensor_seeds", kMaxSeed)};
  if (n["sensor_seed_offsets"])
    return SeedSpec{true, detail::seed_list(n["sensor_seed_offsets"], prefix + "sensor_seed_offsets", kMaxSeed)};
  return std::nullopt;
}

/// A layout entry's own missions and sensor seeds, for every layout it made.
void apply_overrides(const YAML::Node& n, const std::string& key, std::vector<Layout>& out, std::size_t first) {
  const auto seeds = seed_spec(n, key + ".");
  const auto missions = n["missions"] ? mission_list(n["missions"], key + ".missions") : std::vector<std::string>{};
  for (std::size_t i = first; i < out.size(); ++i) {
    out[i].seeds = seeds;
    out[i].missions = missions;
  }
}

/// The keys a layout entry of this kind may hold.
std::vector<std::string> layout_keys(std::initializer_list<const char*> own) {
  std::vector<std::string> keys(own.begin(), own.end());
  keys.insert(keys.end(), {"missions", "sensor_seeds", "sensor_seed_offsets"});
  return keys;
}

void parse_glob(const YAML::Node& n, const std::string& key, const Path& base, std::vector<Layout>& out) {
  const std::string pattern = detail::scalar(n["glob"], key + ".glob");
  const std::string full = resolve(base, pattern).string();
  glob_t g{};
  const int rc = ::glob(full.c_str(), GLOB_ERR, nullptr, &g);
  std::vector<std::string> files;
  for (std::size_t i = 0; rc == 0 && i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (files.empty()) fail(n["glob"], key + ".glob", "no file matches '" + pattern + "' (" + full + ")");
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    check_track_file(n["glob"], key + ".glob", f, f);
    out.push_back(layout(file_label(f), LayoutKind::file, f, "", base_seed(n, key), detail::line(n)));
  }
}

void parse_generator(const YAML::Node& n, const std::string& key, std::vector<Layout>& out) {
  const std::string family = detail::scalar(n["generator"], key + ".generator");
  const auto& fams = generator_families();
  if (std::find(fams.begin(), fams.end(), family) == fams.end())
    fail(n["generator"], key + ".generator", "unknown generator family '" + family + "' (known: " + detail::joined(fams) + ")");
  if (!n["seeds"]) fail(n, key, "a generator needs seeds: (track seeds, e.g. 1-20)");
  for (std::int64_t s : detail::seed_list(n["seeds"], key + ".seeds", kMaxSeed))
    out.push_back(layout(family + "-" + std::to_string(s), LayoutKind::generator, {}, family, s, detail::line(n)));
}

void parse_layout(const YAML::Node& n, const std::string& key, const Path& base, std::vector<Layout>& out) {
  const std::size_t first = out.size();
  if (!n.IsMap()) fail(n, key, "expected a mapping with one of file, glob, builtin, generator, handbook");
  int kinds = 0;
  for (const char* k : {"file", "glob", "builtin", "generator", "handbook"}) kinds += n[k] ? 1 : 0;
  if (kinds != 1) fail(n, key, "give exactly one of file, glob, builtin, generator, handbook");
  if (n["file"]) {
    detail::check_keys(n, key, layout_keys({"file", "name", "seed"}));
    const std::string given = detail::scalar(n["file"], key + ".file");
    const Path file = resolve(base, given);
    check_track_file(n["file"], key + ".file", given, file);
    out.push_back(layout(explicit_name(n, key, file_label(file)), LayoutKind::file, file, "", base_seed(n, key), detail::line(n)));
  } else if (n["glob"]) {
    detail::check_keys(n, key, layout_keys({"glob", "seed"}));
    parse_glob(n, key, base, out);
  } else if (n["builtin"]) {
    detail::check_keys(n, key, layout_keys({"builtin", "name", "seed"}));
    const std::string name = detail::scalar(n["builtin"], key + ".builtin");
    const auto& names = io::builtin_track_names();
    if (std::find(names.begin(), names.end(), name) == names.end())
      fail(n["builtin"], key + ".builtin", "no built-in track '" + name + "' (built in: " + detail::joined(names) + ")");
    out.push_back(layout(explicit_name(n, key, sanitized(name)), LayoutKind::builtin, {}, name, base_seed(n, key), detail::line(n)));
  } else if (n["generator"]) {
    detail::check_keys(n, key, layout_keys({"generator", "seeds"}));
    parse_generator(n, key, out);
  } else {
    detail::check_keys(n, key, layout_keys({"handbook", "name", "seed"}));
    if (!detail::boolean(n["handbook"], key + ".handbook")) fail(n["handbook"], key + ".handbook", "only 'handbook: true' means something");
    out.push_back(layout(explicit_name(n, key, "handbook"), LayoutKind::handbook, {}, "", base_seed(n, key), detail::line(n)));
  }
  apply_overrides(n, key, out, first);
}

std::vector<Layout> parse_layouts(const YAML::Node& n, const Path& base) {
  if (!n || !n.IsSequence() || n.size() == 0) fail(n, "layouts", "expected a non-empty list of layouts");
  std::vector<Layout> out;
  for (std::size_t i = 0; i < n.size(); ++i) parse_layout(n[i], "layouts[" + std::to_string(i) + "]", base, out);
  std::map<std::string, int> seen;
  for (const auto& l : out)
    if (auto [it, fresh] = seen.emplace(l.name, l.line); !fresh)
      throw CampaignError(l.line, "layouts: the name '" + l.name + "' is used twice (lines " + std::to_string(it->second) +
                                      " and " + std::to_string(l.line) + "): give one a name:");
  return out;
}

std::vector<std::string> parse_missions(const YAML::Node& root) {
  if (root["mission"] && root["missions"]) fail(root["missions"], "missions", "give mission: or missions:, not both");
  if (root["missions"]) return mission_list(root["missions"], "missions");
  if (root["mission"]) return mission_list(root["mission"], "mission");
  return {"trackdrive"};
}

std::vector<Profile> parse_profiles(const YAML::Node& n, const Path& base) {
  std::vector<Profile> out;
  if (!n) return out;
  const std::vector<std::string> files = detail::scalar_list(n, "profiles");
  for (std::size_t i = 0; i < files.size(); ++i) {
    const YAML::Node at = n.IsSequence() ? n[i] : n;
    const std::string key = "profiles[" + std::to_string(i) + "]";
    const Path file = resolve(base, files[i]);
    try {
      const YAML::Node p = YAML::LoadFile(file.string());
      if (!p.IsMap() && !p.IsNull()) fail(at, key, "'" + files[i] + "' is not a YAML mapping of fsd-sim configuration keys");
    } catch (const YAML::BadFile&) {
      fail(at, key, "cannot read simulator profile '" + files[i] + "' (" + file.string() + ")");
    } catch (const YAML::ParserException& e) {
      fail(at, key, "'" + files[i] + "':" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    const std::string name = sanitized(file.stem().string());
    for (const auto& p : out)
      if (p.name == name) fail(at, key, "two profiles are named '" + name + "' (their file stems)");
    out.push_back({name, file});
  }
  return out;
}

std::vector<Setting> parse_sim(const YAML::Node& n, const Path& base) {
  std::vector<Setting> out;
  if (!n) return out;
  if (!n.IsMap()) fail(n, "sim", "expected a mapping of fsd-sim options (" + detail::joined(sim_setting_keys()) + ")");
  detail::check_keys(n, "sim", sim_setting_keys());
  for (const auto& key : sim_setting_keys()) {
    if (!n[key]) continue;
    std::string v = detail::scalar(n[key], "sim." + key);
    if (const std::string why = check_sim_setting(key, v); !why.empty()) fail(n[key], "sim." + key, why);
    if (key == "model") {
      const Path file = resolve(base, v);
      if (!std::filesystem::is_regular_file(file)) fail(n[key], "sim.model", "no such model file '" + v + "'");
      v = file.string();
    }
    out.push_back({key, v});
  }
  return out;
}

std::vector<Sweep> parse_sweeps(const YAML::Node& n, const std::vector<Setting>& sim) {
  std::vector<Sweep> out;
  if (!n) return out;
  if (!n.IsMap()) fail(n, "sweep", "expected a mapping of a key to its list of values");
  detail::check_keys(n, "sweep", {});  // duplicates only: any key is checked below
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const std::string where = "sweep." + key;
    const bool config = key.starts_with("config.");
    if (config && !detail::is_dotted_path(key.substr(7))) fail(it->first, where, "expected config.<key>[.<key>...]");
    if (!config && std::find(sim_setting_keys().begin(), sim_setting_keys().end(), key) == sim_setting_keys().end())
      fail(it->first, where, check_sim_setting(key, ""));
    for (const auto& s : sim)
      if (s.key == key) fail(it->first, where, "is set in sim: too; sweep it or set it, not both");
    if (!it->second.IsSequence() || it->second.size() == 0) fail(it->second, where, "expected a non-empty list of values");
    std::vector<std::string> values = detail::scalar_list(it->second, where);
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!config && key == "model") fail(it->second[i], where, "model files are not swept; give one in sim:");
      if (const std::string why = config ? "" : check_sim_setting(key, values[i]); !why.empty()) fail(it->second[i], where, why);
      if (std::find(values.begin(), values.begin() + static_cast<long>(i), values[i]) != values.begin() + static_cast<long>(i))
        fail(it->second[i], where, "the value '" + values[i] + "' is listed twice");
    }
    out.push_back({key, std::move(values), detail::line(it->first)});
  }
  return out;
}

Criteria parse_criteria(const YAML::Node& n) {
  Criteria c;
  if (!n) return c;
  if (!n.IsMap()) fail(n, "criteria", "expected a mapping of pass criteria");
  detail::check_keys(n, "criteria", {"finished", "max_doo", "max_off_course", "max_lap1_ratio", "max_lap_ratio",
                                     "max_mpc_restarts", "max_map_rmse_m"});
  if (n["finished"]) c.finished = detail::boolean(n["finished"], "criteria.finished");
  detail::optional_integer(n, "max_doo", "criteria", c.max_doo);
  detail::optional_integer(n, "max_off_course", "criteria", c.max_off_course);
  detail::optional_integer(n, "max_mpc_restarts", "criteria", c.max_mpc_restarts);
  detail::optional_number(n, "max_lap1_ratio", "criteria", c.max_lap1_ratio);
  detail::optional_number(n, "max_lap_ratio", "criteria", c.max_lap_ratio);
  detail::optional_number(n, "max_map_rmse_m", "criteria", c.max_map_rmse_m);
  if (std::string why; !c.valid(&why)) fail(n, "criteria", why);
  return c;
}

CampaignSpec parse_root(const YAML::Node& root, const Path& path) {
  if (!root.IsMap()) fail(root, "campaign", "expected a mapping with layouts: and the other campaign keys");
  detail::check_keys(root, "campaign", kTopKeys);
  const Path base = path.parent_path().empty() ? Path(".") : path.parent_path();
  CampaignSpec spec;
  spec.file = std::filesystem::absolute(path).lexically_normal();
  spec.name = root["name"] ? detail::scalar(root["name"], "name") : path.stem().string();
  if (root["description"]) spec.description = detail::scalar(root["description"], "description");
  spec.missions = parse_missions(root);
  spec.layouts = parse_layouts(root["layouts"], std::filesystem::absolute(base));
  if (auto seeds = seed_spec(root, "")) spec.seeds = *seeds;
  spec.profiles = parse_profiles(root["profiles"], std::filesystem::absolute(base));
  spec.sim = parse_sim(root["sim"], std::filesystem::absolute(base));
  spec.sweeps = parse_sweeps(root["sweep"], spec.sim);
  spec.criteria = parse_criteria(root["criteria"]);
  return spec;
}

}  // namespace

Expected<CampaignSpec> parse_campaign(std::string_view content, const std::filesystem::path& path) {
  const std::string where = path.string();
  try {
    const YAML::Node root = YAML::Load(std::string(content));
    return parse_root(root, path);
  } catch (const CampaignError& e) {
    return Status(StatusCode::invalid_argument, where + ":" + std::to_string(e.line) + ": " + e.what());
  } catch (const YAML::ParserException& e) {
    return Status(StatusCode::parse_error, where + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Expected<CampaignSpec> load_campaign(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::not_found, path.string() + ": cannot open the campaign file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_campaign(text.str(), path);
}

}  // namespace fsd::campaign
