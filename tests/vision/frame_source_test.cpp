// SPDX-License-Identifier: MIT
#include "fsd/vision/frame_source.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "fsd/vision/synthetic_camera.hpp"
#include "vision_test_util.hpp"

namespace fsd::vision {
namespace {
namespace fs = std::filesystem;

/// A fresh directory per test (process id + test name), removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("fsd_frames_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

/// Frame i: black, with a 32x32 block whose BGR colour encodes i at (x0, y0) = (16 + 4 i, 24).
cv::Mat indexed_frame(int i, int w = 160, int h = 120) {
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  m(cv::Rect(16 + 4 * i, 24, 32, 32)).setTo(cv::Scalar(20 * i, 250 - 20 * i, 100));
  return m;
}

/// Mean colour of the inner 24x24 of frame i's block (away from JPEG block edges).
cv::Scalar block_mean(const cv::Mat& m, int i) { return cv::mean(m(cv::Rect(20 + 4 * i, 28, 24, 24))); }

std::vector<Frame> drain(FrameSource& src, Status* end) {
  std::vector<Frame> out;
  Frame f;
  Status s;
  while ((s = src.next(f)).ok()) {
    out.push_back(f);
    out.back().image = f.image.clone();
  }
  *end = s;
  return out;
}

TEST(VideoFileSource, ReadsBackAnMjpegAviWithTimestampsAndContent) {
  TempDir dir;
  const fs::path file = dir.path() / "drive.avi";
  constexpr int kFrames = 12;
  {
    cv::VideoWriter writer(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(160, 120));
    // OpenCV always carries its own MJPEG encoder for .avi (CAP_OPENCV_MJPEG).
    ASSERT_TRUE(writer.isOpened()) << "no MJPG/AVI encoder in this OpenCV build";
    for (int i = 0; i < kFrames; ++i) writer.write(indexed_frame(i));
  }
  auto src = VideoFileSource::open(file);
  ASSERT_TRUE(src) << src.error().to_string();
  EXPECT_DOUBLE_EQ((*src)->frame_rate_hz(), 25.0);
  Status end;
  const auto frames = drain(**src, &end);
  EXPECT_TRUE(end_of_stream(end)) << end.to_string();
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const Frame& f = frames[static_cast<std::size_t>(i)];
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(i));
    EXPECT_NEAR(f.timestamp_s, i / 25.0, 1e-12);
    ASSERT_EQ(f.image.type(), CV_8UC3);
    ASSERT_EQ(f.image.size(), cv::Size(160, 120));
    const cv::Scalar m = block_mean(f.image, i);
    EXPECT_NEAR(m[0], 20 * i, 6.0) << "frame " << i;
    EXPECT_NEAR(m[1], 250 - 20 * i, 6.0) << "frame " << i;
    EXPECT_NEAR(m[2], 100, 6.0) << "frame " << i;
    EXPECT_LT(cv::mean(f.image(cv::Rect(100, 90, 40, 20)))[1], 6.0);  // background stays black
  }
  // The block of frame 11 is not in frame 3 (frames come in order, not repeated).
  EXPECT_LT(block_mean(frames[3].image, 11)[1], 200.0);

  // A frame-rate override and a start time re-stamp the same frames.
  auto src2 = VideoFileSource::open(file, {10.0, 5.0});
  ASSERT_TRUE(src2);
  Frame f;
  ASSERT_TRUE((*src2)->next(f).ok());
  ASSERT_TRUE((*src2)->next(f).ok());
  EXPECT_DOUBLE_EQ(f.timestamp_s, 5.1);
  EXPECT_EQ(f.sequence, 1u);
}

TEST(VideoFileSource, MissingAndUndecodableFilesAreClearErrors) {
  TempDir dir;
  auto missing = VideoFileSource::open(dir.path() / "nope.avi");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code(), StatusCode::not_found);
  EXPECT_NE(missing.error().message().find("nope.avi"), std::string::npos);

  write_text(dir.path() / "garbage.avi", "this is not a video file\n");
  auto garbage = VideoFileSource::open(dir.path() / "garbage.avi");
  ASSERT_FALSE(garbage);
  EXPECT_EQ(garbage.error().code(), StatusCode::parse_error);
  EXPECT_NE(garbage.error().message().find("garbage.avi"), std::string::npos);

  auto bad = VideoFileSource::open(dir.path() / "x.avi", {-1.0, 0.0});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code(), StatusCode::invalid_argument);
}

