// SPDX-License-Identifier: MIT
// Readers for the CSV formats: EUFS, EPFL track_database and fsd's canonical one.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "parse_error.hpp"
#include "readers.hpp"

namespace fsd::io::detail {

std::vector<std::string_view> csv_header(std::string_view line) {
  return split_csv(is_comment(line) ? uncomment(line) : line);
}

namespace {

std::size_t count_present(const std::vector<std::string_view>& header,
                          std::initializer_list<std::string_view> required) {
  std::size_t n = 0;
  for (std::string_view name : required) n += std::find(header.begin(), header.end(), name) != header.end();
  return n;
}

/// A CSV file with a header row; gives fields by column name. The header is the
/// first line that names every required column among the leading comment lines
/// and the first other line (EPFL track-database files comment it out:
/// "# x,y,right_width,left_width"); columns may come in any order; comment lines
/// elsewhere are skipped.
class CsvTable {
 public:
  CsvTable(std::string_view content, std::initializer_list<std::string_view> required) {
    const auto lines = nonblank_lines(content);
    if (lines.empty()) throw ParseError(0, "empty file");
    std::size_t header = lines.size(), best = 0, best_count = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::size_t present = count_present(csv_header(lines[k].text), required);
      if (present == required.size()) {
        header = k;
        break;
      }
      if (present > best_count || (!is_comment(lines[k].text) && present == best_count)) {
        best = k;
        best_count = present;
      }
      if (!is_comment(lines[k].text)) break;
    }
    if (header == lines.size()) {  // no header: name the first missing column of the likeliest line
      const auto names = csv_header(lines[best].text);
      for (std::string_view name : required)
        if (std::find(names.begin(), names.end(), name) == names.end())
          throw ParseError(lines[best].number, "missing column '" + std::string(name) + "'");
    }
    const auto names = csv_header(lines[header].text);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
          names.begin() + static_cast<std::ptrdiff_t>(i))
        throw ParseError(lines[header].number, "column '" + std::string(names[i]) + "' appears twice");
      columns_.push_back(std::string(names[i]));
      labels_.push_back("column '" + std::string(names[i]) + "'");
    }
    width_ = names.size();
    for (std::size_t k = header + 1; k < lines.size(); ++k)
      if (!is_comment(lines[k].text)) rows_.push_back(lines[k]);
  }

  std::size_t rows() const { return rows_.size(); }
  std::size_t line_number(std::size_t row) const { return rows_[row].number; }

  std::vector<std::string_view> row(std::size_t r) const {
    auto fields = split_csv(rows_[r].text);
    if (fields.size() != width_)
      throw ParseError(line_number(r), "expected " + std::to_string(width_) + " columns, found " +
                                           std::to_string(fields.size()));
    return fields;
  }
  std::string_view text(const std::vector<std::string_view>& fields, std::string_view col) const {
    return fields[index(col)];
  }
  double number(const std::vector<std::string_view>& fields, std::size_t r, std::string_view col) const {
    const std::size_t i = index(col);
    return parse_finite(fields[i], line_number(r), labels_[i]);
  }
  double coordinate(const std::vector<std::string_view>& fields, std::size_t r, std::string_view col,
                    const GeometryLimits& limits) const {
    const std::size_t i = index(col);
    return parse_coordinate(fields[i], line_number(r), labels_[i], limits);
  }
  double nonnegative(const std::vector<std::string_view>& fields, std::size_t r, std::string_view col) const {
    const std::size_t i = index(col);
    return parse_nonnegative(fields[i], line_number(r), labels_[i]);
  }

 private:
  /// Position of a column the constructor checked is present (a handful: linear search).
  std::size_t index(std::string_view col) const {
    return static_cast<std::size_t>(std::find(columns_.begin(), columns_.end(), col) - columns_.begin());
  }

  std::vector<TextLine> rows_;
  std::vector<std::string> columns_, labels_;  ///< names and "column '<name>'" for messages
  std::size_t width_ = 0;
};

Coned make_cone(double x, double y, ConeColor color) {
  Coned c;
  c.position = {x, y};
  c.color = color;
  return c;
}

std::optional<ConeColor> eufs_color(std::string_view tag) {
  if (tag == "blue") return ConeColor::blue;
  if (tag == "yellow") return ConeColor::yellow;
  if (tag == "orange") return ConeColor::orange_small;
  if (tag == "big_orange") return ConeColor::orange_big;
  return std::nullopt;
}

