// SPDX-License-Identifier: MIT
// Content-based format detection, as lenient as the readers.
#include <algorithm>
#include <string>

#include "fsd/io/track_format.hpp"
#include "parse_error.hpp"
#include "readers.hpp"
#include "yaml_tree.hpp"

namespace fsd::io {
namespace {

bool has_all(const std::vector<std::string_view>& names, std::initializer_list<std::string_view> wanted) {
  for (std::string_view w : wanted)
    if (std::find(names.begin(), names.end(), w) == names.end()) return false;
  return true;
}

/// A YAML mapping key `key` on this (trimmed) line: `key:`, `"key":`, `'key' :`.
bool yaml_key(std::string_view line, std::string_view key) {
  char quote = 0;
  if (!line.empty() && (line.front() == '"' || line.front() == '\'')) {
    quote = line.front();
    line.remove_prefix(1);
  }
  if (!line.starts_with(key)) return false;
  line.remove_prefix(key.size());
  if (quote) {
    if (line.empty() || line.front() != quote) return false;
    line.remove_prefix(1);
  }
  line = detail::trim(line);
  return !line.empty() && line.front() == ':';
}

/// The YAML formats by their top-level keys, for files the line scan missed
/// (flow style: `{track: {...}}`).
std::optional<TrackFormat> yaml_by_keys(std::string_view content) {
  try {
    const detail::YamlTree tree(content);
    const detail::YamlNode root = tree.root();
    if (!root.is_map()) return std::nullopt;
    if (root["track"]) return TrackFormat::pacsim_yaml;
    if (root["cones_left"] || root["cones_right"]) return TrackFormat::fssim_yaml;
  } catch (const detail::ParseError&) {
  }
  return std::nullopt;
}

/// The line for a message: at most 60 characters, non-printable bytes as \xNN.
std::string printable(std::string_view s) {
  std::string out;
  for (unsigned char c : s.substr(0, 60)) {
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > 60) out += "...";
  return out;
}

}  // namespace

std::optional<TrackFormat> detect_track_format(std::string_view content) {
  content = detail::strip_bom(content);
  const auto lines = detail::nonblank_lines(content);
  if (lines.empty()) return std::nullopt;
  // CSV: the header among the leading comment lines and the first other line.
  for (const auto& line : lines) {
    if (!detail::is_comment(line.text) && line.text.starts_with("fsd_track,")) return TrackFormat::fsd_csv;
    const auto names = detail::csv_header(line.text);
    if (has_all(names, {"tag", "x", "y"})) return TrackFormat::eufs_csv;
    if (has_all(names, {"cone_type", "X", "Y"})) return TrackFormat::epfl_csv;
    if (!detail::is_comment(line.text)) break;
  }
  for (const auto& line : lines) {
    if (yaml_key(line.text, "track")) return TrackFormat::pacsim_yaml;
    if (yaml_key(line.text, "cones_left") || yaml_key(line.text, "cones_right")) return TrackFormat::fssim_yaml;
  }
  const char first = lines.front().text.front();
  if (first == '{' || first == '%' || first == '-') return yaml_by_keys(content);
  return std::nullopt;
}

std::string describe_unknown_format(std::string_view content) {
  content = detail::strip_bom(content);
  const auto lines = detail::nonblank_lines(content);
  std::string why =
      "not a track file: looked for a first line 'fsd_track,1' (fsd_csv), a CSV header naming the columns "
      "tag, x, y (EUFS) or cone_type, X, Y (EPFL), or a YAML key 'track:' (PacSim) or 'cones_left:' / "
      "'cones_right:' (fssim)";
  if (lines.empty()) return why + "; found only blank lines";
  std::size_t k = 0;
  while (k + 1 < lines.size() && detail::is_comment(lines[k].text)) ++k;
  const auto names = detail::csv_header(lines[k].text);
  if (has_all(names, {"x", "y", "right_width", "left_width"}))
    return "this is an EPFL centerline file; read the matching _cones.csv instead";
  return why + "; found '" + printable(lines[k].text) + "'";
}

}  // namespace fsd::io