TEST(ImageDirectorySource, SortsByNameAndTakesTimestampsFromTheCsv) {
  TempDir dir;
  // Written out of order; the source sorts by file name.
  for (int i : {2, 0, 3, 1}) cv::imwrite((dir.path() / ("img_" + std::to_string(i) + ".png")).string(), indexed_frame(i));
  write_text(dir.path() / "notes.txt", "not an image\n");  // ignored: no image extension
  write_text(dir.path() / "timestamps.csv",
             "file,timestamp_s\n# recorded on the test bench\nimg_1.png,10.25\n\nimg_0.png, 10.0\nimg_3.png,10.75\nimg_2.png,10.5\n");
  auto src = ImageDirectorySource::open(dir.path());
  ASSERT_TRUE(src) << src.error().to_string();
  EXPECT_EQ((*src)->size(), 4u);
  Status end;
  const auto frames = drain(**src, &end);
  EXPECT_TRUE(end_of_stream(end));
  ASSERT_EQ(frames.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const Frame& f = frames[static_cast<std::size_t>(i)];
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(i));
    EXPECT_DOUBLE_EQ(f.timestamp_s, 10.0 + 0.25 * i);
    // PNG is lossless: every pixel equals what was written.
    EXPECT_EQ(cv::norm(f.image, indexed_frame(i), cv::NORM_INF), 0.0) << "frame " << i;
  }
  // Reading past the end keeps saying end of stream.
  Frame f;
  EXPECT_TRUE(end_of_stream((*src)->next(f)));
}

