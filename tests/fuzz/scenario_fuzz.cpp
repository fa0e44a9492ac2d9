// SPDX-License-Identifier: MIT
// libFuzzer target for the simulator's set-up: a track any reader accepts becomes a
// scenario for every discipline, or a clear error; nothing crashes, runs away or
// allocates without bound (libFuzzer's -timeout and -rss_limit_mb catch both).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fsd/io/track_io.hpp"
#include "fsd/sim/scenario.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fsd::fuzz::TrackInput in = fsd::fuzz::split_track_input(data, size);
  auto track = fsd::io::parse_track(in.content, "fuzz.track", in.companion, "fuzz_center_line.csv");
  if (!track) return 0;
  const fsd::VehicleParams vehicle{};
  for (fsd::sim::Discipline d : {fsd::sim::Discipline::trackdrive, fsd::sim::Discipline::autocross,
                                 fsd::sim::Discipline::acceleration, fsd::sim::Discipline::skidpad}) {
    auto sc = fsd::sim::make_scenario(*track, d, vehicle);
    if (!sc) {
      if (sc.error().message().empty()) std::abort();  // an error says why
      continue;
    }
    if (!sc->path || sc->path->size() == 0 || sc->profile.speed_mps.size() != sc->path->size()) std::abort();
    if (sc->timing.empty()) std::abort();
  }
  return 0;
}
