// SPDX-License-Identifier: MIT
#pragma once
// Reading typed values from a campaign file's YAML nodes. Every failure throws a
// CampaignError carrying the node's line and the key's path ("layouts[2].seeds: ...");
// parse_campaign turns it into a Status naming the file.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fsd::campaign::detail {

struct CampaignError : std::runtime_error {
  CampaignError(int line_number, const std::string& what) : std::runtime_error(what), line(line_number) {}
  int line;  ///< 1-based
};

/// The node's 1-based line (1 for a node that is not in the file).
int line(const YAML::Node& n);

[[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& why);

/// Keys of mapping `n` must be in `allowed` (any key when `allowed` is empty) and unique.
void check_keys(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed);

std::string scalar(const YAML::Node& n, const std::string& key);
std::int64_t integer(const YAML::Node& n, const std::string& key, std::int64_t lo, std::int64_t hi);
double number(const YAML::Node& n, const std::string& key);
bool boolean(const YAML::Node& n, const std::string& key);

/// A scalar or a list of scalars.
std::vector<std::string> scalar_list(const YAML::Node& n, const std::string& key);

/// Seeds: an integer, "A-B" (inclusive), or a list of those; each in [0, max], no repeats.
std::vector<std::int64_t> seed_list(const YAML::Node& n, const std::string& key, std::int64_t max);

/// parent[name] as a count >= 0; null means no limit; absent leaves `out` unchanged.
void optional_integer(const YAML::Node& parent, const std::string& name, const std::string& key, std::optional<int>& out);
/// parent[name] as a finite number; null means no limit; absent leaves `out` unchanged.
void optional_number(const YAML::Node& parent, const std::string& name, const std::string& key, std::optional<double>& out);

bool is_name_char(char c);
/// "a.b_c.d": identifiers joined by dots.
bool is_dotted_path(const std::string& s);
std::string joined(const std::vector<std::string>& items);

}  // namespace fsd::campaign::detail