TEST(ImageDirectorySource, FixedFrameRateWithoutCsvAndGreyImagesBecomeBgr) {
  TempDir dir;
  for (int i = 0; i < 3; ++i) {
    cv::Mat grey(20, 30, CV_8UC1, cv::Scalar(40 * i + 10));
    cv::imwrite((dir.path() / ("f" + std::to_string(i) + ".pgm")).string(), grey);
  }
  auto none = ImageDirectorySource::open(dir.path());
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(none.error().message().find("timestamps.csv"), std::string::npos);

  auto src = ImageDirectorySource::open(dir.path(), {20.0, 3.0});
  ASSERT_TRUE(src) << src.error().to_string();
  Status end;
  const auto frames = drain(**src, &end);
  ASSERT_EQ(frames.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const Frame& f = frames[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(f.timestamp_s, 3.0 + i / 20.0);
    ASSERT_EQ(f.image.type(), CV_8UC3);
    EXPECT_EQ(f.image.at<cv::Vec3b>(5, 5), cv::Vec3b(static_cast<uchar>(40 * i + 10), static_cast<uchar>(40 * i + 10),
                                                     static_cast<uchar>(40 * i + 10)));
  }
}

TEST(ImageDirectorySource, CsvErrorsNameTheLine) {
  TempDir dir;
  for (int i = 0; i < 3; ++i) cv::imwrite((dir.path() / ("img_" + std::to_string(i) + ".png")).string(), indexed_frame(i));
  const auto open_with = [&](const std::string& csv) {
    write_text(dir.path() / "timestamps.csv", csv);
    return ImageDirectorySource::open(dir.path());
  };
  // Non-monotonic: img_2 is older than img_1 (line 4 of the file).
  auto r = open_with("file,timestamp_s\nimg_0.png,1.0\nimg_1.png,2.0\nimg_2.png,1.5\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::out_of_order);
  EXPECT_NE(r.error().message().find("timestamps.csv:4:"), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().message().find("img_2.png"), std::string::npos);
  // Equal time stamps are not increasing either.
  r = open_with("img_0.png,1.0\nimg_1.png,1.0\nimg_2.png,3\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("timestamps.csv:2:"), std::string::npos) << r.error().message();
  // Malformed number.
  r = open_with("img_0.png,1.0\nimg_1.png,2.0x\nimg_2.png,3\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::parse_error);
  EXPECT_NE(r.error().message().find("timestamps.csv:2: malformed time stamp '2.0x'"), std::string::npos)
      << r.error().message();
  // No comma.
  r = open_with("img_0.png 1.0\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("timestamps.csv:1:"), std::string::npos);
  // A line for an image that is not there.
  r = open_with("img_0.png,1\nimg_1.png,2\nimg_2.png,3\nimg_9.png,4\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("timestamps.csv:4: no image 'img_9.png'"), std::string::npos)
      << r.error().message();
  // An image without a time stamp.
  r = open_with("img_0.png,1\nimg_2.png,3\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::not_found);
  EXPECT_NE(r.error().message().find("img_1.png"), std::string::npos);
  // Twice the same image.
  r = open_with("img_0.png,1\nimg_1.png,2\nimg_2.png,3\nimg_0.png,4\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("timestamps.csv:4:"), std::string::npos);
}

TEST(ImageDirectorySource, UnreadableImageAndMissingDirectory) {
  TempDir dir;
  cv::imwrite((dir.path() / "a.png").string(), indexed_frame(0));
  write_text(dir.path() / "b.png", "truncated, not a PNG");
  cv::imwrite((dir.path() / "c.png").string(), indexed_frame(2));
  auto src = ImageDirectorySource::open(dir.path(), {10.0, 0.0});
  ASSERT_TRUE(src);
  Frame f;
  ASSERT_TRUE((*src)->next(f).ok());
  const Status s = (*src)->next(f);
  EXPECT_EQ(s.code(), StatusCode::parse_error);
  EXPECT_NE(s.message().find("b.png"), std::string::npos) << s.message();
  EXPECT_FALSE(end_of_stream(s));
  EXPECT_FALSE((*src)->next(f).ok());  // stays at the error

  auto missing = ImageDirectorySource::open(dir.path() / "nope");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code(), StatusCode::not_found);
  EXPECT_NE(missing.error().message().find("nope"), std::string::npos);

  const fs::path empty = dir.path() / "empty";
  fs::create_directories(empty);
  auto no_images = ImageDirectorySource::open(empty, {10.0, 0.0});
  ASSERT_FALSE(no_images);
  EXPECT_EQ(no_images.error().code(), StatusCode::not_found);
}

TEST(DeviceFrameSource, MissingCameraIsAClearError) {
  DeviceSourceOptions o;
  o.device = "/dev/video_fsd_missing";
  auto r = DeviceFrameSource::open(o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::unavailable);
  EXPECT_NE(r.error().message().find("/dev/video_fsd_missing"), std::string::npos) << r.error().message();

  o.device = "57";  // an index with no camera behind it
  r = DeviceFrameSource::open(o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::unavailable);

  o.pipeline = "fsd_no_such_element ! appsink";
  r = DeviceFrameSource::open(o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::unavailable);
  EXPECT_NE(r.error().message().find("GStreamer"), std::string::npos);

  o = {};
  o.fps = -5.0;
  r = DeviceFrameSource::open(o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::invalid_argument);
}

TEST(ImageDirectoryWriter, SyntheticRendersRoundTripAsASource) {
  TempDir dir;
  const auto cam = test::near_camera(0.0, 0.25);
  SyntheticCameraOptions so;
  so.render_depth = false;
  SyntheticCamera camera = SyntheticCamera::create(cam, so).value();
  auto writer = ImageDirectoryWriter::create(dir.path() / "rec");
  ASSERT_TRUE(writer) << writer.error().to_string();
  std::vector<cv::Mat> rendered;
  for (int i = 0; i < 4; ++i) {
    const std::vector<SceneCone> cones{{ConeColor::blue, {5.0 + i, 1.5, 0.0}}, {ConeColor::yellow, {6.0 + i, -1.5, 0.0}}};
    SyntheticFrame f;
    ASSERT_TRUE(camera.render(cones, f).ok());
    rendered.push_back(f.image.clone());
    ASSERT_TRUE(writer->write(f.image, 100.0 + 0.05 * i).ok());
  }
  EXPECT_EQ(writer->frames_written(), 4u);
  EXPECT_EQ(writer->write(rendered[0], 100.1).code(), StatusCode::invalid_argument);  // not after 100.15
  EXPECT_EQ(writer->write(cv::Mat(), 200.0).code(), StatusCode::invalid_argument);
  // A second recording into the same directory is refused.
  EXPECT_FALSE(ImageDirectoryWriter::create(dir.path() / "rec"));

  vision::FrameSourceConfig config;
  config.type = FrameSourceType::images;
  config.path = (dir.path() / "rec").string();
  auto src = open_frame_source(config);
  ASSERT_TRUE(src) << src.error().to_string();
  Status end;
  const auto frames = drain(**src, &end);
  EXPECT_TRUE(end_of_stream(end));
  ASSERT_EQ(frames.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(frames[i].timestamp_s, 100.0 + 0.05 * static_cast<double>(i), 1e-9);
    EXPECT_EQ(cv::norm(frames[i].image, rendered[i], cv::NORM_INF), 0.0);
  }
}

TEST(MemoryFrameSource, HandsOutFramesInOrderAndChecksTimestamps) {
  std::vector<Frame> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[static_cast<std::size_t>(i)].image = indexed_frame(i);
    frames[static_cast<std::size_t>(i)].timestamp_s = 0.1 * i;
    frames[static_cast<std::size_t>(i)].sequence = 99;  // renumbered
  }
  MemoryFrameSource src(frames);
  ASSERT_TRUE(src.status().ok());
  Status end;
  const auto out = drain(src, &end);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2].sequence, 2u);
  EXPECT_DOUBLE_EQ(out[2].timestamp_s, 0.2);
  frames[2].timestamp_s = 0.05;
  MemoryFrameSource bad(frames);
  EXPECT_EQ(bad.status().code(), StatusCode::out_of_order);
  Frame f;
  EXPECT_EQ(bad.next(f).code(), StatusCode::out_of_order);
}

TEST(MemoryFrameSource, AnOpenSourceIsFedWhileItRunsAndEndsAtClose) {
  MemoryFrameSource src;
  Frame f;
  EXPECT_FALSE(src.frame_ready());
  EXPECT_EQ(src.next(f).code(), StatusCode::unavailable) << "empty and open: no frame yet, not the end";
  Frame a;
  a.image = indexed_frame(4);
  a.timestamp_s = 1.0;
  ASSERT_TRUE(src.push(a).ok());
  EXPECT_TRUE(src.frame_ready());
  ASSERT_TRUE(src.next(f).ok());
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(cv::norm(f.image, indexed_frame(4), cv::NORM_INF), 0.0);
  EXPECT_FALSE(src.frame_ready());
  a.timestamp_s = 1.0;  // not after the previous: refused, and the source stays at the error
  EXPECT_EQ(src.push(a).code(), StatusCode::out_of_order);
  EXPECT_TRUE(src.frame_ready()) << "the error is ready to be read";
  EXPECT_EQ(src.next(f).code(), StatusCode::out_of_order);
  MemoryFrameSource ok;
  a.timestamp_s = 2.0;
  ASSERT_TRUE(ok.push(a).ok());
  ok.close();
  EXPECT_EQ(ok.push(a).code(), StatusCode::invalid_argument) << "push after close";
  ASSERT_TRUE(ok.next(f).ok());
  EXPECT_TRUE(ok.frame_ready());
  EXPECT_TRUE(end_of_stream(ok.next(f)));
  EXPECT_DOUBLE_EQ(ImageDirectoryWriter::stored_timestamp(10.0500000000000007), 10.05);
  EXPECT_DOUBLE_EQ(ImageDirectoryWriter::stored_timestamp(1.23456789049), 1.23456789);
}

TEST(OpenFrameSource, DispatchesOnTheType) {
  FrameSourceConfig c;
  c.type = FrameSourceType::video;
  c.path = "/nonexistent/fsd.avi";
  auto r = open_frame_source(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::not_found);
  c.type = FrameSourceType::device;
  c.path = "/dev/video_fsd_missing";
  r = open_frame_source(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::unavailable);
}

}  // namespace
}  // namespace fsd::vision
