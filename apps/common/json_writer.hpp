// SPDX-License-Identifier: MIT
#pragma once
// Minimal JSON object writer for the apps' machine-readable output.
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace fsd::app {

class JsonObject {
 public:
  JsonObject& add(std::string_view key, double v) {
    if (!std::isfinite(v)) return raw(key, "null");  // JSON has no NaN/Inf
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return raw(key, std::string(buf, r.ptr));
  }
  JsonObject& add(std::string_view key, int v) { return raw(key, std::to_string(v)); }
  JsonObject& add(std::string_view key, long v) { return raw(key, std::to_string(v)); }
  JsonObject& add(std::string_view key, unsigned long v) { return raw(key, std::to_string(v)); }
  JsonObject& add(std::string_view key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonObject& add(std::string_view key, std::string_view v) { return raw(key, quote(v)); }
  JsonObject& add(std::string_view key, const char* v) { return add(key, std::string_view(v)); }
  JsonObject& add(std::string_view key, const JsonObject& v) { return raw(key, v.str()); }
  /// Inserts already-formatted JSON (an array, say).
  JsonObject& raw(std::string_view key, const std::string& json) {
    body_ += (body_.empty() ? "" : ", ") + quote(key) + ": " + json;
    return *this;
  }
  std::string str() const { return "{" + body_ + "}"; }

  static std::string quote(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) < 0x20) {
        out += ' ';
        continue;
      }
      out += c;
    }
    return out + "\"";
  }

 private:
  std::string body_;
};

}  // namespace fsd::app
