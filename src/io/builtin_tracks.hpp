// SPDX-License-Identifier: MIT
#pragma once
// Track files compiled into the library (generated from data/tracks at configure time).
#include <span>
#include <string_view>

namespace fsd::io::detail {
struct BuiltinTrack {
  std::string_view name;
  std::string_view content;
};
std::span<const BuiltinTrack> builtin_tracks();
}  // namespace fsd::io::detail
