// SPDX-License-Identifier: MIT
#pragma once
// candump logs (linux-can/can-utils): reading with per-line errors, and writing.
//
// Read forms (one frame per line, blank lines skipped):
//   (1436509052.249713) can0 123#DEADBEEF       log file (candump -l / -L), the written form
//   (1436509052.249713) can0 1F334455#R         remote frame (optionally #R<dlc>)
//   (0.000100) can0 123##1112233445566778899AA  CAN FD: flags nibble (1 BRS, 2 ESI), data
//   can0 123#11.22.33   can0 123#1122334455667788_C   dotted bytes; classic DLC 9..15
//   can0  123   [4]  DE AD BE EF               default screen output (optionally with a
//   (2.5) can0  123  [12]  01 02 ...           timestamp, "RX - -" -x columns, FD lengths
//   can0  123   [2]  remote request            and remote requests)
// Ids of 3 hex digits are standard, 8 digits extended (as cansend has it).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/can/frame.hpp"
#include "fsd/can/text_error.hpp"

namespace fsd::can {

struct LogRecord {
  bool has_timestamp = false;
  std::int64_t time_ns = 0;           ///< the "(seconds.fraction)" stamp
  std::array<char, 17> interface{};   ///< NUL-terminated, at most 16 characters (IFNAMSIZ)
  Frame frame;

  std::string_view interface_name() const noexcept { return interface.data(); }
  /// Sets the interface name; false (and unchanged) when longer than 16 characters.
  bool set_interface(std::string_view name) noexcept;
};

/// Why a line was rejected: a column (1-based) and a fixed message (no allocation).
struct LineError {
  std::size_t column = 0;
  const char* message = "";
};

/// Parses one line (without its line break; a trailing `\r` is ignored). Allocation-free.
bool parse_candump_line(std::string_view line, LogRecord* out, LineError* error) noexcept;

/// Appends the log-file form of `r` (no line break). Without an interface, "can0" is written.
void append_candump_line(const LogRecord& r, std::string* out);
std::string format_candump_line(const LogRecord& r);

struct CandumpLog {
  std::vector<LogRecord> records;
  std::vector<std::size_t> record_lines;  ///< 1-based line of each record
  std::vector<TextError> errors;          ///< one per rejected line; the others are kept
};

/// Reads every line of a log; bad lines are reported, not fatal.
CandumpLog parse_candump(std::string_view text);

}  // namespace fsd::can
