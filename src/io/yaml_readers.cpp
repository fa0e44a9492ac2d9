// SPDX-License-Identifier: MIT
// Readers for the YAML formats: PacSim and AMZ fssim (on a YamlTree: libyaml events).
#include <algorithm>
#include <cctype>
#include <string>

#include "parse_error.hpp"
#include "readers.hpp"
#include "yaml_tree.hpp"

namespace fsd::io::detail {
namespace {

using Node = YamlNode;

/// The node's line, or `fallback` (its parent's) for a missing node.
std::size_t line_of(const Node& n, std::size_t fallback = 0) { return n ? n.line() : fallback; }

double number(const Node& n, std::string_view what, std::size_t fallback) {
  if (!n.is_scalar()) throw ParseError(line_of(n, fallback), std::string(what) + ": expected a number");
  return parse_finite(n.scalar(), n.line(), what);
}

/// [x, y] or [x, y, z] -> (x, y), within the limits' extent.
Eigen::Vector2d point(const Node& n, std::string_view what, const GeometryLimits& limits, std::size_t fallback) {
  if (!n.is_sequence() || n.size() < 2 || n.size() > 3)
    throw ParseError(line_of(n, fallback), std::string(what) + ": expected a list [x, y] or [x, y, z]");
  const Eigen::Vector2d p(number(n[0], what, n.line()), number(n[1], what, n.line()));
  check_coordinate(p.x(), n[0].line(), std::string(what) + " x", limits);
  check_coordinate(p.y(), n[1].line(), std::string(what) + " y", limits);
  return p;
}

/// YAML booleans in any case (true/false, yes/no, on/off, as YAML 1.1 has them).
std::optional<bool> boolean(const Node& n) {
  if (!n.is_scalar()) return std::nullopt;
  std::string s(n.scalar());
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  return std::nullopt;
}

Node sequence(const Node& parent, const char* key, bool required) {
  const Node n = parent[key];
  if (!n) {
    if (required) throw ParseError(line_of(parent), std::string("missing list '") + key + "'");
    return n;
  }
  if (!n.is_sequence()) throw ParseError(n.line(), std::string("'") + key + "' must be a list");
  return n;
}

void add_cone(ReadTrack& out, const Eigen::Vector2d& p, ConeColor color, std::size_t line,
              const GeometryLimits& limits) {
  Coned c;
  c.position = p;
  c.color = color;
  out.add(std::move(c), line, limits);
}

void pair_timekeeping(Track& track, const std::vector<Eigen::Vector2d>& pts, std::size_t line) {
  if (pts.size() % 2 != 0)
    throw ParseError(line, "timekeeping points must come in pairs (one line = 2 points), found " +
                               std::to_string(pts.size()));
  for (std::size_t i = 0; i < pts.size(); i += 2) track.timekeeping.push_back({pts[i], pts[i + 1]});
}

std::optional<ConeColor> pacsim_color(std::string_view c) {
  if (c == "blue") return ConeColor::blue;
  if (c == "yellow") return ConeColor::yellow;
  if (c == "small-orange") return ConeColor::orange_small;
  if (c == "big-orange") return ConeColor::orange_big;
  if (c == "unknown") return ConeColor::unknown;
  return std::nullopt;
}

/// One PacSim cone list. A `time_keeping` entry is a timing point whatever its
/// class says (recent layouts give them class `unknown`), except `invisible`
/// (a virtual boundary point, as the skidpad layout lists them there).
void read_pacsim_list(const Node& list, const std::string& key, ReadTrack& out,
                      std::vector<Eigen::Vector2d>& tk, const GeometryLimits& limits) {
  for (const Node& item : list.items()) {
    if (!item.is_map()) throw ParseError(item.line(), key + ": expected {position, class}");
    const Eigen::Vector2d p = point(item["position"], key + ".position", limits, item.line());
    const Node cls = item["class"];
    const bool has_class = cls.is_scalar();
    if (key == "time_keeping") {
      if (has_class && cls.scalar() == "invisible") out.track.virtual_boundary.push_back(p);
      else tk.push_back(p);
      continue;
    }
    if (!has_class) throw ParseError(item.line(), key + ": missing class");
    const std::string_view c = cls.scalar();
    if (const auto color = pacsim_color(c)) add_cone(out, p, *color, item.line(), limits);
    else if (c == "invisible") out.track.virtual_boundary.push_back(p);
    else if (c == "timekeeping") tk.push_back(p);
    else throw ParseError(cls.line(), "unknown cone class '" + std::string(c) + "'");
  }
}

}  // namespace

ReadTrack read_pacsim_yaml(std::string_view content, const GeometryLimits& limits) {
  const YamlTree tree(content);
  const Node t = tree.root()["track"];
  if (!t.is_map()) throw ParseError(line_of(t, 1), "missing 'track:' map");
  ReadTrack out;
  Track& track = out.track;
  out.has_closed_flag = true;  // PacSim: an open lane unless lanesFirstWithLastConnected says otherwise
  if (const Node c = t["lanesFirstWithLastConnected"]) {
    const auto closed = boolean(c);
    if (!closed) throw ParseError(c.line(), "lanesFirstWithLastConnected must be true or false");
    track.closed = *closed;
  }
  if (const Node s = t["start"]) {
    if (!s.is_map()) throw ParseError(s.line(), "start: expected {position, orientation}");
    const Eigen::Vector2d p = point(s["position"], "start.position", limits, s.line());
    const Node o = s["orientation"];
    if (!o.is_sequence() || o.size() != 3) throw ParseError(s.line(), "start.orientation: expected [roll, pitch, yaw]");
    track.start = {p.x(), p.y(), number(o[2], "start.orientation yaw", o.line())};
    out.has_start = true;
  }
  std::vector<Eigen::Vector2d> tk;
  for (const char* key : {"left", "right", "unknown", "time_keeping"}) {
    const std::string k(key);
    const Node list = sequence(t, key, k == "left" || k == "right");
    if (list) read_pacsim_list(list, k, out, tk, limits);
  }
  pair_timekeeping(track, tk, t.line());
  return out;
}

ReadTrack read_fssim_yaml(std::string_view content, const GeometryLimits& limits) {
  const YamlTree tree(content);
  const Node root = tree.root();
  if (!root.is_map()) throw ParseError(line_of(root, 1), "expected a map with cones_left/cones_right");
  ReadTrack out;
  Track& track = out.track;
  const std::pair<const char*, ConeColor> lists[] = {{"cones_left", ConeColor::blue},
                                                     {"cones_right", ConeColor::yellow},
                                                     {"cones_orange", ConeColor::orange_small},
                                                     {"cones_orange_big", ConeColor::orange_big}};
  for (const auto& [key, color] : lists) {
    const bool required = color == ConeColor::blue || color == ConeColor::yellow;
    const Node list = sequence(root, key, required);
    if (!list) continue;
    for (const Node& item : list.items()) add_cone(out, point(item, key, limits, list.line()), color, item.line(), limits);
  }
  if (const Node s = root["starting_pose_front_wing"]) {
    if (!s.is_sequence() || s.size() != 3)
      throw ParseError(s.line(), "starting_pose_front_wing: expected [x, y, yaw]");
    const Eigen::Vector2d p(number(s[0], "start x", s.line()), number(s[1], "start y", s.line()));
    check_coordinate(p.x(), s.line(), "start x", limits);
    check_coordinate(p.y(), s.line(), "start y", limits);
    track.start = {p.x(), p.y(), number(s[2], "start yaw", s.line())};
    out.has_start = true;
  }
  if (const Node tk = sequence(root, "tk_device", false)) {
    std::vector<Eigen::Vector2d> pts;
    for (const Node& item : tk.items()) pts.push_back(point(item, "tk_device", limits, tk.line()));
    pair_timekeeping(track, pts, tk.line());
  }
  return out;
}

}  // namespace fsd::io::detail