std::optional<ConeColor> epfl_color(std::string_view type) {
  if (type == "blue") return ConeColor::blue;
  if (type == "yellow") return ConeColor::yellow;
  if (type == "small_orange" || type == "orange") return ConeColor::orange_small;
  if (type == "big_orange") return ConeColor::orange_big;
  if (type == "unknown") return ConeColor::unknown;
  return std::nullopt;
}

std::vector<CenterlinePoint> read_epfl_centerline(std::string_view content, const GeometryLimits& limits) {
  CsvTable c(content, {"x", "y", "right_width", "left_width"});
  std::vector<CenterlinePoint> out;
  for (std::size_t r = 0; r < c.rows(); ++r) {
    const auto f = c.row(r);
    out.push_back({c.coordinate(f, r, "x", limits), c.coordinate(f, r, "y", limits),
                   c.number(f, r, "left_width"), c.number(f, r, "right_width")});
  }
  return out;
}

}  // namespace

ReadTrack read_eufs_csv(std::string_view content, const GeometryLimits& limits) {
  CsvTable t(content, {"tag", "x", "y", "direction", "x_variance", "y_variance", "xy_covariance"});
  ReadTrack out;
  Track& track = out.track;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto f = t.row(r);
    const std::size_t line = t.line_number(r);
    const std::string_view tag = t.text(f, "tag");
    const double x = t.coordinate(f, r, "x", limits), y = t.coordinate(f, r, "y", limits);
    if (tag == "car_start") {
      if (out.has_start) throw ParseError(line, "second car_start row");
      track.start = {x, y, t.number(f, r, "direction")};
      out.has_start = true;
      continue;
    }
    if (tag == "midpoint") {  // centerline sample without widths
      if (!track.centerline) track.centerline.emplace();
      track.centerline->push_back({x, y, std::nan(""), std::nan("")});
      continue;
    }
    const auto color = eufs_color(tag);
    if (!color) throw ParseError(line, "unknown cone tag '" + std::string(tag) + "'");
    Coned c = make_cone(x, y, *color);
    const double xx = t.nonnegative(f, r, "x_variance"), yy = t.nonnegative(f, r, "y_variance");
    const double xy = t.number(f, r, "xy_covariance");
    check_covariance(xx, xy, yy, line);
    c.covariance << xx, xy, xy, yy;
    out.add(std::move(c), line, limits);
  }
  return out;
}

ReadTrack read_epfl_csv(std::string_view cones, std::optional<std::string_view> centerline,
                        const GeometryLimits& limits) {
  CsvTable t(cones, {"cone_type", "X", "Y", "std_X", "std_Y"});
  ReadTrack out;
  Track& track = out.track;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto f = t.row(r);
    const std::size_t line = t.line_number(r);
    const std::string_view type = t.text(f, "cone_type");
    const auto color = epfl_color(type);
    if (!color) throw ParseError(line, "unknown cone_type '" + std::string(type) + "'");
    Coned c = make_cone(t.coordinate(f, r, "X", limits), t.coordinate(f, r, "Y", limits), *color);
    const double sx = t.nonnegative(f, r, "std_X"), sy = t.nonnegative(f, r, "std_Y");
    if (!std::isfinite(sx * sx) || !std::isfinite(sy * sy))
      throw ParseError(line, "std_X/std_Y: the variance (std squared) is not a finite number");
    c.covariance.diagonal() << sx * sx, sy * sy;
    out.add(std::move(c), line, limits);
  }
  if (centerline) {
    try {
      track.centerline = read_epfl_centerline(*centerline, limits);
    } catch (const ParseError& e) {
      throw CompanionParseError(e.line, e.what());
    }
  }
  // The format has no start pose; the centerline starts at the start line, so
  // start there, facing along it.
  if (track.centerline && track.centerline->size() >= 2) {
    const auto& a = (*track.centerline)[0];
    const auto& b = (*track.centerline)[1];
    track.start = {a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)};
    out.has_start = true;
  }
  return out;
}

namespace {

/// One record of fsd_csv: its fields and line, with checked accessors.
struct FsdRecord {
  const std::vector<std::string_view>& f;
  std::size_t line;
  const GeometryLimits& limits;

