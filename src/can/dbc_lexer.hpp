// SPDX-License-Identifier: MIT
#pragma once
// Tokens of a DBC file with their line and column. Internal to fsd::can.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fsd::can::detail {

enum class TokenKind { identifier, number, string, punct, end };

struct Token {
  TokenKind kind = TokenKind::end;
  std::string_view text;  ///< for strings: the raw contents between the quotes
  std::size_t line = 1;
  std::size_t column = 1;
};

/// Thrown inside the parser and turned into a TextError at its boundary.
struct DbcError : std::runtime_error {
  DbcError(std::size_t l, std::size_t c, const std::string& what)
      : std::runtime_error(what), line(l), column(c) {}
  std::size_t line, column;
};

/// Splits the text into tokens. Numbers are unsigned ("-" is its own token so that
/// "@1-" and "-5" both lex simply); strings may span lines and contain \" escapes.
std::vector<Token> tokenize_dbc(std::string_view text);

/// The text of a token for messages: quoted and cut to a readable length.
std::string describe(const Token& t);

}  // namespace fsd::can::detail
