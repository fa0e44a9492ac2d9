// SPDX-License-Identifier: MIT
#pragma once
// The contents of a DBC file (Vector's CAN database format) and its parser.
//
// The parser reads what real projects' DBC files contain: messages and signals (Intel and
// Motorola byte order, signedness, factor/offset, min/max, unit, receivers), comments,
// attribute definitions, defaults and values, global and per-signal value tables, signal
// groups, float signals (SIG_VALTYPE_), extended ids (bit 31 of the DBC id), CAN FD
// lengths, plain and extended multiplexing (SG_MUL_VAL_), CRLF line endings and cp1252
// text (converted to UTF-8). Errors carry line and column.
//
// Strict (the default, what the car loads): a signal that does not fit its message, signals
// that overlap while both can be present, a length that no CAN FD frame has, a standard id
// above 0x7FF and a file without messages are errors. Lenient (DbcOptions::lenient, what
// vendor files often need): each of these problems is a warning with its line and column
// (Database::warnings) and the file loads.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fsd/can/text_error.hpp"
#include "fsd/core/status.hpp"

namespace fsd::can {

enum class ByteOrder : std::uint8_t {
  little_endian,  ///< Intel, "@1": start bit is the least significant bit
  big_endian,     ///< Motorola, "@0": start bit is the most significant bit (sawtooth numbering)
};

enum class ValueType : std::uint8_t { integer, float32, float64 };

/// Raw value -> name, as in VAL_ / VAL_TABLE_.
using ValueDescriptions = std::vector<std::pair<std::int64_t, std::string>>;

struct MuxRange {
  std::uint64_t low = 0;
  std::uint64_t high = 0;
};

struct Signal {
  std::string name;
  std::uint16_t start_bit = 0;  ///< as written in the DBC (see ByteOrder)
  std::uint16_t length = 1;     ///< bits, 1..64
  ByteOrder byte_order = ByteOrder::little_endian;
  bool is_signed = false;
  ValueType value_type = ValueType::integer;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;  ///< physical; minimum == maximum (usually 0|0) means "no limits"
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  ValueDescriptions values;
  std::string comment;

  bool is_multiplexor = false;  ///< "M" or "mNM": other signals are selected by its raw value
  /// Index (in Message::signals) of the multiplexor that selects this signal, or -1 when
  /// the signal is always present.
  int mux_switch = -1;
  /// Raw values of the switch that select this signal ("mN" gives [N, N]; SG_MUL_VAL_ ranges).
  std::vector<MuxRange> mux_values;

  std::size_t line = 0;    ///< where the signal's name is in the DBC, for messages about it
  std::size_t column = 0;
};

struct Message {
  std::uint32_t id = 0;  ///< CAN id without the DBC's extended flag (bit 31)
  bool extended = false;
  bool fd = false;         ///< CAN FD (length > 8 or VFrameFormat says so)
  std::uint8_t length = 0; ///< bytes
  std::string name;
  std::string transmitter;
  std::vector<Signal> signals;
  std::string comment;
  std::size_t line = 0;

  const Signal* find_signal(std::string_view signal_name) const noexcept;
  int signal_index(std::string_view signal_name) const noexcept;
  bool is_multiplexed() const noexcept;
};

enum class AttributeObject : std::uint8_t { network, node, message, signal, env_var, relation };
enum class AttributeType : std::uint8_t { integer, hex, real, string, enumeration };

struct AttributeDefinition {
  AttributeObject object = AttributeObject::network;
  std::string name;
  AttributeType type = AttributeType::integer;
  double minimum = 0.0;
  double maximum = 0.0;
  std::vector<std::string> enum_values;
  std::optional<std::string> default_value;  ///< BA_DEF_DEF_, as written (numbers as text)
};

struct Attribute {
  std::string name;
  AttributeObject object = AttributeObject::network;
  std::string node;          ///< for node attributes
  std::uint32_t message_id = 0;  ///< for message/signal attributes (DBC id incl. bit 31)
  std::string signal;        ///< for signal attributes
  std::string value;         ///< as written: a number or the string's contents
};

struct SignalGroup {
  std::uint32_t message_id = 0;  ///< DBC id incl. bit 31
  std::string name;
  std::uint32_t repetitions = 1;
  std::vector<std::string> signals;
};

struct Database {
  std::string version;
  std::vector<std::string> nodes;
  std::vector<Message> messages;
  std::vector<std::pair<std::string, ValueDescriptions>> value_tables;
  std::vector<AttributeDefinition> attribute_definitions;
  std::vector<Attribute> attributes;
  std::vector<SignalGroup> signal_groups;
  std::string comment;  ///< network comment (CM_ "...";)
  /// Statements the parser accepted but could not apply (a comment for a signal that does
  /// not exist, say). Real files carry such leftovers; they are reported, not fatal.
  std::vector<TextError> warnings;

  const Message* find_message(std::string_view name) const noexcept;
  const Message* find_message(std::uint32_t id, bool extended) const noexcept;
};

/// How strictly parse_dbc checks a file's layout.
struct DbcOptions {
  /// false: layout problems are errors (the car's database must be exact). true: they are
  /// warnings; what cantools' non-strict mode loads is loaded (overlapping signals; a
  /// signal past its message's end, decoded only from frames long enough to hold it; any
  /// length of 0..64 bytes, more than 8 being CAN FD), and beyond cantools a standard id
  /// above 0x7FF is read as the extended id it must be and a file without messages loads.
  bool lenient = false;

  /// Every combination is valid; present so DbcOptions follows the Options convention.
  bool valid(std::string* /*why*/) const { return true; }
};

/// Parses DBC text. On failure the status message is "source:line:column: what" and
/// `*error` (when given) receives the position and the bare message.
Expected<Database> parse_dbc(std::string_view text, std::string_view source_name = "<dbc>",
                             TextError* error = nullptr, const DbcOptions& options = {});

/// Reads and parses a DBC file (for apps; the library itself does no I/O elsewhere).
Expected<Database> read_dbc_file(const std::string& path, TextError* error = nullptr,
                                 const DbcOptions& options = {});

/// Converts cp1252 (Windows-1252) text to UTF-8; valid UTF-8 input is returned unchanged.
std::string to_utf8(std::string_view text);

/// Whether `text` is valid UTF-8.
bool is_valid_utf8(std::string_view text) noexcept;

}  // namespace fsd::can