  void expect(std::initializer_list<std::size_t> counts) const {
    for (std::size_t c : counts)
      if (f.size() == c) return;
    throw ParseError(line, "record '" + std::string(f[0]) + "' has " + std::to_string(f.size()) +
                               " fields, expected " + std::to_string(*counts.begin()));
  }
  double num(std::size_t k, const char* what) const { return parse_finite(f[k], line, what); }
  double coord(std::size_t k, const char* what) const { return parse_coordinate(f[k], line, what, limits); }
  Eigen::Vector2d point(std::size_t k, const char* wx, const char* wy) const { return {coord(k, wx), coord(k + 1, wy)}; }
};

Coned fsd_cone(const FsdRecord& r) {
  r.expect({7, 12});
  const auto color = parse_cone_color(r.f[1]);
  if (!color) throw ParseError(r.line, "unknown cone class '" + std::string(r.f[1]) + "'");
  Coned c = make_cone(r.coord(2, "cone x"), r.coord(3, "cone y"), *color);
  const double xx = parse_nonnegative(r.f[4], r.line, "cov_xx"), xy = r.num(5, "cov_xy");
  const double yy = parse_nonnegative(r.f[6], r.line, "cov_yy");
  check_covariance(xx, xy, yy, r.line);
  c.covariance << xx, xy, xy, yy;
  if (r.f.size() == 12)
    for (std::size_t k = 0; k < kConeColorCount; ++k) {
      const double m = parse_nonnegative(r.f[7 + k], r.line, "colour belief");
      if (!std::isfinite(static_cast<float>(m))) throw ParseError(r.line, "colour belief: out of float range");
      c.belief.mass[k] = static_cast<float>(m);
    }
  return c;
}

}  // namespace

ReadTrack read_fsd_csv(std::string_view content, const GeometryLimits& limits) {
  const auto lines = nonblank_lines(content);
  if (lines.empty()) throw ParseError(0, "empty file");
  std::size_t first = 0;  // comment lines may come before the magic line
  while (first + 1 < lines.size() && is_comment(lines[first].text)) ++first;
  if (lines[first].text != kFsdCsvMagic)
    throw ParseError(lines[first].number, "first line must be '" + std::string(kFsdCsvMagic) + "'");
  ReadTrack out;
  Track& track = out.track;
  for (std::size_t i = first + 1; i < lines.size(); ++i) {
    const std::size_t n = lines[i].number;
    const std::string_view text = lines[i].text;
    if (is_comment(text)) continue;
    if (text.starts_with("name,")) {
      // A name is one line of text: a control character in it is a broken file; spaces
      // around it are layout and dropped (the writer refuses both, so a name reads back).
      const std::string_view name = trim(text.substr(5));
      for (unsigned char c : name)
        if (c < 0x20 || c == 0x7f) throw ParseError(n, "name: contains a control character");
      track.name = std::string(name);
      out.has_name = true;
      continue;
    }
    const auto f = split_csv(text);
    const FsdRecord r{f, n, limits};
    const std::string_view kind = f[0];
    if (kind == "closed") {
      r.expect({2});
      if (f[1] != "0" && f[1] != "1") throw ParseError(n, "closed must be 0 or 1");
      track.closed = f[1] == "1";
      out.has_closed_flag = true;
    } else if (kind == "start") {
      r.expect({4});
      const Eigen::Vector2d p = r.point(1, "start x", "start y");
      track.start = {p.x(), p.y(), r.num(3, "start yaw")};
      out.has_start = true;
    } else if (kind == "cone") {
      out.add(fsd_cone(r), n, limits);
    } else if (kind == "virtual") {
      r.expect({3});
      track.virtual_boundary.push_back(r.point(1, "virtual x", "virtual y"));
    } else if (kind == "timekeeping") {
      r.expect({5});
      track.timekeeping.push_back(
          {r.point(1, "timekeeping ax", "timekeeping ay"), r.point(3, "timekeeping bx", "timekeeping by")});
    } else if (kind == "centerline") {
      r.expect({5});
      if (!track.centerline) track.centerline.emplace();
      const Eigen::Vector2d p = r.point(1, "centerline x", "centerline y");
      track.centerline->push_back(
          {p.x(), p.y(), parse_number_or_nan(f[3], n, "width_left"), parse_number_or_nan(f[4], n, "width_right")});
    } else {
      throw ParseError(n, "unknown record '" + std::string(kind) + "'");
    }
  }
  return out;
}

}  // namespace fsd::io::detail
