#pragma once
// Internal helpers for the track readers: a parse error carrying the line, strict
// number parsing, and CSV splitting. Readers throw ParseError internally; the
// public functions turn it into a Status naming the file.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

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

}  // namespace fsd::io::detail
