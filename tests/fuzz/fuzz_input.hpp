// SPDX-License-Identifier: MIT
#pragma once
// Splitting one fuzz input into a main file and an optional companion file (an EPFL
// centerline beside its cones): the bytes after the first NUL are the companion.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace fsd::fuzz {

struct TrackInput {
  std::string_view content;
  std::optional<std::string_view> companion;
};

inline TrackInput split_track_input(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  if (nul == std::string_view::npos) return {all, std::nullopt};
  return {all.substr(0, nul), all.substr(nul + 1)};
}

}  // namespace fsd::fuzz
