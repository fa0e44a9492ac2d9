// SPDX-License-Identifier: MIT
// Decodes a candump log (`candump -L` format) with a DBC and prints every signal with
// its unit or value name. drive.log holds frames whose values were worked out by hand
// (see the README beside it), one frame of an id the DBC does not know, one frame too
// short for its message and one malformed line: each is reported, none stops the decode.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fsd/can.hpp"

namespace can = fsd::can;

int main(int argc, char** argv) {
  const std::string dbc_path = argc > 2 ? argv[1] : "vehicle.dbc";
  const std::string log_path = argc > 2 ? argv[2] : "drive.log";
  const auto db = can::read_dbc_file(dbc_path);
  if (!db) {
    std::fprintf(stderr, "%s\n", db.error().message().c_str());
    return 2;
  }
  std::ifstream in(log_path);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", log_path.c_str());
    return 2;
  }
  std::stringstream text;
  text << in.rdbuf();
  const can::CandumpLog log = can::parse_candump(text.str());
  for (const fsd::can::TextError& e : log.errors) std::printf("%s\n", e.to_string(log_path).c_str());

  std::size_t decoded = 0, unknown = 0, failed = 0;
  double vx_max = -std::numeric_limits<double>::infinity(), ax_min = std::numeric_limits<double>::infinity();
  std::string as_state;
  std::vector<can::SignalValue> values;
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    const can::Frame& f = log.records[i].frame;
    const can::Message* m = db->find_message(f.id, f.extended);
    if (!m) {
      std::printf("%s:%zu: id 0x%X is not in the DBC\n", log_path.c_str(), log.record_lines[i], f.id);
      ++unknown;
      continue;
    }
    if (const fsd::Status s = can::decode_message(*m, f, &values); !s.ok()) {
      std::printf("%s:%zu: %s: %s\n", log_path.c_str(), log.record_lines[i], m->name.c_str(), s.to_string().c_str());
      ++failed;
      continue;
    }
    ++decoded;
    std::printf("%-16s", m->name.c_str());
    for (const can::SignalValue& v : values) {
      const can::Signal& s = m->signals[static_cast<std::size_t>(v.signal)];
      const std::string_view name = can::value_name(s, v.raw);
      if (!name.empty()) std::printf("  %s=%.*s", s.name.c_str(), static_cast<int>(name.size()), name.data());
      else std::printf("  %s=%g %s", s.name.c_str(), v.physical, s.unit.c_str());
      if (s.name == "GSS_Vx") vx_max = std::max(vx_max, v.physical);
      if (s.name == "IMU_Ax") ax_min = std::min(ax_min, v.physical);
      if (s.name == "AS_State") as_state = name;
    }
    std::printf("\n");
  }
  std::printf("result records %zu\nresult parse_errors %zu\nresult decoded %zu\n", log.records.size(),
              log.errors.size(), decoded);
  std::printf("result unknown_ids %zu\nresult short_frames %zu\n", unknown, failed);
  std::printf("result gss_vx_max_mps %.2f\nresult imu_ax_min_mps2 %.3f\nresult as_state_driving %d\n", vx_max,
              ax_min, as_state == "driving" ? 1 : 0);
  return 0;
}
