// SPDX-License-Identifier: MIT
// libFuzzer target for the candump reader: every line parses into a valid frame that the
// writer round-trips, or is rejected with a column on the line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fsd/can/candump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const fsd::can::CandumpLog log = fsd::can::parse_candump(text);
  if (log.records.size() != log.record_lines.size()) std::abort();
  for (const auto& r : log.records) {
    if (!fsd::can::is_valid(r.frame)) std::abort();
    fsd::can::LogRecord back;
    fsd::can::LineError e;
    if (!fsd::can::parse_candump_line(fsd::can::format_candump_line(r), &back, &e)) std::abort();
    if (!(back.frame == r.frame)) std::abort();
  }
  for (const auto& e : log.errors)
    if (e.line == 0 || e.column == 0) std::abort();
  return 0;
}
