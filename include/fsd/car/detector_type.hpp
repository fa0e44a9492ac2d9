// SPDX-License-Identifier: MIT
#pragma once
// The car's camera cone detectors: the colour detector (vision::ColourConeDetector) or
// the trained CenterNet (vision::CenterNetDetector). fsd-car's config chooses one, and a
// recording's record.yaml names the one it ran so that the replay runs the same.
#include <optional>
#include <string_view>

namespace fsd::car {

enum class DetectorType : unsigned char { colour, centernet };

/// "colour" or "centernet", the names the config and record.yaml use.
constexpr std::string_view to_string(DetectorType d) noexcept {
  return d == DetectorType::centernet ? "centernet" : "colour";
}
/// The detector named `name`; none for any other text.
constexpr std::optional<DetectorType> parse_detector_type(std::string_view name) noexcept {
  if (name == "colour") return DetectorType::colour;
  if (name == "centernet") return DetectorType::centernet;
  return std::nullopt;
}

}  // namespace fsd::car
