// SPDX-License-Identifier: MIT
#include "fsd/ebs/fault.hpp"

#include <gtest/gtest.h>

#include <set>

namespace fsd::ebs {
namespace {

TEST(EbsFault, NamesRoundTripForEveryFault) {
  const auto all = all_single_faults(true);
  EXPECT_EQ(all.size(), 68u);  // 34 modes per circuit (paper table, sensors x3)
  std::set<std::string> names;
  for (const Fault& f : all) {
    const std::string s = to_string(f);
    names.insert(s);
    auto back = parse_fault(s);
    ASSERT_TRUE(back) << s;
    EXPECT_EQ(*back, f) << s;
  }
  EXPECT_EQ(names.size(), all.size());
  EXPECT_EQ(all_single_faults(false).size(), 60u);
}

TEST(EbsFault, ParsesTheIssueExample) {
  auto f = parse_fault("rear.regulator:too_high");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->circuit, CircuitId::rear);
  EXPECT_EQ(f->part, Part::regulator);
  EXPECT_EQ(f->mode, FaultMode::too_high);
}

TEST(EbsFault, UnknownNamesListTheValidOnes) {
  auto c = parse_fault("middle.regulator:too_high");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message().find("front, rear"), std::string::npos);
  auto p = parse_fault("rear.compressor:too_high");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message().find("unknown component 'compressor'"), std::string::npos);
  EXPECT_NE(p.error().message().find("electric_valve"), std::string::npos);
  auto m = parse_fault("rear.regulator:blocked");  // a connection mode, not a regulator one
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message().find("no_regulation, too_high, too_low, low_flow_rate"),
            std::string::npos);
  EXPECT_FALSE(parse_fault("garbage"));
  EXPECT_FALSE(parse_fault(""));
}

TEST(EbsFault, FaultSetsRejectDuplicatesAndInapplicableModes) {
  FaultSet s;
  EXPECT_TRUE(s.add({CircuitId::front, Part::regulator, FaultMode::too_low}));
  EXPECT_FALSE(s.add({CircuitId::front, Part::regulator, FaultMode::too_high}));  // same part
  EXPECT_FALSE(s.add({CircuitId::rear, Part::regulator, FaultMode::blocked}));   // inapplicable
  EXPECT_FALSE(s.add({CircuitId::rear, Part::regulator, FaultMode::none}));
  EXPECT_FALSE(s.add({static_cast<CircuitId>(7), Part::regulator, FaultMode::too_low}));
  EXPECT_TRUE(s.add({CircuitId::rear, Part::regulator, FaultMode::too_high}));
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(to_string(s), "front.regulator:too_low+rear.regulator:too_high");
  auto parsed = parse_fault_set("front.regulator:too_low, rear.regulator:too_high");
  ASSERT_TRUE(parsed);
  EXPECT_EQ(to_string(*parsed), to_string(s));
  EXPECT_FALSE(parse_fault_set("front.regulator:too_low,front.regulator:too_high"));
  EXPECT_TRUE(parse_fault_set("nominal")->empty());
  EXPECT_EQ(to_string(static_cast<FaultMode>(200)), "unknown_fault_mode");
  EXPECT_TRUE(modes_of(static_cast<Part>(200)).empty());
}

// Closed form: with m_i modes on component i and M = sum m_i, the number of fault sets
// on distinct components is the elementary symmetric polynomial e_k(m).
TEST(EbsFault, EnumerationCountsMatchElementarySymmetricPolynomials) {
  for (bool fitted : {true, false}) {
    double M = 0, S2 = 0, S3 = 0;
    for (int c = 0; c < kNumCircuits; ++c)
      for (int p = 0; p < kNumParts; ++p) {
        if (!fitted && static_cast<Part>(p) == Part::tank_sensor) continue;
        const double m = static_cast<double>(modes_of(static_cast<Part>(p)).size());
        M += m;
        S2 += m * m;
        S3 += m * m * m;
      }
    const double e2 = (M * M - S2) / 2.0;
    const double e3 = (M * M * M - 3.0 * M * S2 + 2.0 * S3) / 6.0;
    EXPECT_EQ(static_cast<double>(enumerate_fault_sets(1, fitted).size()), M);
    EXPECT_EQ(static_cast<double>(enumerate_fault_sets(2, fitted).size()), e2);
    EXPECT_EQ(static_cast<double>(enumerate_fault_sets(3, fitted).size()), e3);
  }
  EXPECT_EQ(enumerate_fault_sets(2).size(), 2186u);
  EXPECT_EQ(enumerate_fault_sets(3).size(), 44160u);
  // No set repeats a component.
  for (const FaultSet& s : enumerate_fault_sets(2)) EXPECT_NE(to_string(s[0]), to_string(s[1]));
}

}  // namespace
}  // namespace fsd::ebs
