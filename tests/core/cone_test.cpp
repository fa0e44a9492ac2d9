// SPDX-License-Identifier: MIT
#include "fsd/core/cone.hpp"

#include <gtest/gtest.h>

namespace {

using fsd::ColorBelief;
using fsd::ConeColor;

TEST(ConeColor, NamesRoundTripAndUnknownNamesAreRejected) {
  for (ConeColor c : fsd::kAllConeColors) EXPECT_EQ(fsd::parse_cone_color(fsd::to_string(c)), c);
  EXPECT_FALSE(fsd::parse_cone_color("purple").has_value());
  EXPECT_FALSE(fsd::parse_cone_color("").has_value());
  EXPECT_EQ(fsd::to_string(static_cast<ConeColor>(42)), "invalid");
}

TEST(ColorBelief, AccumulatesEvidence) {
  ColorBelief b;
  EXPECT_EQ(b.most_likely(), ConeColor::unknown);
  EXPECT_FLOAT_EQ(b.probability(ConeColor::blue), 0.2f);
  b.add(ConeColor::blue);
  b.add(ConeColor::yellow);
  b.add(ConeColor::blue);
  EXPECT_EQ(b.most_likely(), ConeColor::blue);
  EXPECT_FLOAT_EQ(b.probability(ConeColor::blue), 2.0f / 3.0f);
  b.add({0.0f, 0.9f, 0.05f, 0.05f, 0.0f});
  b.add({0.0f, 0.9f, 0.05f, 0.05f, 0.0f});
  EXPECT_EQ(b.most_likely(), ConeColor::yellow);  // 2.8 > 2.0
  EXPECT_NEAR(b.total(), 5.0f, 1e-6f);
}

}  // namespace
