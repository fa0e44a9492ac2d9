// SPDX-License-Identifier: MIT
#pragma once
// Whether this test binary is the AddressSanitizer build (CI's `asan` preset).
// Long closed-loop tests drive a shorter scenario there: the sanitizer checks memory
// and undefined behaviour on the same code paths, while the figures (laps, DOO, lap-time
// ratios) are asserted over the full scenario by the release suite. A sanitized run is
// 3-5x slower; driving every 10-lap scenario under it took most of CI's hour.
namespace fsd::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif

/// `full` in the release suite, `sanitized` under AddressSanitizer.
constexpr int full_or_sanitized(int full, int sanitized) noexcept { return kSanitizerBuild ? sanitized : full; }

}  // namespace fsd::testing
