// SPDX-License-Identifier: MIT
#include "dbc_lexer.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace fsd::can::detail {
namespace {
bool is_ident_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ident_char(char c) { return is_ident_start(c) || is_digit(c); }
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_punct(char c) {
  return c == ':' || c == ';' || c == '|' || c == '@' || c == '+' || c == '-' ||
         c == '(' || c == ')' || c == '[' || c == ']' || c == ',';
}

/// Where the lexer stands: the byte offset and the line it is on (columns count from the
/// line's first byte, so strings that span lines move line_start too).
struct Cursor {
  std::string_view s;
  std::size_t i = 0, line = 1, line_start = 0;
  std::size_t column(std::size_t pos) const { return pos - line_start + 1; }
};

/// Moves past the digits of a hex number (0x..) or a decimal one with an optional
/// exponent; an 'e' not followed by digits is left for the malformed-number check.
void skip_number_digits(Cursor& c) {
  const std::string_view s = c.s;
  std::size_t& i = c.i;
  if (s[i] == '0' && i + 1 < s.size() && (s[i + 1] == 'x' || s[i + 1] == 'X')) {
    i += 2;
    while (i < s.size() && std::isxdigit(static_cast<unsigned char>(s[i]))) ++i;
    return;
  }
  while (i < s.size() && (is_digit(s[i]) || s[i] == '.')) ++i;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && is_digit(s[j])) {
      i = j;
      while (i < s.size() && is_digit(s[i])) ++i;
    }
  }
}

void lex_number(Cursor& c, Token& t) {
  const std::string_view s = c.s;
  const std::size_t b = c.i;
  skip_number_digits(c);
  // "1a" is neither a number nor an identifier (ids and names are separate tokens).
  if (c.i < s.size() && is_ident_char(s[c.i])) {
    std::string msg = "malformed number '";
    msg.append(s.substr(b, std::min<std::size_t>(c.i - b + 1, 40)));
    msg += '\'';
    throw DbcError(c.line, t.column, msg);
  }
  t.kind = TokenKind::number;
  t.text = s.substr(b, c.i - b);
}

/// A quoted string from its opening quote: backslash escapes (also of a newline) are kept
/// raw, newlines inside it count as lines.
void lex_string(Cursor& c, Token& t) {
  const std::string_view s = c.s;
  std::size_t& i = c.i;
  const std::size_t b = ++i;
  while (true) {
    if (i >= s.size()) throw DbcError(t.line, t.column, "unterminated string");
    if (s[i] == '\\' && i + 1 < s.size()) {
      if (s[i + 1] == '\n') {
        ++c.line;
        c.line_start = i + 2;
      }
      i += 2;
      continue;
    }
    if (s[i] == '"') break;
    if (s[i] == '\n') {
      ++c.line;
      c.line_start = i + 1;
    }
    ++i;
  }
  t.kind = TokenKind::string;
  t.text = s.substr(b, i - b);
  ++i;
}

[[noreturn]] void throw_unexpected_character(char c, std::size_t line, std::size_t column) {
  const auto u = static_cast<unsigned char>(c);
  char buf[40];
  if (u >= 0x20 && u < 0x7F) std::snprintf(buf, sizeof buf, "unexpected character '%c'", c);
  else std::snprintf(buf, sizeof buf, "unexpected character 0x%02X", u);
  throw DbcError(line, column, buf);
}

/// Reads one token starting at a character that is no blank, newline or comment.
Token lex_token(Cursor& cur) {
  const std::string_view s = cur.s;
  const char c = s[cur.i];
  Token t;
  t.line = cur.line;
  t.column = cur.column(cur.i);
  if (is_ident_start(c)) {
    const std::size_t b = cur.i;
    while (cur.i < s.size() && is_ident_char(s[cur.i])) ++cur.i;
    t.kind = TokenKind::identifier;
    t.text = s.substr(b, cur.i - b);
  } else if (is_digit(c) || (c == '.' && cur.i + 1 < s.size() && is_digit(s[cur.i + 1]))) {
    lex_number(cur, t);
  } else if (c == '"') {
    lex_string(cur, t);
  } else if (is_punct(c)) {
    t.kind = TokenKind::punct;
    t.text = s.substr(cur.i, 1);
    ++cur.i;
  } else {
    throw_unexpected_character(c, cur.line, t.column);
  }
  return t;
}
}  // namespace

std::vector<Token> tokenize_dbc(std::string_view s) {
  std::vector<Token> out;
  out.reserve(s.size() / 4 + 1);
  Cursor cur;
  cur.s = s;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") cur.i = cur.line_start = 3;  // UTF-8 byte order mark
  while (cur.i < s.size()) {
    const char c = s[cur.i];
    if (c == '\n') {
      ++cur.line;
      cur.line_start = ++cur.i;
      continue;
    }
    if (is_blank(c)) {
      ++cur.i;
      continue;
    }
    if (c == '/' && cur.i + 1 < s.size() && s[cur.i + 1] == '/') {  // some tools write // comments
      while (cur.i < s.size() && s[cur.i] != '\n') ++cur.i;
      continue;
    }
    out.push_back(lex_token(cur));
  }
  Token end;
  end.line = cur.line;
  end.column = cur.column(cur.i);
  out.push_back(end);
  return out;
}

std::string describe(const Token& t) {
  // Built by append: GCC 12 warns (-Wrestrict, a false positive) on "x" + std::string at -O3.
  std::string out;
  switch (t.kind) {
    case TokenKind::end: return "end of file";
    case TokenKind::string:
      out = "string \"";
      out.append(t.text.substr(0, 30));
      out += '"';
      return out;
    default:
      out = "'";
      out.append(t.text.substr(0, 40));
      out += '\'';
      return out;
  }
}

}  // namespace fsd::can::detail
