// Readers for the CSV formats: EUFS, EPFL track_database and fsd's canonical one.
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>

#include "parse_error.hpp"
#include "readers.hpp"

namespace fsd::io::detail {
namespace {

/// A CSV file with a header row; gives fields by column name.
class CsvTable {
 public:
  CsvTable(std::string_view content, std::initializer_list<std::string_view> required) {
    lines_ = nonblank_lines(content);
    if (lines_.empty()) throw ParseError(0, "empty file");
    const auto header = split_csv(lines_.front().text);
    for (std::size_t i = 0; i < header.size(); ++i) columns_[std::string(header[i])] = i;
    for (std::string_view name : required)
      if (!columns_.count(std::string(name)))
        throw ParseError(lines_.front().number, "missing column '" + std::string(name) + "'");
    width_ = header.size();
  }

  std::size_t rows() const { return lines_.size() - 1; }
  std::size_t line_number(std::size_t row) const { return lines_[row + 1].number; }

  std::vector<std::string_view> row(std::size_t r) const {
    auto fields = split_csv(lines_[r + 1].text);
    if (fields.size() != width_)
      throw ParseError(line_number(r), "expected " + std::to_string(width_) + " columns, found " +
                                           std::to_string(fields.size()));
    return fields;
  }
  std::string_view text(const std::vector<std::string_view>& fields, std::string_view col) const {
    return fields[columns_.at(std::string(col))];
  }
  double number(const std::vector<std::string_view>& fields, std::size_t r,
                std::string_view col) const {
    return parse_finite(text(fields, col), line_number(r), "column '" + std::string(col) + "'");
  }

 private:
  std::vector<TextLine> lines_;
  std::unordered_map<std::string, std::size_t> columns_;
  std::size_t width_ = 0;
};

Coned make_cone(double x, double y, ConeColor color) {
  Coned c;
  c.position = {x, y};
  c.color = color;
  return c;
}

}  // namespace

Track read_eufs_csv(std::string_view content) {
  CsvTable t(content, {"tag", "x", "y", "direction", "x_variance", "y_variance", "xy_covariance"});
  Track track;
  bool have_start = false;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto f = t.row(r);
    const std::string_view tag = t.text(f, "tag");
    const double x = t.number(f, r, "x"), y = t.number(f, r, "y");
    if (tag == "car_start") {
      if (have_start) throw ParseError(t.line_number(r), "second car_start row");
      track.start = {x, y, t.number(f, r, "direction")};
      have_start = true;
      continue;
    }
    if (tag == "midpoint") {  // centerline sample without widths
      if (!track.centerline) track.centerline.emplace();
      track.centerline->push_back({x, y, std::nan(""), std::nan("")});
      continue;
    }
    ConeColor color;
    if (tag == "blue") color = ConeColor::blue;
    else if (tag == "yellow") color = ConeColor::yellow;
    else if (tag == "orange") color = ConeColor::orange_small;
    else if (tag == "big_orange") color = ConeColor::orange_big;
    else throw ParseError(t.line_number(r), "unknown cone tag '" + std::string(tag) + "'");
    Coned c = make_cone(x, y, color);
    // Read before filling the matrix: a number that throws must not leave Eigen's comma
    // initializer half done (its destructor asserts on too few coefficients).
    const double vx = t.number(f, r, "x_variance"), vxy = t.number(f, r, "xy_covariance");
    const double vy = t.number(f, r, "y_variance");
    c.covariance << vx, vxy, vxy, vy;
    track.add(c);
  }
  track.closed = looks_closed(track);
  return track;
}

