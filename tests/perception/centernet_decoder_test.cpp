// SPDX-License-Identifier: MIT
#include "fsd/perception/centernet_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"

namespace fsd::perception {
namespace {

/// Synthetic CenterNet outputs (stride 4, 4 classes, 7 keypoints) with Gaussian peaks.
struct Heads {
  int C = 4, H = 48, W = 64, K = 7;
  std::vector<float> heat, size, offset, kps;
  Heads()
      : heat(static_cast<std::size_t>(C * H * W), 0.0f), size(static_cast<std::size_t>(2 * H * W), 0.0f),
        offset(static_cast<std::size_t>(2 * H * W), 0.0f), kps(static_cast<std::size_t>(2 * K * H * W), 0.0f) {}
  float& at(std::vector<float>& t, int c, int y, int x) {
    return t[(static_cast<std::size_t>(c) * H + static_cast<std::size_t>(y)) * W + static_cast<std::size_t>(x)];
  }
  void add_peak(int cls, int x, int y, float peak, float ox, float oy, float w, float h) {
    for (int yy = 0; yy < H; ++yy)
      for (int xx = 0; xx < W; ++xx) {
        const float g = peak * std::exp(-static_cast<float>((xx - x) * (xx - x) + (yy - y) * (yy - y)) / 4.0f);
        at(heat, cls, yy, xx) = std::max(at(heat, cls, yy, xx), g);
        // The other classes get a fraction, like a real classifier's uncertainty.
        for (int c = 0; c < C; ++c)
          if (c != cls) at(heat, c, yy, xx) = std::max(at(heat, c, yy, xx), 0.1f * g);
      }
    at(offset, 0, y, x) = ox;
    at(offset, 1, y, x) = oy;
    at(size, 0, y, x) = w;
    at(size, 1, y, x) = h;
    for (int k = 0; k < K; ++k) {
      at(kps, 2 * k, y, x) = static_cast<float>(k) - 3.0f;
      at(kps, 2 * k + 1, y, x) = -static_cast<float>(k);
    }
  }
  CenterNetHeads view() const {
    return {{heat.data(), C, H, W}, {size.data(), 2, H, W}, {offset.data(), 2, H, W}, {kps.data(), 2 * K, H, W}};
  }
};

TEST(CenterNetDecoder, DecodesKnownPeaks) {
  Heads h;
  h.add_peak(0, 10, 20, 0.9f, 0.25f, 0.5f, 6.0f, 10.0f);
  h.add_peak(1, 40, 30, 0.7f, 0.75f, 0.0f, 3.0f, 5.0f);
  h.add_peak(3, 55, 5, 0.5f, 0.0f, 0.25f, 8.0f, 14.0f);
  h.add_peak(2, 30, 40, 0.2f, 0.0f, 0.0f, 2.0f, 2.0f);  // below the threshold
  CenterNetDecoder dec;
  std::vector<Detection> out;
  out.reserve(100);
  fsd::testing::AllocationCounter counter;
  ASSERT_TRUE(dec.decode(h.view(), out).ok());
  EXPECT_EQ(counter.count(), 0u);
  ASSERT_EQ(out.size(), 3u);
  // Sorted by score.
  const Detection& a = out[0];
  EXPECT_FLOAT_EQ(a.score, 0.9f);
  EXPECT_EQ(a.colour(), ConeColor::blue);
  EXPECT_NEAR(a.colour_scores[1], 0.09f, 1e-6);
  EXPECT_DOUBLE_EQ(a.box.center().x(), 4.0 * 10.25);
  EXPECT_DOUBLE_EQ(a.box.center().y(), 4.0 * 20.5);
  EXPECT_DOUBLE_EQ(a.box.width(), 24.0);
  EXPECT_DOUBLE_EQ(a.box.height(), 40.0);
  ASSERT_EQ(a.valid_keypoints(), 7u);
  EXPECT_DOUBLE_EQ(a.keypoints[6].x(), 4.0 * (10 + 3));
  EXPECT_DOUBLE_EQ(a.keypoints[6].y(), 4.0 * (20 - 6));
  EXPECT_EQ(out[1].colour(), ConeColor::yellow);
  EXPECT_DOUBLE_EQ(out[1].box.center().x(), 4.0 * 40.75);
  EXPECT_EQ(out[2].colour(), ConeColor::orange_big);
}

TEST(CenterNetDecoder, LogitsThresholdAndTopK) {
  Heads h;
  for (int i = 0; i < 6; ++i) h.add_peak(0, 5 + 10 * i, 10, 0.4f + 0.1f * static_cast<float>(i), 0, 0, 2, 3);
  for (float& v : h.heat) v = std::log(std::max(v, 1e-6f) / (1.0f - std::min(v, 0.999f)));  // to logits
  CenterNetOptions o;
  o.heatmap_is_logit = true;
  o.max_detections = 4;
  CenterNetDecoder dec = CenterNetDecoder::create(o).value();
  std::vector<Detection> out;
  ASSERT_TRUE(dec.decode(h.view(), out).ok());
  ASSERT_EQ(out.size(), 4u);
  EXPECT_NEAR(out[0].score, 0.9f, 1e-4);
  EXPECT_NEAR(out[3].score, 0.6f, 1e-4);
}

TEST(CenterNetDecoder, BadTensorsGiveAStatus) {
  Heads h;
  h.add_peak(0, 10, 20, 0.9f, 0, 0, 6, 10);
  CenterNetDecoder dec;
  std::vector<Detection> out;
  CenterNetHeads v = h.view();
  v.heatmap.data = nullptr;
  EXPECT_EQ(dec.decode(v, out).code(), StatusCode::invalid_argument);
  v = h.view();
  v.size.width = 10;
  EXPECT_EQ(dec.decode(v, out).code(), StatusCode::invalid_argument);
  v = h.view();
  v.keypoints.channels = 13;
  EXPECT_EQ(dec.decode(v, out).code(), StatusCode::invalid_argument);
  // NaN scores and NaN / negative sizes produce no detections, no crash.
  h.at(h.size, 0, 20, 10) = NAN;
  h.at(h.heat, 1, 0, 0) = NAN;
  ASSERT_TRUE(dec.decode(h.view(), out).ok());
  EXPECT_TRUE(out.empty());
  CenterNetOptions bad;
  bad.stride = 0.0;
  const auto refused = CenterNetDecoder::create(bad);  // at construction, naming the field
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("stride"), std::string::npos) << refused.error().message();
}

}  // namespace
}  // namespace fsd::perception
