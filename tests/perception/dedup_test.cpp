// SPDX-License-Identifier: MIT
#include "fsd/perception/dedup.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.hpp"

namespace fsd::perception {
namespace {

TEST(Dedup, MergesCrossCameraDuplicatesOnly) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.1);
  std::vector<ConeMeasurement> in;
  // 10 cones along a line; cones 4..6 are in the overlap, seen by both cameras.
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector2d truth(5.0 + i, (i % 2 ? 1.5 : -1.5));
    const ConeColor c = i % 2 ? ConeColor::blue : ConeColor::yellow;
    const Eigen::Matrix2d P = Eigen::Vector2d(0.01, 0.01 * (1 + i)).asDiagonal();
    if (i <= 6) in.push_back({truth + Eigen::Vector2d(n(rng), n(rng)) * 0.5, P, c, 0, 1});
    if (i >= 4) in.push_back({truth + Eigen::Vector2d(n(rng), n(rng)) * 0.5, 2.0 * P, c, 1, 1});
  }
  ConeDeduplicator dedup;
  std::vector<ConeMeasurement> out;
  out.reserve(in.size());
  fsd::testing::AllocationCounter counter;
  ASSERT_TRUE(dedup.deduplicate(in, out).ok());
  EXPECT_EQ(counter.count(), 0u);
  ASSERT_EQ(out.size(), 10u);
  int merged = 0;
  for (const ConeMeasurement& m : out) {
    if (m.merged == 2) {
      ++merged;
      // Fused covariance of P and 2P is 2/3 P.
      EXPECT_NEAR(m.covariance(0, 0), 0.01 * 2.0 / 3.0, 1e-9);
    }
  }
  EXPECT_EQ(merged, 3);
}

TEST(Dedup, FusionIsTheInformationWeightedMean) {
  const ConeMeasurement a{{10.0, 0.0}, Eigen::Matrix2d::Identity() * 0.04, ConeColor::blue, 0, 1};
  const ConeMeasurement b{{10.3, 0.0}, Eigen::Matrix2d::Identity() * 0.12, ConeColor::blue, 1, 1};
  const ConeMeasurement f = ConeDeduplicator::fuse(a, b);
  EXPECT_NEAR(f.position.x(), (10.0 / 0.04 + 10.3 / 0.12) / (1 / 0.04 + 1 / 0.12), 1e-12);
  EXPECT_NEAR(f.covariance(0, 0), 1.0 / (1 / 0.04 + 1 / 0.12), 1e-12);
  EXPECT_EQ(f.merged, 2);
}

TEST(Dedup, SameCameraDifferentColourAndFarPairsStaySeparate) {
  const Eigen::Matrix2d P = Eigen::Matrix2d::Identity() * 0.01;
  std::vector<ConeMeasurement> in{{{5.0, 1.0}, P, ConeColor::blue, 0, 1},
                                  {{5.05, 1.0}, P, ConeColor::blue, 0, 1},     // same camera
                                  {{5.0, 1.02}, P, ConeColor::yellow, 1, 1},   // other colour
                                  {{6.0, 1.0}, P, ConeColor::blue, 1, 1}};     // 7 sigma away
  ConeDeduplicator dedup;
  std::vector<ConeMeasurement> out;
  ASSERT_TRUE(dedup.deduplicate(in, out).ok());
  EXPECT_EQ(out.size(), 4u);
}

TEST(Dedup, BadMeasurementsAreDroppedWithAStatus) {
  std::vector<ConeMeasurement> in{{{NAN, 1.0}, Eigen::Matrix2d::Identity(), ConeColor::blue, 0, 1},
                                  {{5.0, 1.0}, -Eigen::Matrix2d::Identity(), ConeColor::blue, 1, 1},
                                  {{5.0, 1.0}, Eigen::Matrix2d::Identity(), ConeColor::blue, 1, 1}};
  ConeDeduplicator dedup;
  std::vector<ConeMeasurement> out;
  const Status s = dedup.deduplicate(in, out);
  EXPECT_EQ(s.code(), StatusCode::invalid_argument);
  EXPECT_EQ(out.size(), 1u);
  DedupOptions bad;
  bad.gate_chi2 = 0.0;
  const auto refused = ConeDeduplicator::create(bad);  // at construction, naming the field
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("gate_chi2"), std::string::npos) << refused.error().message();
}

}  // namespace
}  // namespace fsd::perception
