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
}  // namespace

std::vector<Token> tokenize_dbc(std::string_view s) {
  std::vector<Token> out;
  out.reserve(s.size() / 4 + 1);
  std::size_t i = 0, line = 1, line_start = 0;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") i = line_start = 3;  // UTF-8 byte order mark
  auto col = [&](std::size_t pos) { return pos - line_start + 1; };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    Token t;
    t.line = line;
    t.column = col(i);
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {  // some tools write // comments
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (is_ident_start(c)) {
      const std::size_t b = i;
      while (i < s.size() && is_ident_char(s[i])) ++i;
      t.kind = TokenKind::identifier;
      t.text = s.substr(b, i - b);
    } else if (is_digit(c) || (c == '.' && i + 1 < s.size() && is_digit(s[i + 1]))) {
      const std::size_t b = i;
      if (c == '0' && i + 1 < s.size() && (s[i + 1] == 'x' || s[i + 1] == 'X')) {
        i += 2;
        while (i < s.size() && std::isxdigit(static_cast<unsigned char>(s[i]))) ++i;
      } else {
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
      // "1a" is neither a number nor an identifier (ids and names are separate tokens).
      if (i < s.size() && is_ident_char(s[i]))
      {
        std::string msg = "malformed number '";
        msg.append(s.substr(b, std::min<std::size_t>(i - b + 1, 40)));
        msg += '\'';
        throw DbcError(line, t.column, msg);
      }
      t.kind = TokenKind::number;
      t.text = s.substr(b, i - b);
    } else if (c == '"') {
      const std::size_t b = ++i;
      while (true) {
        if (i >= s.size()) throw DbcError(t.line, t.column, "unterminated string");
        if (s[i] == '\\' && i + 1 < s.size()) {
          if (s[i + 1] == '\n') {
            ++line;
            line_start = i + 2;
          }
          i += 2;
          continue;
        }
        if (s[i] == '"') break;
        if (s[i] == '\n') {
          ++line;
          line_start = i + 1;
        }
        ++i;
      }
      t.kind = TokenKind::string;
      t.text = s.substr(b, i - b);
      ++i;
    } else if (c == ':' || c == ';' || c == '|' || c == '@' || c == '+' || c == '-' ||
               c == '(' || c == ')' || c == '[' || c == ']' || c == ',') {
      t.kind = TokenKind::punct;
      t.text = s.substr(i, 1);
      ++i;
    } else {
      const auto u = static_cast<unsigned char>(c);
      char buf[40];
      if (u >= 0x20 && u < 0x7F) std::snprintf(buf, sizeof buf, "unexpected character '%c'", c);
      else std::snprintf(buf, sizeof buf, "unexpected character 0x%02X", u);
      throw DbcError(line, t.column, buf);
    }
    out.push_back(t);
  }
  Token end;
  end.line = line;
  end.column = col(i);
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
