// SPDX-License-Identifier: MIT
// libFuzzer target for the track readers (every format, through fsd::io::parse_track):
// any input is a track or an error that names the source; a track that was read has
// finite geometry and survives fsd's own writer and reader.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fsd/io/track_io.hpp"
#include "fuzz_input.hpp"

namespace {

bool finite_geometry(const fsd::Track& t) {
  for (const auto& cones : t.cones)
    for (const auto& c : cones)
      if (!c.position.allFinite()) return false;
  return std::isfinite(t.start.x) && std::isfinite(t.start.y) && std::isfinite(t.start.yaw);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fsd::fuzz::TrackInput in = fsd::fuzz::split_track_input(data, size);
  auto track = fsd::io::parse_track(in.content, "fuzz.track", in.companion, "fuzz_center_line.csv");
  if (!track) {
    if (track.error().message().rfind("fuzz.track", 0) != 0 &&
        track.error().message().rfind("fuzz_center_line.csv", 0) != 0)
      std::abort();  // every error names the file it is about
    return 0;
  }
  if (!finite_geometry(*track)) std::abort();
  const auto written = fsd::io::format_track(*track);
  if (!written) std::abort();  // the writer refuses only what the reader refuses
  auto back = fsd::io::parse_track(*written, "written.track");
  if (!back) std::abort();  // fsd reads back what it writes
  if (back->cone_count() != track->cone_count()) std::abort();
  return 0;
}
