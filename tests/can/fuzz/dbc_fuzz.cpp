// libFuzzer target for the DBC parser: any input parses or fails with a position, and
// whatever parses can be decoded. Run: fsd_can_fuzz_dbc -max_total_time=60 data/can
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fsd::can::TextError err;
  auto db = fsd::can::parse_dbc(text, "fuzz.dbc", &err);
  if (!db) {
    if (err.line == 0 || err.column == 0) std::abort();
    return 0;
  }
  fsd::can::Frame f;
  for (std::size_t k = 0; k < f.data.size(); ++k) f.data[k] = static_cast<std::uint8_t>(k * 37);
  std::vector<fsd::can::SignalValue> out;
  for (const auto& m : db->messages) {
    f.length = m.length;
    if (!fsd::can::decode_message(m, f, &out).ok()) std::abort();
  }
  return 0;
}
