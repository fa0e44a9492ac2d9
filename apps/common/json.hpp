// SPDX-License-Identifier: MIT
#pragma once
// The apps' machine-readable output: nlohmann-json documents, keys in insertion order
// (users diff the files, and the order groups related figures).
#include <string>

#include <nlohmann/json.hpp>

namespace fsd::app {

using Json = nlohmann::ordered_json;

/// One line of JSON. nlohmann escapes the strings and prints each number as the shortest
/// text that reads back to the same value; NaN and infinities (JSON has none) become
/// null. Bytes that are not UTF-8 (a file name, say) become U+FFFD instead of throwing.
inline std::string json_text(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace fsd::app
