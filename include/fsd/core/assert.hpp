// SPDX-License-Identifier: MIT
#pragma once
// FSD_ASSERT: for programmer errors (broken preconditions), never for bad input.
// Bad input is reported through fsd::Status / fsd::Expected instead.
#include <cstdio>
#include <cstdlib>

namespace fsd::detail {
[[noreturn]] inline void assert_fail(const char* expr, const char* msg, const char* file,
                                     int line) noexcept {
  std::fprintf(stderr, "%s:%d: FSD_ASSERT(%s) failed: %s\n", file, line, expr, msg);
  std::abort();
}
}  // namespace fsd::detail

// Kept on in release builds: the checks guard invariants whose violation would
// otherwise silently corrupt estimator or planner state on the car.
#ifndef FSD_DISABLE_ASSERTS
#define FSD_ASSERT(cond, msg) \
  ((cond) ? static_cast<void>(0) : ::fsd::detail::assert_fail(#cond, msg, __FILE__, __LINE__))
#else
#define FSD_ASSERT(cond, msg) static_cast<void>(0)
#endif
