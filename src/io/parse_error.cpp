// SPDX-License-Identifier: MIT
#include "parse_error.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace fsd::io::detail {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<TextLine> nonblank_lines(std::string_view content) {
  std::vector<TextLine> lines;
  std::size_t number = 0;
  std::size_t pos = 0;
  while (pos <= content.size()) {
    const auto end = content.find('\n', pos);
    const std::string_view raw =
        content.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    ++number;
    if (!trim(raw).empty()) lines.push_back({number, trim(raw)});
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return lines;
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  while (true) {
    const auto comma = line.find(',', pos);
    fields.push_back(trim(line.substr(pos, comma == std::string_view::npos ? std::string_view::npos
                                                                            : comma - pos)));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return fields;
}

namespace {
bool parse_double(std::string_view field, double& out) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, out);
  return ec == std::errc() && ptr == end && !field.empty();
}
}  // namespace

double parse_finite(std::string_view field, std::size_t line, std::string_view what) {
  double v = 0.0;
  if (!parse_double(field, v))
    throw ParseError(line, std::string(what) + ": '" + std::string(field) + "' is not a number");
  if (!std::isfinite(v))
    throw ParseError(line, std::string(what) + ": '" + std::string(field) + "' is not finite");
  return v;
}

double parse_number_or_nan(std::string_view field, std::size_t line, std::string_view what) {
  if (field == "nan") return std::numeric_limits<double>::quiet_NaN();
  return parse_finite(field, line, what);
}

void check_coordinate(double v, std::size_t line, std::string_view what, const GeometryLimits& limits) {
  if (auto m = coordinate_violation(v, what, limits); !m.empty()) throw ParseError(line, m);
}

double parse_coordinate(std::string_view field, std::size_t line, std::string_view what,
                        const GeometryLimits& limits) {
  const double v = parse_finite(field, line, what);
  check_coordinate(v, line, what, limits);
  return v;
}

double parse_nonnegative(std::string_view field, std::size_t line, std::string_view what) {
  const double v = parse_finite(field, line, what);
  if (v < 0.0)
    throw ParseError(line, std::string(what) + ": '" + std::string(field) + "' is negative (must be >= 0)");
  return v;
}

void check_covariance(double xx, double xy, double yy, std::size_t line) {
  if (xx < 0.0 || yy < 0.0)
    throw ParseError(line, "covariance: a variance is negative (must be >= 0)");
  // Rounding of the printed values may put xy^2 a hair above xx yy.
  if (xy * xy > xx * yy * (1.0 + 1e-9) + 1e-300)
    throw ParseError(line, "covariance: xy^2 exceeds xx * yy (not a covariance matrix)");
}

std::string_view strip_bom(std::string_view content) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (content.starts_with(kBom)) content.remove_prefix(kBom.size());
  return content;
}

std::string_view uncomment(std::string_view line) {
  const auto first = line.find_first_not_of("# \t");
  return first == std::string_view::npos ? std::string_view{} : trim(line.substr(first));
}

}  // namespace fsd::io::detail
