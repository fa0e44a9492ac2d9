// SPDX-License-Identifier: MIT
// libFuzzer target for fsd-car's configuration loader (YAML text -> FsdCarConfig, every
// module's valid() and the cross-checks): any text is a configuration or an error that
// names the file; a configuration that loads can be summarised (fsd-car --check-config).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fsd/car/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view yaml(reinterpret_cast<const char*>(data), size);
  auto config = fsd::car::parse_config(yaml, "fuzz.yaml");
  if (!config) {
    if (config.error().message().rfind("fuzz.yaml", 0) != 0) std::abort();
    return 0;
  }
  (void)fsd::car::summary(*config);
  return 0;
}
