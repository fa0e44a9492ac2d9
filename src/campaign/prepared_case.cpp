// SPDX-License-Identifier: MIT
#include "fsd/campaign/prepared_case.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <sstream>

#include "fsd/campaign/case_hash.hpp"

namespace fsd::campaign {
namespace {

using Path = std::filesystem::path;

/// File contents and hashes, each file read once for all the cases that use it.
class FileCache {
 public:
  Expected<std::string> text(const Path& p) {
    if (auto it = text_.find(p); it != text_.end()) return it->second;
    std::ifstream in(p, std::ios::binary);
    if (!in) return Status(StatusCode::not_found, p.string() + ": cannot open");
    std::ostringstream s;
    s << in.rdbuf();
    return text_[p] = s.str();
  }
  Expected<std::string> hash(const Path& p) {
    if (auto it = hash_.find(p); it != hash_.end()) return it->second;
    auto h = file_hash(p);
    if (h) hash_[p] = *h;
    return h;
  }

 private:
  std::map<Path, std::string> text_, hash_;
};

/// The track's identity: its file name and content (and an EPFL cones file's centerline).
Expected<std::string> track_identity(const Layout& l, FileCache& files) {
  switch (l.kind) {
    case LayoutKind::file: {
      auto h = files.hash(l.file);
      if (!h) return h.error();
      std::string id = "file:" + l.file.filename().string() + ":" + *h;
      const std::string name = l.file.filename().string();
      if (name.ends_with("_cones.csv")) {
        const Path centre = l.file.parent_path() / (name.substr(0, name.size() - 10) + "_center_line.csv");
        if (std::filesystem::exists(centre)) {
          auto ch = files.hash(centre);
          if (!ch) return ch.error();
          id += ":centerline:" + *ch;
        }
      }
      return id;
    }
    case LayoutKind::builtin: return "builtin:" + l.source;
    case LayoutKind::generator: return "generator:" + l.source + ":" + std::to_string(l.seed);
    case LayoutKind::handbook: return std::string("handbook");
  }
  return Status(StatusCode::internal, "unknown layout kind");
}

/// Sets `value` at the dotted `key` below `root` (a mapping), creating mappings on the way.
Status set_dotted(YAML::Node root, const std::string& key, const std::string& value) {
  YAML::Node cur = root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      if (cur[part].IsMap() || cur[part].IsSequence())
        return Status(StatusCode::invalid_argument, "config." + key + ": the profile holds a group there, not a value");
      cur[part] = value;
      return {};
    }
    if (!cur[part].IsDefined() || cur[part].IsNull()) cur[part] = YAML::Node(YAML::NodeType::Map);
    if (!cur[part].IsMap())
      return Status(StatusCode::invalid_argument, "config." + key + ": '" + part + "' is a value in the profile, not a group");
    cur.reset(cur[part]);
    start = dot + 1;
  }
}

/// fsd-sim's track argument of a generated layout. `--track random` draws the track from
/// the sensor seed; at another sensor seed the same layout is the classic family's
/// (generate_track with the generator's defaults), which fsd-sim names classic-N.
std::string generator_track_argument(const Case& c) {
  if (c.layout.source == "random" && c.layout.seed == c.seed) return "random";
  const std::string family = c.layout.source == "random" ? "classic" : c.layout.source;
  return "generated:" + family + ":" + std::to_string(c.layout.seed);
}

}  // namespace

Expected<std::string> profile_with(const std::string& profile, const std::vector<Setting>& values) {
  YAML::Node root;
  try {
    root = profile.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(profile);
  } catch (const YAML::ParserException& e) {
    return Status(StatusCode::parse_error, "profile:" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) return Status(StatusCode::invalid_argument, "the profile is not a YAML mapping");
  for (const auto& v : values)
    if (Status st = set_dotted(root, v.key, v.value); !st.ok()) return st;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

Expected<std::vector<PreparedCase>> prepare_cases(const std::vector<Case>& cases, const std::string& simulator_hash) {
  FileCache files;
  std::vector<PreparedCase> out;
  out.reserve(cases.size());
  for (const auto& c : cases) {
    PreparedCase pc{c, std::nullopt, ""};
    auto track = track_identity(c.layout, files);
    if (!track) return track.error();
    std::string profile_id = "-";
    if (c.profile || !c.config.empty()) {
      std::string text;
      if (c.profile) {
        auto t = files.text(c.profile->file);
        if (!t) return t.error();
        text = *t;
      }
      if (!c.config.empty()) {
        auto derived = profile_with(text, c.config);
        if (!derived) return Status(derived.error().code(), "case " + c.id + ": " + derived.error().message());
        pc.derived_profile = *derived;
        text = *derived;
      }
      profile_id = Fnv1a64().add(text).hex();
    }
    Fnv1a64 h;
    h.field("fsd-campaign case 1").field(c.mission).field(*track).field(std::to_string(c.seed));
    for (const auto& s : c.sim) {
      h.field(s.key).field(s.value);
      if (s.key == "model") {
        auto mh = files.hash(s.value);
        if (!mh) return mh.error();
        h.field(*mh);
      }
    }
    h.field(profile_id).field(simulator_hash);
    pc.hash = h.hex();
    out.push_back(std::move(pc));
  }
  return out;
}

std::vector<std::string> fsd_sim_args(const PreparedCase& pc, const std::filesystem::path& out_dir) {
  const Case& c = pc.c;
  std::vector<std::string> a{"--mission", c.mission, "--track"};
  switch (c.layout.kind) {
    case LayoutKind::file: a.push_back(c.layout.file.string()); break;
    case LayoutKind::builtin: a.push_back("builtin:" + c.layout.source); break;
    case LayoutKind::generator: a.push_back(generator_track_argument(c)); break;
    case LayoutKind::handbook: a.push_back("handbook"); break;
  }
  a.insert(a.end(), {"--seed", std::to_string(c.seed)});
  for (const auto& s : c.sim) {
    std::string flag = "--" + s.key;
    for (char& ch : flag)
      if (ch == '_') ch = '-';
    a.insert(a.end(), {flag, s.value});
  }
  if (pc.derived_profile) a.insert(a.end(), {"--config", (out_dir / "profile.yaml").string()});
  else if (c.profile) a.insert(a.end(), {"--config", c.profile->file.string()});
  a.insert(a.end(), {"--out", out_dir.string(), "--quiet"});
  return a;
}

}  // namespace fsd::campaign
