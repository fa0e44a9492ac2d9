// SPDX-License-Identifier: MIT
// libFuzzer target for the DBC parser, strict and lenient: any input parses or fails with
// a position; whatever parses, strict or lenient, decodes every message from any frame
// without reading outside it (ASan checks), and encodes a frame the transports accept.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"

namespace {

void check_database(const fsd::can::Database& db) {
  fsd::can::Frame f;
  for (std::size_t k = 0; k < f.data.size(); ++k) f.data[k] = static_cast<std::uint8_t>(k * 37);
  std::vector<fsd::can::SignalValue> out;
  for (const auto& w : db.warnings)
    if (w.line == 0 || w.column == 0) std::abort();
  for (const auto& m : db.messages) {
    f.id = m.id;
    f.extended = m.extended;
    for (std::uint8_t len : {m.length, std::uint8_t{64}}) {  // the message's length, and the longest frame
      f.length = len;
      if (!fsd::can::decode_message(m, f, &out).ok()) std::abort();
      for (const auto& v : out)
        if (!fsd::can::signal_fits(m.signals[static_cast<std::size_t>(v.signal)], len)) std::abort();
    }
    auto encoded = fsd::can::encode_message(m, {});  // every signal raw 0
    if (encoded && !fsd::can::is_valid(*encoded)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (bool lenient : {false, true}) {
    fsd::can::TextError err;
    auto db = fsd::can::parse_dbc(text, "fuzz.dbc", &err, fsd::can::DbcOptions{.lenient = lenient});
    if (!db) {
      if (err.line == 0 || err.column == 0) std::abort();
      continue;
    }
    check_database(*db);
  }
  return 0;
}
