// SPDX-License-Identifier: MIT
#pragma once
// Where in a text file (DBC, candump log) a parser gave up, and why.
#include <cstddef>
#include <string>
#include <string_view>

namespace fsd::can {

struct TextError {
  std::size_t line = 0;    ///< 1-based
  std::size_t column = 0;  ///< 1-based, in bytes
  std::string message;

  /// "file:line:column: message" (the form compilers and editors understand).
  std::string to_string(std::string_view file) const {
    return std::string(file) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
           message;
  }
};

}  // namespace fsd::can
