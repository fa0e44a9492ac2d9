// SPDX-License-Identifier: MIT
#include "yaml_fields.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace fsd::campaign::detail {
namespace {

bool parse_int64(const std::string& s, std::int64_t& out) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || errno != 0 || *end != '\0') return false;
  out = v;
  return true;
}

void append_seeds(const YAML::Node& n, const std::string& key, std::int64_t max, std::vector<std::int64_t>& out) {
  const std::string s = scalar(n, key);
  const auto dash = s.find('-', 1);
  std::int64_t a = 0, b = 0;
  const bool ok = dash == std::string::npos ? parse_int64(s, a) && (b = a, true)
                                            : parse_int64(s.substr(0, dash), a) && parse_int64(s.substr(dash + 1), b);
  if (!ok) fail(n, key, "expected a seed (an integer) or a range A-B, got '" + s + "'");
  if (a < 0 || b > max || a > b)
    fail(n, key, "the seeds '" + s + "' must lie in [0, " + std::to_string(max) + "] with A <= B");
  for (std::int64_t v = a; v <= b; ++v) {
    if (std::find(out.begin(), out.end(), v) != out.end()) fail(n, key, "the seed " + std::to_string(v) + " is listed twice");
    out.push_back(v);
  }
}

}  // namespace

int line(const YAML::Node& n) {
  if (!n.IsDefined()) return 1;
  return static_cast<int>(n.Mark().line) + 1;
}

void fail(const YAML::Node& n, const std::string& key, const std::string& why) { throw CampaignError(line(n), key + ": " + why); }

void check_keys(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed) {
  std::vector<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, key, "keys must be plain names");
    const std::string k = it->first.Scalar();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      fail(it->first, key == "campaign" ? k : key + "." + k, "unknown key (known here: " + joined(allowed) + ")");
    if (std::find(seen.begin(), seen.end(), k) != seen.end()) fail(it->first, key + "." + k, "given twice");
    seen.push_back(k);
  }
}

std::string scalar(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(n, key, "expected a single value");
  return n.Scalar();
}

std::int64_t integer(const YAML::Node& n, const std::string& key, std::int64_t lo, std::int64_t hi) {
  std::int64_t v = 0;
  const std::string s = scalar(n, key);
  if (!parse_int64(s, v) || v < lo || v > hi)
    fail(n, key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + s + "'");
  return v;
}

double number(const YAML::Node& n, const std::string& key) {
  const std::string s = scalar(n, key);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(n, key, "expected a finite number, got '" + s + "'");
  return v;
}

bool boolean(const YAML::Node& n, const std::string& key) {
  const std::string s = scalar(n, key);
  if (s == "true") return true;
  if (s == "false") return false;
  fail(n, key, "expected true or false, got '" + s + "'");
}

std::vector<std::string> scalar_list(const YAML::Node& n, const std::string& key) {
  std::vector<std::string> out;
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence() || n.size() == 0) fail(n, key, "expected a value or a non-empty list of values");
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(scalar(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<std::int64_t> seed_list(const YAML::Node& n, const std::string& key, std::int64_t max) {
  std::vector<std::int64_t> out;
  if (n.IsSequence()) {
    if (n.size() == 0) fail(n, key, "expected at least one seed");
    for (std::size_t i = 0; i < n.size(); ++i) append_seeds(n[i], key + "[" + std::to_string(i) + "]", max, out);
  } else {
    append_seeds(n, key, max, out);
  }
  return out;
}

namespace {

/// parent[name] read by `read`; null clears `out` (no limit); absent leaves it unchanged.
template <typename T, typename Read>
void optional_value(const YAML::Node& parent, const std::string& name, std::optional<T>& out, Read read) {
  const YAML::Node n = parent[name];
  if (!n) return;
  if (n.IsNull()) out.reset();
  else out = read(n);
}

}  // namespace

void optional_integer(const YAML::Node& parent, const std::string& name, const std::string& key, std::optional<int>& out) {
  optional_value(parent, name, out, [&](const YAML::Node& n) { return static_cast<int>(integer(n, key + "." + name, 0, 1000000)); });
}

void optional_number(const YAML::Node& parent, const std::string& name, const std::string& key, std::optional<double>& out) {
  optional_value(parent, name, out, [&](const YAML::Node& n) { return number(n, key + "." + name); });
}

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-';
}

bool is_dotted_path(const std::string& s) {
  if (s.empty() || s.front() == '.' || s.back() == '.' || s.find("..") != std::string::npos) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  });
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

}  // namespace fsd::campaign::detail
