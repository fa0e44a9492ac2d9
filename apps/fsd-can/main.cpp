// SPDX-License-Identifier: MIT
// fsd-can: inspect DBC files, decode candump logs and encode frames (what cantools users expect).
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "fsd/can/candump.hpp"
#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"
#include "json.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;  // unreadable or malformed DBC/log, bad signal values
constexpr int kExitUsage = fsd::app::kExitUsage;

// What --lenient relaxes and how errors read (printed after the command list).
const char* kNotes =
    "--lenient (every command): load a DBC as cantools' non-strict mode does (overlaps, signals\n"
    "past the end, odd lengths, standard ids above 0x7FF), each problem a warning.\n"
    "encode's VALUE: a number or a value name.\n"
    "Errors name file:line:column on stderr. Exit codes: 0 ok, 2 bad input or usage error.\n";

fsd::can::DbcOptions dbc_options;  // --lenient

bool load_dbc(const std::string& path, fsd::can::Database* db) {
  auto r = fsd::can::read_dbc_file(path, nullptr, dbc_options);
  if (!r) {
    std::cerr << r.error().message() << "\n";
    return false;
  }
  for (const fsd::can::TextError& w : r->warnings)
    std::cerr << path << ":" << w.line << ":" << w.column << ": warning: " << w.message << "\n";
  *db = std::move(*r);
  return true;
}

std::string hex_id(const fsd::can::Message& m) {
  char buf[16];
  std::snprintf(buf, sizeof buf, m.extended ? "0x%08X" : "0x%03X", static_cast<unsigned>(m.id));
  return buf;
}

int info(const std::string& path, bool json) {
  fsd::can::Database db;
  if (!load_dbc(path, &db)) return kExitBadInput;
  if (json) {
    fsd::app::Json list = fsd::app::Json::array();
    for (const auto& m : db.messages)
      list.push_back({{"id", m.id}, {"name", m.name}, {"length", m.length}, {"signals", m.signals.size()}});
    std::cout << fsd::app::json_text({{"messages", std::move(list)}}) << "\n";
    return kExitOk;
  }
  std::size_t signals = 0;
  for (const auto& m : db.messages) signals += m.signals.size();
  std::cout << path << ": " << db.messages.size() << " messages, " << signals << " signals, "
            << db.nodes.size() << " nodes\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-11s %-28s %6s %7s  %s\n", "id", "name", "length", "signals", "flags");
  std::cout << line;
  for (const auto& m : db.messages) {
    std::string flags = m.extended ? "extended" : "standard";
    if (m.fd) flags += " fd";
    if (m.is_multiplexed()) flags += " multiplexed";
    std::snprintf(line, sizeof line, "  %-11s %-28s %6d %7zu  %s\n", hex_id(m).c_str(), m.name.c_str(),
                  m.length, m.signals.size(), flags.c_str());
    std::cout << line;
  }
  return kExitOk;
}

// Decimals enough to show one step of the signal's factor (0.01 -> 2), at most 9.
std::string format_value(const fsd::can::Signal& s, double v) {
  char buf[64];
  if (s.value_type != fsd::can::ValueType::integer) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
  }
  int decimals = 0;
  double f = std::abs(s.factor);
  while (decimals < 9 && std::abs(f - std::round(f)) > 1e-9 * std::max(1.0, f)) {
    f *= 10.0;
    ++decimals;
  }
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

int decode(const std::string& dbc_path, const std::string& log_path) {
  fsd::can::Database db;
  if (!load_dbc(dbc_path, &db)) return kExitBadInput;
  std::ifstream in(log_path, std::ios::binary);
  if (!in) {
    std::cerr << log_path << ": cannot open file\n";
    return kExitBadInput;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const fsd::can::CandumpLog log = fsd::can::parse_candump(ss.str());
  bool bad = !log.errors.empty();
  for (const auto& e : log.errors) std::cerr << e.to_string(log_path) << "\n";
  std::vector<fsd::can::SignalValue> values;
  for (std::size_t k = 0; k < log.records.size(); ++k) {
    const fsd::can::LogRecord& r = log.records[k];
    std::string head;
    if (r.has_timestamp) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "(%lld.%06lld) ", static_cast<long long>(r.time_ns / 1000000000),
                    static_cast<long long>((r.time_ns % 1000000000) / 1000));
      head = buf;
    }
    head += std::string(r.interface_name()) + " ";
    const fsd::can::Message* m = db.find_message(r.frame.id, r.frame.extended);
    if (!m) {
      char buf[16];
      std::snprintf(buf, sizeof buf, r.frame.extended ? "%08X" : "%03X", static_cast<unsigned>(r.frame.id));
      std::cout << head << buf << " (unknown id)\n";
      continue;
    }
    if (r.frame.rtr) {  // a request for the message: it carries no signal values
      std::cout << head << m->name << ": remote request (no data)\n";
      continue;
    }
    const fsd::Status st = fsd::can::decode_message(*m, r.frame, &values);
    if (!st.ok()) {
      std::cerr << log_path << ":" << log.record_lines[k] << ":1: frame of " << m->name << " has "
                << int(r.frame.length) << " bytes, the message needs " << int(m->length) << "\n";
      bad = true;
      continue;
    }
    std::string out = head + m->name + ":";
    for (const auto& v : values) {
      const fsd::can::Signal& s = m->signals[static_cast<std::size_t>(v.signal)];
      out += " " + s.name + "=";
      const std::string_view name = fsd::can::value_name(s, v.raw);
      if (!name.empty()) out += std::string(name) + "(" + format_value(s, v.physical) + ")";
      else out += format_value(s, v.physical) + (s.unit.empty() ? "" : " " + s.unit);
    }
    std::cout << out << "\n";
  }
  return bad ? kExitBadInput : kExitOk;
}

