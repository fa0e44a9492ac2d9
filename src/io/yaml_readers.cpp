// Readers for the YAML formats: PacSim and AMZ fssim.
#include <yaml-cpp/yaml.h>

#include <string>

#include "parse_error.hpp"
#include "readers.hpp"

namespace fsd::io::detail {
namespace {

std::size_t line_of(const YAML::Node& n) { return static_cast<std::size_t>(n.Mark().line + 1); }

double number(const YAML::Node& n, std::string_view what) {
  if (!n.IsScalar()) throw ParseError(line_of(n), std::string(what) + ": expected a number");
  return parse_finite(n.Scalar(), line_of(n), what);
}

/// [x, y] or [x, y, z] -> (x, y).
Eigen::Vector2d point(const YAML::Node& n, std::string_view what) {
  if (!n.IsSequence() || n.size() < 2 || n.size() > 3)
    throw ParseError(line_of(n), std::string(what) + ": expected a list [x, y] or [x, y, z]");
  return {number(n[0], what), number(n[1], what)};
}

const YAML::Node sequence(const YAML::Node& parent, const char* key, bool required) {
  const YAML::Node n = parent[key];
  if (!n) {
    if (required) throw ParseError(line_of(parent), std::string("missing list '") + key + "'");
    return n;
  }
  if (!n.IsSequence()) throw ParseError(line_of(n), std::string("'") + key + "' must be a list");
  return n;
}

void add_cone(Track& track, const Eigen::Vector2d& p, ConeColor color) {
  Coned c;
  c.position = p;
  c.color = color;
  track.add(c);
}

void pair_timekeeping(Track& track, const std::vector<Eigen::Vector2d>& pts, std::size_t line) {
  if (pts.size() % 2 != 0)
    throw ParseError(line, "timekeeping points must come in pairs (one line = 2 points), found " +
                               std::to_string(pts.size()));
  for (std::size_t i = 0; i < pts.size(); i += 2) track.timekeeping.push_back({pts[i], pts[i + 1]});
}

YAML::Node load(std::string_view content) {
  try {
    return YAML::Load(std::string(content));
  } catch (const YAML::Exception& e) {
    throw ParseError(static_cast<std::size_t>(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
}

}  // namespace

Track read_pacsim_yaml(std::string_view content) {
  const YAML::Node root = load(content);
  try {
    const YAML::Node t = root["track"];
    if (!t || !t.IsMap()) throw ParseError(1, "missing 'track:' map");
    Track track;
    if (const YAML::Node c = t["lanesFirstWithLastConnected"]) {
      if (!c.IsScalar() || (c.Scalar() != "true" && c.Scalar() != "false"))
        throw ParseError(line_of(c), "lanesFirstWithLastConnected must be true or false");
      track.closed = c.Scalar() == "true";
    }
    if (const YAML::Node s = t["start"]) {
      const Eigen::Vector2d p = point(s["position"], "start.position");
      const YAML::Node o = s["orientation"];
      if (!o.IsSequence() || o.size() != 3)
        throw ParseError(line_of(s), "start.orientation: expected [roll, pitch, yaw]");
      track.start = {p.x(), p.y(), number(o[2], "start.orientation yaw")};
    }
    std::vector<Eigen::Vector2d> tk;
    for (const char* key : {"left", "right", "unknown", "time_keeping"}) {
      const YAML::Node list = sequence(t, key, std::string_view(key) == "left" ||
                                                   std::string_view(key) == "right");
      if (!list) continue;
      for (const YAML::Node& item : list) {
        if (!item.IsMap()) throw ParseError(line_of(item), std::string(key) + ": expected {position, class}");
        const Eigen::Vector2d p = point(item["position"], std::string(key) + ".position");
        const YAML::Node cls = item["class"];
        if (!cls || !cls.IsScalar()) throw ParseError(line_of(item), std::string(key) + ": missing class");
        const std::string& c = cls.Scalar();
        if (c == "blue") add_cone(track, p, ConeColor::blue);
        else if (c == "yellow") add_cone(track, p, ConeColor::yellow);
        else if (c == "small-orange") add_cone(track, p, ConeColor::orange_small);
        else if (c == "big-orange") add_cone(track, p, ConeColor::orange_big);
        else if (c == "unknown") add_cone(track, p, ConeColor::unknown);
        else if (c == "invisible") track.virtual_boundary.push_back(p);
        else if (c == "timekeeping") tk.push_back(p);
        else throw ParseError(line_of(cls), "unknown cone class '" + c + "'");
      }
    }
    pair_timekeeping(track, tk, line_of(t));
    return track;
  } catch (const YAML::Exception& e) {
    throw ParseError(static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
}

Track read_fssim_yaml(std::string_view content) {
  const YAML::Node root = load(content);
  try {
    if (!root.IsMap()) throw ParseError(1, "expected a map with cones_left/cones_right");
    Track track;
    const std::pair<const char*, ConeColor> lists[] = {{"cones_left", ConeColor::blue},
                                                       {"cones_right", ConeColor::yellow},
                                                       {"cones_orange", ConeColor::orange_small},
                                                       {"cones_orange_big", ConeColor::orange_big}};
    for (const auto& [key, color] : lists) {
      const bool required = color == ConeColor::blue || color == ConeColor::yellow;
      const YAML::Node list = sequence(root, key, required);
      if (!list) continue;
      for (const YAML::Node& item : list) add_cone(track, point(item, key), color);
    }
    if (const YAML::Node s = root["starting_pose_front_wing"]) {
      if (!s.IsSequence() || s.size() != 3)
        throw ParseError(line_of(s), "starting_pose_front_wing: expected [x, y, yaw]");
      track.start = {number(s[0], "start x"), number(s[1], "start y"), number(s[2], "start yaw")};
    }
    if (const YAML::Node tk = sequence(root, "tk_device", false)) {
      std::vector<Eigen::Vector2d> pts;
      for (const YAML::Node& item : tk) pts.push_back(point(item, "tk_device"));
      pair_timekeeping(track, pts, line_of(tk));
    }
    track.closed = looks_closed(track);
    return track;
  } catch (const YAML::Exception& e) {
    throw ParseError(static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
}

}  // namespace fsd::io::detail
