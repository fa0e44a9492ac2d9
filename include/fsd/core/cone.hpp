// SPDX-License-Identifier: MIT
#pragma once
// Cones: position, uncertainty, colour class and the accumulated colour belief.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace fsd {

enum class ConeColor : unsigned char { blue = 0, yellow, orange_small, orange_big, unknown };
inline constexpr std::size_t kConeColorCount = 5;
inline constexpr std::array<ConeColor, kConeColorCount> kAllConeColors{
    ConeColor::blue, ConeColor::yellow, ConeColor::orange_small, ConeColor::orange_big,
    ConeColor::unknown};

constexpr std::string_view to_string(ConeColor c) noexcept {
  switch (c) {
    case ConeColor::blue: return "blue";
    case ConeColor::yellow: return "yellow";
    case ConeColor::orange_small: return "orange_small";
    case ConeColor::orange_big: return "orange_big";
    case ConeColor::unknown: return "unknown";
  }
  return "invalid";
}

/// Parses the canonical names printed by to_string(); nullopt for anything else.
constexpr std::optional<ConeColor> parse_cone_color(std::string_view s) noexcept {
  for (ConeColor c : kAllConeColors) {
    if (to_string(c) == s) return c;
  }
  return std::nullopt;
}

/// Sum of colour evidence over observations (the paper's SLAM adds up the
/// classifier outputs of every association). Belief in class i = mass[i] / total.
struct ColorBelief {
  std::array<float, kConeColorCount> mass{};

  void add(ConeColor c, float weight = 1.0f) noexcept {
    mass[static_cast<std::size_t>(c)] += weight;
  }
  /// Adds a full probability vector from a classifier.
  void add(const std::array<float, kConeColorCount>& probabilities) noexcept {
    for (std::size_t i = 0; i < kConeColorCount; ++i) mass[i] += probabilities[i];
  }
  float total() const noexcept {
    float t = 0.0f;
    for (float m : mass) t += m;
    return t;
  }
  float probability(ConeColor c) const noexcept {
    const float t = total();
    return t > 0.0f ? mass[static_cast<std::size_t>(c)] / t : 1.0f / kConeColorCount;
  }
  /// Most likely class; unknown when there is no evidence. Ties go to the lower index.
  ConeColor most_likely() const noexcept {
    if (total() <= 0.0f) return ConeColor::unknown;
    std::size_t best = 0;
    for (std::size_t i = 1; i < kConeColorCount; ++i)
      if (mass[i] > mass[best]) best = i;
    return static_cast<ConeColor>(best);
  }
};

template <typename T>
struct Cone {
  Eigen::Matrix<T, 2, 1> position = Eigen::Matrix<T, 2, 1>::Zero();
  Eigen::Matrix<T, 2, 2> covariance = Eigen::Matrix<T, 2, 2>::Zero();
  ConeColor color = ConeColor::unknown;
  ColorBelief belief{};
};

using Coned = Cone<double>;
using Conef = Cone<float>;

}  // namespace fsd