int encode(const std::string& dbc_path, const std::string& message, const std::vector<std::string>& assignments,
           const std::string& interface) {
  fsd::can::Database db;
  if (!load_dbc(dbc_path, &db)) return kExitBadInput;
  const fsd::can::Message* m = db.find_message(message);
  if (!m) {
    std::cerr << "fsd-can: " << dbc_path << " has no message '" << message << "'\n";
    return kExitBadInput;
  }
  std::vector<std::string> names;
  std::vector<fsd::can::NamedValue> values;
  names.reserve(assignments.size());
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "fsd-can: expected NAME=VALUE, got '" << a << "'\n";
      return kExitBadInput;
    }
    names.push_back(a.substr(0, eq));
    const std::string text = a.substr(eq + 1);
    const fsd::can::Signal* s = m->find_signal(names.back());
    if (!s) {
      std::cerr << "fsd-can: message " << m->name << " has no signal '" << names.back() << "'\n";
      return kExitBadInput;
    }
    double v = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      bool found = false;  // a value-table name gives its raw value
      for (const auto& [raw, name] : s->values)
        if (name == text) {
          v = static_cast<double>(raw) * s->factor + s->offset;
          found = true;
        }
      if (!found) {
        std::cerr << "fsd-can: " << names.back() << ": '" << text << "' is neither a number nor a value name\n";
        return kExitBadInput;
      }
    }
    values.push_back({{}, v});
  }
  for (std::size_t k = 0; k < values.size(); ++k) values[k].name = names[k];
  auto f = fsd::can::encode_message(*m, values);
  if (!f) {
    std::cerr << "fsd-can: " << f.error().message() << "\n";
    return kExitBadInput;
  }
  fsd::can::LogRecord rec;
  rec.frame = *f;
  if (!rec.set_interface(interface)) {
    std::cerr << "fsd-can: --interface: the name is longer than 16 characters\n";
    return kExitUsage;
  }
  std::cout << fsd::can::format_candump_line(rec) << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-can: DBC files and candump logs: list, decode, encode", "fsd-can"};
  fsd::app::configure(app, kNotes);
  std::string dbc, log, message, interface = "can0";
  std::vector<std::string> assignments;
  bool json = false;
  auto* info_cmd = app.add_subcommand("info", "messages: id, name, length, signal count");
  info_cmd->add_option("FILE.dbc", dbc, "the DBC")->required();
  info_cmd->add_flag("--json", json, "as JSON");
  auto* decode_cmd = app.add_subcommand("decode", "each frame of a candump log as physical values");
  decode_cmd->add_option("FILE.dbc", dbc, "the DBC")->required();
  decode_cmd->add_option("LOG", log, "the candump log")->required();
  auto* encode_cmd = app.add_subcommand("encode", "one candump line");
  encode_cmd->add_option("FILE.dbc", dbc, "the DBC")->required();
  encode_cmd->add_option("MESSAGE", message, "the message's name")->required();
  encode_cmd->add_option("NAME=VALUE", assignments, "signal values")->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  encode_cmd->add_option("--interface", interface, "the interface of the line (default can0)");
  for (CLI::App* cmd : {info_cmd, decode_cmd, encode_cmd}) cmd->add_flag("--lenient", dbc_options.lenient, "non-strict DBC");
  auto* help_cmd = app.add_subcommand("help", "this text");
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  if (help_cmd->parsed()) {
    std::cout << app.help();
    return kExitOk;
  }
  if (info_cmd->parsed()) return info(dbc, json);
  if (decode_cmd->parsed()) return decode(dbc, log);
  return encode(dbc, message, assignments, interface);
}
