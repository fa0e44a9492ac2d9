// SPDX-License-Identifier: MIT
// The car's cameras in the simulator (fsd-sim --perception camera with the stack): a
// rendered capture at FSG19's start pose comes back as a cone frame whose cones are the
// true cones in view, with the colour detector and with the trained net alike.
#include "fsd/closed_loop/rendered_car_cameras.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "fsd/io/data_files.hpp"
#include "fsd/io/track_io.hpp"

namespace {

using fsd::closed_loop::RenderedCarCameraOptions;
using fsd::closed_loop::RenderedCarCameras;

struct Matches {
  int cones = 0, near_a_true_cone = 0;
};

// Each reported cone (vehicle frame) against the nearest true cone (world frame).
Matches match(const fsd::Track& track, const fsd::Pose2d& pose, const std::vector<fsd::car::ConeFrameRecord>& frames,
              double radius_m) {
  Matches m;
  for (const auto& f : frames)
    for (const auto& c : f.cones) {
      const Eigen::Vector2d w = pose.transform(c.position_m);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& of_colour : track.cones)
        for (const auto& t : of_colour) best = std::min(best, (t.position - w).norm());
      ++m.cones;
      m.near_a_true_cone += best <= radius_m;
    }
  return m;
}

Matches one_capture(const RenderedCarCameraOptions& o, const char* detector) {
  const auto track = fsd::io::builtin_track("FSG19");
  EXPECT_TRUE(track.has_value());
  auto cams = RenderedCarCameras::create(*track, o, {});
  EXPECT_TRUE(cams.has_value()) << cams.error().message();
  if (!cams) return {};
  EXPECT_STREQ(cams->detector_name(), detector);
  EXPECT_TRUE(cams->capture(0.0, track->start).ok());
  std::vector<fsd::car::ConeFrameRecord> frames;
  EXPECT_TRUE(cams->poll(1'000'000'000, frames).ok());
  EXPECT_EQ(frames.size(), 1u) << "one capture of both cameras is one cone frame";
  return match(*track, track->start, frames, 1.0);
}

// The start area shows a dozen cones within the cameras' 18 m; the fit of a mono camera
// puts a cone within 1 m of its true place at that range (the SLAM association gate).
TEST(RenderedCarCameras, TheColourDetectorReportsTheConesInView) {
  const Matches m = one_capture({}, "colour");
  EXPECT_GE(m.cones, 6);
  EXPECT_GE(m.near_a_true_cone, m.cones - 1) << "at most one cone may be off its true place";
}

TEST(RenderedCarCameras, TheTrainedNetReportsTheConesInView) {
  const auto model = fsd::io::data_file("models/cone_centernet.onnx");
  ASSERT_TRUE(model.has_value()) << model.error().message();
  RenderedCarCameraOptions o;
  o.centernet_model = model->string();
  const Matches m = one_capture(o, "CenterNet");
  EXPECT_GE(m.cones, 6);
  EXPECT_GE(m.near_a_true_cone, m.cones - 1) << "at most one cone may be off its true place";
}

TEST(RenderedCarCameras, AMissingNetIsAnErrorNamingTheFile) {
  RenderedCarCameraOptions o;
  o.centernet_model = "/nonexistent/net.onnx";
  const auto track = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(track.has_value());
  const auto cams = RenderedCarCameras::create(*track, o, {});
  ASSERT_FALSE(cams.has_value());
  EXPECT_NE(cams.error().message().find("/nonexistent/net.onnx"), std::string::npos) << cams.error().message();
}

}  // namespace
