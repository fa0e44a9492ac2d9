// SPDX-License-Identifier: MIT
#pragma once
// The key tree of FsdCarConfig: every group (YAML mapping) and field (YAML value) with
// its full key path, documentation and a reader/writer bound to one FsdCarConfig. The
// loader, the documented default file and the tests all walk this one list, so a key
// cannot be documented but unread or read but undocumented.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string_view>
#include <string>
#include <utility>
#include <vector>

#include "fsd/car/config.hpp"

namespace fsd::car {

enum class FieldKind : unsigned char { real, integer, unsigned_integer, boolean, text, choice, real_list, choice_list, text_list };

struct ConfigField {
  std::string path;  ///< "control.horizon"
  std::string doc;   ///< meaning and unit (the default is written by the emitter)
  FieldKind kind = FieldKind::real;
  std::vector<std::string> choices;  ///< choice / choice_list: the accepted names
  std::size_t list_size = 0;         ///< real_list / choice_list: required length (0 = any)
  /// Stores the node's value; returns "" or what is wrong ("expected an integer, got 'abc'").
  std::function<std::string(const YAML::Node&)> read;
  /// The current value as YAML flow text (exact: reading it back gives the same value).
  std::function<std::string()> write;
};

struct ConfigGroup {
  std::string path;  ///< "control", "planning.centerline.search", "cameras[0]"
  std::string doc;
  /// The module's own check (empty when the group has none): false + why.
  std::function<bool(std::string*)> valid;
};

struct ConfigSchema {
  std::vector<ConfigGroup> groups;  ///< parents before children, file order
  std::vector<ConfigField> fields;  ///< file order
  /// Groups and fields interleaved in file order: (is_group, index into groups/fields).
  std::vector<std::pair<bool, std::size_t>> order;
};

/// The schema bound to `config` (its cameras vector must not be resized afterwards).
ConfigSchema config_schema(FsdCarConfig& config);

/// Reads the YAML tree `root` into the values `schema` is bound to, by the rules of
/// load_config: a missing key keeps the value, an unknown or duplicate key or a value of
/// the wrong type is a parse_error; with `validate`, each group's valid() runs afterwards
/// (invalid_argument). Messages: "name:line:column: key.path: what".
Status read_config_tree(const YAML::Node& root, ConfigSchema& schema, std::string_view name, bool validate = true);

}  // namespace fsd::car
