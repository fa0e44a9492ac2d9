// SPDX-License-Identifier: MIT
#include "source_dir.hpp"

namespace fsd::testing {
const char* source_dir() noexcept { return FSD_SOURCE_DIR; }
}  // namespace fsd::testing
