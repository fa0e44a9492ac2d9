// SPDX-License-Identifier: MIT
#include "fsd/core/status.hpp"

#include <gtest/gtest.h>

namespace {

fsd::Expected<int> parse_positive(int v) {
  if (v <= 0) return fsd::Status(fsd::StatusCode::invalid_argument, "value must be > 0");
  return v;
}

TEST(Expected, CarriesValueOrError) {
  auto ok = parse_positive(3);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 3);
  auto bad = parse_positive(-1);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code(), fsd::StatusCode::invalid_argument);
  EXPECT_EQ(bad.error().to_string(), "invalid_argument: value must be > 0");
}

TEST(Status, DefaultIsOk) {
  fsd::Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.to_string(), "ok");
  EXPECT_EQ(fsd::to_string(static_cast<fsd::StatusCode>(99)), "unknown_status_code");
}

TEST(AssertDeathTest, AbortsWithMessage) {
  EXPECT_DEATH(FSD_ASSERT(1 + 1 == 3, "arithmetic is broken"), "arithmetic is broken");
  auto bad = parse_positive(0);
  EXPECT_DEATH((void)bad.value(), "value\\(\\) on an error");
}

}  // namespace
