// SPDX-License-Identifier: MIT
#pragma once
// Internal helpers for the track readers: a parse error carrying the line, strict
// number parsing, and CSV splitting. Readers throw ParseError internally; the
// public functions turn it into a Status naming the file.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/geometry_checks.hpp"

namespace fsd::io::detail {

struct ParseError : std::runtime_error {
  ParseError(std::size_t line_number, const std::string& what)
      : std::runtime_error(what), line(line_number) {}
  std::size_t line;  ///< 1-based; 0 when the format has no lines
};

/// A ParseError in a companion file (the EPFL centerline), not the main one.
struct CompanionParseError : ParseError {
  using ParseError::ParseError;
};

struct TextLine {
  std::size_t number;     ///< 1-based
  std::string_view text;  ///< without the line break (and without '\r')
};

/// Lines of `content`, keeping their numbers; blank lines are skipped.
std::vector<TextLine> nonblank_lines(std::string_view content);

std::string_view trim(std::string_view s);

/// Splits a CSV line at commas and trims each field (no quoting in these formats).
std::vector<std::string_view> split_csv(std::string_view line);

/// Parses the whole field as a finite number; throws ParseError naming `what`.
double parse_finite(std::string_view field, std::size_t line, std::string_view what);

/// Like parse_finite but also accepts "nan" (an explicitly unknown value).
double parse_number_or_nan(std::string_view field, std::size_t line, std::string_view what);

/// A coordinate: finite and within the limits' extent (fsd/core/geometry_checks.hpp).
double parse_coordinate(std::string_view field, std::size_t line, std::string_view what,
                        const GeometryLimits& limits);

/// Throws the extent/finite ParseError for an already parsed coordinate.
void check_coordinate(double v, std::size_t line, std::string_view what, const GeometryLimits& limits);

/// A variance or standard deviation: finite and >= 0.
double parse_nonnegative(std::string_view field, std::size_t line, std::string_view what);

/// Throws unless [[xx, xy], [xy, yy]] is a covariance (xx, yy >= 0, xy^2 <= xx yy).
void check_covariance(double xx, double xy, double yy, std::size_t line);

/// The content without a leading UTF-8 byte order mark.
std::string_view strip_bom(std::string_view content);

/// A line (already trimmed) that starts with '#'.
inline bool is_comment(std::string_view line) { return !line.empty() && line.front() == '#'; }

/// A comment line's text: the leading '#'s and spaces removed.
std::string_view uncomment(std::string_view line);

}  // namespace fsd::io::detail