Track read_epfl_csv(std::string_view cones, std::optional<std::string_view> centerline) {
  CsvTable t(cones, {"cone_type", "X", "Y", "std_X", "std_Y"});
  Track track;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto f = t.row(r);
    const std::string_view type = t.text(f, "cone_type");
    ConeColor color;
    if (type == "blue") color = ConeColor::blue;
    else if (type == "yellow") color = ConeColor::yellow;
    else if (type == "small_orange" || type == "orange") color = ConeColor::orange_small;
    else if (type == "big_orange") color = ConeColor::orange_big;
    else if (type == "unknown") color = ConeColor::unknown;
    else throw ParseError(t.line_number(r), "unknown cone_type '" + std::string(type) + "'");
    Coned c = make_cone(t.number(f, r, "X"), t.number(f, r, "Y"), color);
    const double sx = t.number(f, r, "std_X"), sy = t.number(f, r, "std_Y");
    c.covariance.diagonal() << sx * sx, sy * sy;
    track.add(c);
  }
  if (centerline) {
    try {
      CsvTable c(*centerline, {"x", "y", "right_width", "left_width"});
      track.centerline.emplace();
      for (std::size_t r = 0; r < c.rows(); ++r) {
        const auto f = c.row(r);
        track.centerline->push_back({c.number(f, r, "x"), c.number(f, r, "y"),
                                     c.number(f, r, "left_width"), c.number(f, r, "right_width")});
      }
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
  }
  track.closed = looks_closed(track);
  return track;
}

Track read_fsd_csv(std::string_view content) {
  const auto lines = nonblank_lines(content);
  if (lines.empty()) throw ParseError(0, "empty file");
  if (lines.front().text != kFsdCsvMagic)
    throw ParseError(lines.front().number, "first line must be '" + std::string(kFsdCsvMagic) + "'");
  Track track;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t n = lines[i].number;
    const std::string_view text = lines[i].text;
    if (text.front() == '#') continue;
    if (text.starts_with("name,")) {
      track.name = std::string(text.substr(5));
      continue;
    }
    const auto f = split_csv(text);
    const std::string_view kind = f[0];
    auto expect = [&](std::initializer_list<std::size_t> counts) {
      for (std::size_t c : counts)
        if (f.size() == c) return;
      throw ParseError(n, "record '" + std::string(kind) + "' has " + std::to_string(f.size()) +
                              " fields, expected " + std::to_string(*counts.begin()));
    };
    auto num = [&](std::size_t k, const char* what) { return parse_finite(f[k], n, what); };
    if (kind == "closed") {
      expect({2});
      if (f[1] != "0" && f[1] != "1") throw ParseError(n, "closed must be 0 or 1");
      track.closed = f[1] == "1";
    } else if (kind == "start") {
      expect({4});
      track.start = {num(1, "start x"), num(2, "start y"), num(3, "start yaw")};
    } else if (kind == "cone") {
      expect({7, 12});
      const auto color = parse_cone_color(f[1]);
      if (!color) throw ParseError(n, "unknown cone class '" + std::string(f[1]) + "'");
      Coned c = make_cone(num(2, "cone x"), num(3, "cone y"), *color);
      const double cxx = num(4, "cov_xx"), cxy = num(5, "cov_xy"), cyy = num(6, "cov_yy");  // see read_eufs_csv
      c.covariance << cxx, cxy, cxy, cyy;
      if (f.size() == 12)
        for (std::size_t k = 0; k < kConeColorCount; ++k)
          c.belief.mass[k] = static_cast<float>(num(7 + k, "colour belief"));
      track.add(c);
    } else if (kind == "virtual") {
      expect({3});
      track.virtual_boundary.emplace_back(num(1, "virtual x"), num(2, "virtual y"));
    } else if (kind == "timekeeping") {
      expect({5});
      track.timekeeping.push_back({{num(1, "timekeeping ax"), num(2, "timekeeping ay")},
                                   {num(3, "timekeeping bx"), num(4, "timekeeping by")}});
    } else if (kind == "centerline") {
      expect({5});
      if (!track.centerline) track.centerline.emplace();
      track.centerline->push_back({num(1, "centerline x"), num(2, "centerline y"),
                                   parse_number_or_nan(f[3], n, "width_left"),
                                   parse_number_or_nan(f[4], n, "width_right")});
    } else {
      throw ParseError(n, "unknown record '" + std::string(kind) + "'");
    }
  }
  return track;
}

}  // namespace fsd::io::detail
