// SPDX-License-Identifier: MIT
#include "fsd/campaign/case_hash.hpp"

#include <cstdio>
#include <fstream>
#include <vector>

namespace fsd::campaign {

std::string Fnv1a64::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

Expected<std::string> file_hash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::not_found, path.string() + ": cannot open");
  Fnv1a64 h;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h.add(std::string_view(buf.data(), static_cast<std::size_t>(in.gcount())));
  }
  if (in.bad()) return Status(StatusCode::unavailable, path.string() + ": read error");
  return h.hex();
}

}  // namespace fsd::campaign
