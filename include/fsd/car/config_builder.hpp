// SPDX-License-Identifier: MIT
#pragma once
// ConfigBuilder: builds a ConfigSchema (config_schema.hpp) — one add() per value type,
// groups nest by a key-path prefix, every field bound to the C++ value it reads and writes.
// fsd-car's configuration is described with it (config.cpp), and so is any other file that
// follows the same rules (the simulator's, fsd/closed_loop/sim_config.hpp): keys mirror the
// C++ field names, scalars are parsed strictly and written back exactly.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <array>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fsd/car/config_schema.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::car {
namespace detail {

// ---------------------------------------------------------------------------------------
// Scalar text <-> values. The parsers are strict: "1.5" is no integer, "-3" no count.

inline std::string node_kind(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  return "'" + n.Scalar() + "'";
}

template <typename T>
bool parse_number(const std::string& s, T& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;  // from_chars takes no '+'
  if constexpr (std::is_unsigned_v<T>) {
    if (b != e && *b == '-') return false;
  }
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

inline bool parse_real(const std::string& s, double& v) {
  static const std::map<std::string, double> kSpecial{
      {".inf", std::numeric_limits<double>::infinity()}, {"+.inf", std::numeric_limits<double>::infinity()},
      {"-.inf", -std::numeric_limits<double>::infinity()}, {".nan", std::numeric_limits<double>::quiet_NaN()}};
  if (const auto it = kSpecial.find(s); it != kSpecial.end()) {
    v = it->second;
    return true;
  }
  return parse_number(s, v);
}

template <typename T>
std::string shortest(T v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // Keep reals recognisable as reals ("40.0", not "40"); exponents stay as they are.
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

/// A double-quoted YAML scalar written by yaml-cpp's emitter: quotes and backslashes
/// escaped, newlines and other control characters as escapes (a raw newline inside the
/// quotes would read back as a space), so any string reads back unchanged.
inline std::string yaml_quoted(const std::string& s) {
  YAML::Emitter out;
  out << YAML::DoubleQuoted << s;
  return out.c_str();
}

inline std::string join_path(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

inline std::string last_component(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

inline std::string parent_path(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

// ---------------------------------------------------------------------------------------
// The schema builder: one add() per value type; groups nest by a path prefix.

class Builder {
 public:
  ConfigSchema schema;

  template <typename Body>
  void group(const std::string& name, std::string doc, Body&& body, std::function<bool(std::string*)> valid = {}) {
    const std::string saved = prefix_;
    prefix_ = join_path(prefix_, name);
    schema.order.emplace_back(true, schema.groups.size());
    schema.groups.push_back({prefix_, std::move(doc), std::move(valid)});
    body();
    prefix_ = saved;
  }

  void add(const std::string& name, double& v, std::string doc) {
    field(name, std::move(doc), FieldKind::real,
          [&v](const YAML::Node& n) -> std::string {
            double x = 0;
            if (!n.IsScalar() || !parse_real(n.Scalar(), x)) return "expected a number, got " + node_kind(n);
            v = x;
            return {};
          },
          [&v] { return shortest(v); });
  }
  void add(const std::string& name, float& v, std::string doc) {
    field(name, std::move(doc), FieldKind::real,
          [&v](const YAML::Node& n) -> std::string {
            double x = 0;
            if (!n.IsScalar() || !parse_real(n.Scalar(), x)) return "expected a number, got " + node_kind(n);
            v = static_cast<float>(x);
            return {};
          },
          [&v] { return shortest(v); });
  }
  void add(const std::string& name, int& v, std::string doc) {
    field(name, std::move(doc), FieldKind::integer,
          [&v](const YAML::Node& n) -> std::string {
            int x = 0;
            if (!n.IsScalar() || !parse_number(n.Scalar(), x)) return "expected an integer, got " + node_kind(n);
            v = x;
            return {};
          },
          [&v] { return std::to_string(v); });
  }
  template <typename U>
    requires(std::is_unsigned_v<U> && !std::is_same_v<U, bool>)
  void add(const std::string& name, U& v, std::string doc) {
    field(name, std::move(doc), FieldKind::unsigned_integer,
          [&v](const YAML::Node& n) -> std::string {
            U x = 0;
            if (!n.IsScalar() || !parse_number(n.Scalar(), x))
              return "expected a non-negative integer, got " + node_kind(n);
            v = x;
            return {};
          },
          [&v] { return std::to_string(v); });
  }
  void add(const std::string& name, bool& v, std::string doc) {
    field(name, std::move(doc), FieldKind::boolean,
          [&v](const YAML::Node& n) -> std::string {
            static const std::map<std::string, bool> kNames{{"true", true},   {"false", false}, {"True", true},
                                                            {"False", false}, {"yes", true},    {"no", false},
                                                            {"on", true},     {"off", false}};
            const auto it = n.IsScalar() ? kNames.find(n.Scalar()) : kNames.end();
            if (it == kNames.end()) return "expected true or false, got " + node_kind(n);
            v = it->second;
            return {};
          },
          [&v] { return std::string(v ? "true" : "false"); });
  }
  void add(const std::string& name, std::string& v, std::string doc) {
    field(name, std::move(doc), FieldKind::text,
          [&v](const YAML::Node& n) -> std::string {
            if (!n.IsScalar()) return "expected a string, got " + node_kind(n);
            v = n.Scalar();
            return {};
          },
          [&v] { return yaml_quoted(v); });
  }
  void add(const std::string& name, std::vector<std::string>& v, std::string doc) {
    field(name, std::move(doc), FieldKind::text_list,
          [&v](const YAML::Node& n) -> std::string {
            if (!n.IsSequence()) return "expected a list of strings, got " + node_kind(n);
            std::vector<std::string> out;
            for (std::size_t i = 0; i < n.size(); ++i) {
              if (!n[i].IsScalar()) return "element " + std::to_string(i) + ": expected a string, got " + node_kind(n[i]);
              out.push_back(n[i].Scalar());
            }
            v = std::move(out);
            return {};
          },
          [&v] {
            std::string s = "[";
            for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + yaml_quoted(v[i]);
            return s + "]";
          });
  }
  /// A fixed-size list of reals (Eigen vectors).
  template <int N>
  void add(const std::string& name, Eigen::Matrix<double, N, 1>& v, std::string doc) {
    const std::string n_text = std::to_string(N);
    ConfigField& f = field(name, std::move(doc), FieldKind::real_list,
          [&v, n_text](const YAML::Node& n) -> std::string {
            if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N))
              return "expected a list of " + n_text + " numbers, got " + node_kind(n);
            Eigen::Matrix<double, N, 1> x;
            for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i)
              if (!n[i].IsScalar() || !parse_real(n[i].Scalar(), x[static_cast<Eigen::Index>(i)]))
                return "element " + std::to_string(i) + ": expected a number, got " + node_kind(n[i]);
            v = x;
            return {};
          },
          [&v] {
            std::string s = "[";
            for (Eigen::Index i = 0; i < N; ++i) s += (i ? ", " : "") + shortest(v[i]);
            return s + "]";
          });
    f.list_size = static_cast<std::size_t>(N);
  }

  template <typename E>
  using Names = std::vector<std::pair<E, std::string>>;

  template <typename E>
  void choice(const std::string& name, E& v, Names<E> names, std::string doc) {
    std::vector<std::string> choices;
    for (const auto& [e, s] : names) choices.push_back(s);
    ConfigField& f = field(name, std::move(doc), FieldKind::choice,
          [&v, names](const YAML::Node& n) -> std::string {
            if (n.IsScalar())
              for (const auto& [e, s] : names)
                if (n.Scalar() == s) {
                  v = e;
                  return {};
                }
            return "expected one of " + list_names(names) + ", got " + node_kind(n);
          },
          [&v, names] {
            for (const auto& [e, s] : names)
              if (e == v) return s;
            return std::string("?");
          });
    f.choices = std::move(choices);
  }

  template <typename E, std::size_t N>
  void choice_list(const std::string& name, std::array<E, N>& v, Names<E> names, std::string doc) {
    std::vector<std::string> choices;
    for (const auto& [e, s] : names) choices.push_back(s);
    ConfigField& f = field(name, std::move(doc), FieldKind::choice_list,
          [&v, names](const YAML::Node& n) -> std::string {
            if (!n.IsSequence() || n.size() != N)
              return "expected a list of " + std::to_string(N) + " names, got " + node_kind(n);
            std::array<E, N> x{};
            for (std::size_t i = 0; i < N; ++i) {
              bool found = false;
              for (const auto& [e, s] : names)
                if (n[i].IsScalar() && n[i].Scalar() == s) {
                  x[i] = e;
                  found = true;
                }
              if (!found)
                return "element " + std::to_string(i) + ": expected one of " + list_names(names) + ", got " +
                       node_kind(n[i]);
            }
            v = x;
            return {};
          },
          [&v, names] {
            std::string s = "[";
            for (std::size_t i = 0; i < N; ++i)
              for (const auto& [e, nm] : names)
                if (e == v[i]) s += (i ? ", " : "") + nm;
            return s + "]";
          });
    f.choices = std::move(choices);
    f.list_size = N;
  }

  /// A field with its own reader/writer (mission kind).
  ConfigField& field(const std::string& name, std::string doc, FieldKind kind,
                     std::function<std::string(const YAML::Node&)> read, std::function<std::string()> write) {
    schema.order.emplace_back(false, schema.fields.size());
    schema.fields.push_back({join_path(prefix_, name), std::move(doc), kind, {}, 0, std::move(read), std::move(write)});
    return schema.fields.back();
  }

 private:
  template <typename E>
  static std::string list_names(const Names<E>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i].second;
    return s;
  }
  std::string prefix_;
};

// Every field's key is its C++ name.
#define FSD_CONFIG_OPT(b, o, f, doc) (b).add(#f, (o).f, doc)

template <typename T>
std::function<bool(std::string*)> checker(const T& o) {
  return [&o](std::string* why) { return o.valid(why); };
}


}  // namespace detail

using ConfigBuilder = detail::Builder;

/// The `vehicle` group's fields (fsd::VehicleParams), as fsd-car's file has them.
void describe(ConfigBuilder& b, VehicleParams& v);

}  // namespace fsd::car
