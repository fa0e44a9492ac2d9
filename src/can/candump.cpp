// SPDX-License-Identifier: MIT
#include "fsd/can/candump.hpp"

#include <cstdio>

namespace fsd::can {

bool LogRecord::set_interface(std::string_view name) noexcept {
  if (name.size() >= interface.size()) return false;
  interface.fill('\0');
  for (std::size_t i = 0; i < name.size(); ++i) interface[i] = name[i];
  return true;
}

namespace {

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
bool is_space(char c) noexcept { return c == ' ' || c == '\t'; }

// A cursor over one line that remembers where it failed.
struct Cursor {
  std::string_view s;
  std::size_t i = 0;
  LineError* err;

  bool done() const noexcept { return i >= s.size(); }
  char peek() const noexcept { return done() ? '\0' : s[i]; }
  void skip_space() noexcept {
    while (!done() && is_space(s[i])) ++i;
  }
  bool fail(const char* msg) noexcept { return fail_at(i, msg); }
  bool fail_at(std::size_t pos, const char* msg) noexcept {
    if (err) *err = {pos + 1, msg};
    return false;
  }
  std::string_view word() noexcept {
    const std::size_t b = i;
    while (!done() && !is_space(s[i])) ++i;
    return s.substr(b, i - b);
  }
};

bool parse_timestamp(Cursor& c, LogRecord* r) noexcept {
  ++c.i;  // '('
  std::int64_t sec = 0;
  std::size_t digits = 0;
  while (!c.done() && c.peek() >= '0' && c.peek() <= '9') {
    // Nanoseconds in an int64 reach year 2262; beyond is not a real log (found by fuzzing).
    if (++digits > 10) return c.fail("timestamp too large");
    sec = sec * 10 + (c.peek() - '0');
    ++c.i;
  }
  if (sec > 9000000000) return c.fail("timestamp too large");
  if (digits == 0) return c.fail("expected seconds in the timestamp");
  std::int64_t frac_ns = 0;
  if (c.peek() == '.') {
    ++c.i;
    std::int64_t scale = 100000000;
    std::size_t n = 0;
    while (!c.done() && c.peek() >= '0' && c.peek() <= '9') {
      if (++n > 9) return c.fail("more than 9 fraction digits in the timestamp");
      frac_ns += (c.peek() - '0') * scale;
      scale /= 10;
      ++c.i;
    }
    if (n == 0) return c.fail("expected fraction digits after '.'");
  }
  if (c.peek() != ')') return c.fail("expected ')' to close the timestamp");
  ++c.i;
  r->has_timestamp = true;
  r->time_ns = sec * 1000000000 + frac_ns;
  return true;
}

// Hex id of 1..8 digits; 8 digits (or a value above 0x7FF) is extended.
bool parse_id(Cursor& c, Frame* f, std::size_t end) noexcept {
  const std::size_t b = c.i;
  std::uint32_t id = 0;
  while (c.i < end) {
    const int v = hex_value(c.s[c.i]);
    if (v < 0) return c.fail("expected a hexadecimal CAN id");
    if (c.i - b >= 8) return c.fail("CAN id longer than 8 hex digits");
    id = (id << 4) | static_cast<std::uint32_t>(v);
    ++c.i;
  }
  const std::size_t n = c.i - b;
  if (n == 0) return c.fail("expected a hexadecimal CAN id");
  f->extended = n > 3 || id > kMaxStandardId;
  if (id > kMaxExtendedId) return c.fail_at(b, "CAN id above 0x1FFFFFFF (error frames are not supported)");
  f->id = id;
  return true;
}

bool parse_compact_data(Cursor& c, Frame* f, std::size_t max_len) noexcept {
  std::size_t n = 0;
  while (!c.done() && !is_space(c.peek()) && c.peek() != '_') {
    if (c.peek() == '.') {
      ++c.i;
      continue;
    }
    const int hi = hex_value(c.peek());
    if (hi < 0) return c.fail("expected hexadecimal data bytes");
    if (c.i + 1 >= c.s.size() || hex_value(c.s[c.i + 1]) < 0)
      return c.fail("odd number of hex digits in the data");
    if (n >= max_len) return c.fail(max_len == 8 ? "more than 8 data bytes (use ## for CAN FD)"
                                                 : "more than 64 data bytes");
    f->data[n++] = static_cast<std::uint8_t>(hi * 16 + hex_value(c.s[c.i + 1]));
    c.i += 2;
  }
  f->length = static_cast<std::uint8_t>(n);
  return true;
}

bool parse_log_frame(Cursor& c, Frame* f) noexcept {
  const std::size_t hash = c.s.find('#', c.i);
  const std::size_t word_end = [&] {
    std::size_t e = c.i;
    while (e < c.s.size() && !is_space(c.s[e])) ++e;
    return e;
  }();
  if (hash == std::string_view::npos || hash > word_end) return c.fail("expected ID#DATA");
  if (!parse_id(c, f, hash)) return false;
  ++c.i;  // '#'
  if (c.peek() == '#') {  // CAN FD
    ++c.i;
    const int flags = hex_value(c.peek());
    if (flags < 0) return c.fail("expected the CAN FD flags digit after ##");
    if (flags & ~0x7) return c.fail("unknown CAN FD flags (1 BRS, 2 ESI)");
    ++c.i;
    f->fd = true;
    f->brs = flags & 1;
    f->esi = flags & 2;
    const std::size_t data_at = c.i;
    if (!parse_compact_data(c, f, kMaxFdLength)) return false;
    if (!is_valid_fd_length(f->length)) return c.fail_at(data_at, "not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)");
    if (c.peek() == '_') return c.fail("a DLC suffix is only allowed on classic frames");
    return true;
  }
  if (c.peek() == 'R' || c.peek() == 'r') {
    ++c.i;
    f->rtr = true;
    if (!c.done() && !is_space(c.peek())) {
      const int dlc = hex_value(c.peek());
      if (dlc < 0 || dlc > 8) return c.fail("remote frame DLC must be 0..8");
      f->length = static_cast<std::uint8_t>(dlc);
      ++c.i;
    }
    return true;
  }
  if (!parse_compact_data(c, f, kMaxClassicLength)) return false;
  if (c.peek() == '_') {
    ++c.i;
    const int dlc = hex_value(c.peek());
    if (f->length != 8 || dlc < 9) return c.fail("a DLC suffix _9.._F needs 8 data bytes");
    f->raw_dlc = static_cast<std::uint8_t>(dlc);
    ++c.i;
  }
  return true;
}

// "123   [4]  DE AD BE EF" or "[4]  remote request".
bool parse_screen_frame(Cursor& c, Frame* f) noexcept {
  const std::size_t id_at = c.i;
  const std::string_view id = c.word();
  c.i = id_at;
  if (!parse_id(c, f, id_at + id.size())) return false;
  c.skip_space();
  if (c.peek() != '[') return c.fail("expected '[' and the data length");
  ++c.i;
  c.skip_space();
  std::size_t len = 0, digits = 0;
  while (c.peek() >= '0' && c.peek() <= '9') {
    len = len * 10 + static_cast<std::size_t>(c.peek() - '0');
    if (++digits > 2) return c.fail("data length too large");
    ++c.i;
  }
  if (digits == 0) return c.fail("expected the data length");
  if (c.peek() != ']') return c.fail("expected ']' after the data length");
  ++c.i;
  if (len > kMaxFdLength || !is_valid_fd_length(len)) return c.fail("not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)");
  c.skip_space();
  if (c.s.substr(c.i, 14) == "remote request") {
    if (len > 8) return c.fail("remote frames have at most 8 bytes");
    f->rtr = true;
    f->length = static_cast<std::uint8_t>(len);
    c.i += 14;
    return true;
  }
  f->fd = len > 8;  // FD frames of <= 8 bytes print like classic ones on screen
  for (std::size_t k = 0; k < len; ++k) {
    c.skip_space();
    if (c.done()) return c.fail("fewer data bytes than the length says");
    const int hi = hex_value(c.peek());
    const int lo = c.i + 1 < c.s.size() ? hex_value(c.s[c.i + 1]) : -1;
    if (hi < 0 || lo < 0 || (c.i + 2 < c.s.size() && !is_space(c.s[c.i + 2])))
      return c.fail("expected a data byte (two hex digits)");
    f->data[k] = static_cast<std::uint8_t>(hi * 16 + lo);
    c.i += 2;
  }
  f->length = static_cast<std::uint8_t>(len);
  return true;
}

}  // namespace

bool parse_candump_line(std::string_view line, LogRecord* out, LineError* error) noexcept {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  *out = LogRecord{};
  Cursor c{line, 0, error};
  c.skip_space();
  if (c.done()) return c.fail("empty line");
  if (c.peek() == '(') {
    if (!parse_timestamp(c, out)) return false;
    c.skip_space();
  }
  const std::size_t iface_at = c.i;
  const std::string_view iface = c.word();
  if (iface.empty()) return c.fail("expected the interface name");
  if (iface.find('#') != std::string_view::npos) return c.fail_at(iface_at, "expected the interface name before the frame");
  if (!out->set_interface(iface)) return c.fail_at(iface_at, "interface name longer than 16 characters");
  c.skip_space();
  if (c.done()) return c.fail("expected a frame after the interface");
  // candump -x adds "RX|TX <brs> <esi>" columns before the id.
  const std::string_view dir = c.s.substr(c.i, 3);
  if (dir == "RX " || dir == "TX " || dir == "RX\t" || dir == "TX\t") {
    c.i += 2;
    for (int k = 0; k < 2; ++k) {
      c.skip_space();
      const std::string_view flag = c.word();
      if (flag.size() != 1) return c.fail("expected a flag column ('-', 'B' or 'E')");
    }
    c.skip_space();
  }
  const std::size_t frame_at = c.i;
  const std::string_view w = c.word();
  c.i = frame_at;
  const bool ok = w.find('#') != std::string_view::npos ? parse_log_frame(c, &out->frame)
                                                        : parse_screen_frame(c, &out->frame);
  if (!ok) return false;
  c.skip_space();
  // can-utils writes an optional direction flag (R or T) after the frame in some versions.
  if (!c.done() && (c.peek() == 'R' || c.peek() == 'T') && c.i + 1 == c.s.size()) ++c.i;
  c.skip_space();
  if (!c.done()) return c.fail("unexpected text after the frame");
  return true;
}

void append_candump_line(const LogRecord& r, std::string* out) {
  char buf[64];
  if (r.has_timestamp) {
    const long long sec = r.time_ns / 1000000000;
    const long long frac = r.time_ns % 1000000000;
    if (frac % 1000 == 0) std::snprintf(buf, sizeof buf, "(%lld.%06lld) ", sec, frac / 1000);
    else std::snprintf(buf, sizeof buf, "(%lld.%09lld) ", sec, frac);
    *out += buf;
  }
  const std::string_view iface = r.interface_name();
  *out += iface.empty() ? std::string_view("can0") : iface;
  const Frame& f = r.frame;
  std::snprintf(buf, sizeof buf, f.extended ? " %08X#" : " %03X#", static_cast<unsigned>(f.id));
  *out += buf;
  static constexpr char kHex[] = "0123456789ABCDEF";
  if (f.fd) {
    *out += '#';
    *out += kHex[(f.brs ? 1 : 0) | (f.esi ? 2 : 0)];
  } else if (f.rtr) {
    *out += 'R';
    if (f.length > 0) *out += kHex[f.length & 0xF];
    return;
  }
  for (std::size_t k = 0; k < f.length; ++k) {
    *out += kHex[f.data[k] >> 4];
    *out += kHex[f.data[k] & 0xF];
  }
  if (!f.fd && f.raw_dlc >= 9) {
    *out += '_';
    *out += kHex[f.raw_dlc & 0xF];
  }
}

std::string format_candump_line(const LogRecord& r) {
  std::string s;
  append_candump_line(r, &s);
  return s;
}

CandumpLog parse_candump(std::string_view text) {
  CandumpLog log;
  std::size_t pos = 0, number = 0;
  LogRecord rec;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    ++number;
    pos = end + 1;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    LineError e;
    if (parse_candump_line(line, &rec, &e)) {
      log.records.push_back(rec);
      log.record_lines.push_back(number);
    } else {
      log.errors.push_back({number, e.column, e.message});
    }
  }
  return log;
}

}  // namespace fsd::can
