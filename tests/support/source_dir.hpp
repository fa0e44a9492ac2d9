// SPDX-License-Identifier: MIT
#pragma once
// The repository's source folder for tests (data files, corpora, shipped configs).
// Defined in source_dir.cpp, the one file compiled with the path, so the compiler cache
// can share every other test object between checkouts in different folders.
namespace fsd::testing {
const char* source_dir() noexcept;
}  // namespace fsd::testing
