// SPDX-License-Identifier: MIT
#pragma once
// The 64-bit FNV-1a hash that identifies a case's inputs. A stored result is reused only
// when its hash equals the case's: the same simulator binary, track, profile and flags
// (collisions are not a concern for this, only determinism and speed).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "fsd/core/status.hpp"

namespace fsd::campaign {

class Fnv1a64 {
 public:
  Fnv1a64& add(std::string_view bytes) noexcept {
    for (unsigned char c : bytes) {
      h_ ^= c;
      h_ *= kPrime;
    }
    return *this;
  }
  /// A field: its bytes and a terminator, so ("ab","c") and ("a","bc") differ.
  Fnv1a64& field(std::string_view bytes) noexcept { return add(bytes).add(std::string_view("\0", 1)); }
  std::uint64_t value() const noexcept { return h_; }
  /// 16 lower-case hex digits.
  std::string hex() const;

 private:
  static constexpr std::uint64_t kOffset = 14695981039346656037ull, kPrime = 1099511628211ull;
  std::uint64_t h_ = kOffset;
};

/// The hash of a file's content, as 16 hex digits.
Expected<std::string> file_hash(const std::filesystem::path& path);

}  // namespace fsd::campaign
