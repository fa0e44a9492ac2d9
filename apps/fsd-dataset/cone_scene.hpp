// SPDX-License-Identifier: MIT
#pragma once
// Randomised cone scenes for training and testing the CenterNet cone detector (issue 12).
// The project's SyntheticCamera draws the cones (exact stripe corners = model keypoints);
// this generator varies everything around them: where the cones stand (2–25 m, anywhere in
// the field of view, partly outside the image, partly hidden by nearer cones), which near
// camera (±27.5° yaw, 960×600 or 1920×1200), the background (procedural ground textures,
// lane lines, distractor blobs, sky gradients, tree lines; a quarter keep the renderer's
// plain ground and sky, which is what fsd-sim shows), partial occluders in front of cones,
// exposure, white balance, gamma, shadows, blur and sensor noise. Everything is drawn from
// one std::mt19937 seeded per frame, so a frame is reproducible from (split seed, index).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/vision/synthetic_camera.hpp"

namespace fsd::app {

/// One labelled cone of a generated frame (render-resolution pixels).
struct SceneLabel {
  perception::Detection truth;  ///< box (clipped to the image), keypoints, colour scores one-hot
  ConeColor colour = ConeColor::blue;
  double range_m = 0.0;         ///< horizontal distance from the camera
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  /// Less than half visible (hidden by nearer cones or cut by the image border): neither
  /// a positive nor a negative for training, and not counted by the evaluation.
  bool ignore = false;
};

struct SceneFrame {
  cv::Mat image;  ///< BGR at the camera's resolution
  cv::Mat depth;  ///< stereo depth (only when the generator renders depth)
  int camera = 0; ///< index into ConeSceneGenerator's cameras
  bool plain = false;
  std::vector<SceneLabel> labels;
};

class ConeSceneGenerator {
 public:
  /// Four cameras: yaw +27.5° / −27.5° at scale 0.5 (960×600) and 1.0 (1920×1200).
  explicit ConeSceneGenerator(bool render_depth) {
    for (double scale : {0.5, 1.0})
      for (double yaw : {27.5, -27.5}) {
        vision::SyntheticCameraOptions o;
        o.pixel_noise_sigma = 0.0;  // the generator adds its own noise after compositing
        o.render_depth = render_depth;
        o.seed = static_cast<std::uint32_t>(cameras_.size() + 1);
        const auto cam = perception::paper_near_camera(yaw * M_PI / 180.0, scale);
        cameras_.push_back(vision::SyntheticCamera::create(cam, o).value());  // the paper's cameras are valid
        vision::SyntheticFrame empty;
        (void)cameras_.back().render({}, empty);
        backgrounds_.push_back(empty.image.clone());
      }
  }
  const vision::SyntheticCamera& camera(int k) const { return cameras_[static_cast<std::size_t>(k)]; }

  /// Frame `index` of the split seeded with `split_seed`.
  Status generate(std::uint32_t split_seed, std::uint32_t index, SceneFrame& out) {
    std::mt19937 rng(split_seed * 1000003u + index * 7919u + 17u);
    cv::theRNG().state = rng();  // cv::randn draws from OpenCV's generator
    const auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const auto chance = [&](double p) { return U(0.0, 1.0) < p; };
    out.camera = static_cast<int>(std::uniform_int_distribution<int>(0, 3)(rng));
    out.plain = chance(0.25);
    vision::SyntheticCamera& cam = cameras_[static_cast<std::size_t>(out.camera)];
    const perception::PinholeCamera& pc = cam.camera();
    const double cam_yaw = (out.camera % 2 == 0 ? 1.0 : -1.0) * 27.5 * M_PI / 180.0;

    // Cones: range uniform in [2, 25] m, bearing over the field of view and a little past
    // it, no two closer than 0.6 m. Colour mix like a track (orange less frequent).
    cones_.clear();
    const int n = std::uniform_int_distribution<int>(2, 14)(rng);
    for (int tries = 0; static_cast<int>(cones_.size()) < n && tries < 200; ++tries) {
      const double r = U(2.0, 25.0), b = cam_yaw + U(-0.68, 0.68);
      const Eigen::Vector3d p(pc.t_vehicle_camera.x() + r * std::cos(b), r * std::sin(b), 0.0);
      bool free = true;
      for (const auto& c : cones_) free = free && (c.base - p).head<2>().norm() > 0.6;
      if (!free) continue;
      const double u = U(0.0, 1.0);
      const ConeColor col = u < 0.34 ? ConeColor::blue
                            : u < 0.68 ? ConeColor::yellow
                            : u < 0.86 ? ConeColor::orange_small
                                       : ConeColor::orange_big;
      cones_.push_back({col, p});
    }
    if (Status s = cam.render(cones_, frame_); !s.ok()) return s;
    const cv::Mat& bg = backgrounds_[static_cast<std::size_t>(out.camera)];
    const int W = frame_.image.cols, H = frame_.image.rows;

    // Cone pixels: wherever the render differs from the empty background.
    cv::Mat diff, mask;
    cv::absdiff(frame_.image, bg, diff);
    cv::cvtColor(diff, mask, cv::COLOR_BGR2GRAY);
    mask = mask > 0;
    if (!out.plain) {
      cv::Mat back = random_background(bg, rng);
      frame_.image.copyTo(back, mask);
      out.image = back;
    } else {
      out.image = frame_.image.clone();
    }

    label_cones(pc.t_vehicle_camera, W, H, out);

    // Occluders in front of some cones: a grey/dark/random block over 15–40 % of the box
    // from one side (labels stay positive: a partly hidden cone is still a cone).
    for (auto& l : out.labels) {
      if (l.ignore || !chance(out.plain ? 0.05 : 0.15)) continue;
      const auto& b = l.truth.box;
      const double f = U(0.15, 0.4);
      cv::Rect2d r;
      switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
        case 0: r = {b.x0 - 2, b.y0 - 2, b.width() * f + 2, b.height() + 4}; break;
        case 1: r = {b.x1 - b.width() * f, b.y0 - 2, b.width() * f + 2, b.height() + 4}; break;
        default: r = {b.x0 - 2, b.y1 - b.height() * f, b.width() + 4, b.height() * f + 2}; break;
      }
      cv::rectangle(out.image, cv::Rect(r), random_colour(rng, 20, 200), cv::FILLED);
    }

    photometric(out.image, rng, out.plain);
    out.depth = frame_.depth;
    return {};
  }

 private:
  using SceneCone_ = vision::SceneCone;

  /// The rendered cones' labels, boxes clipped to the image. A label is ignored (a detector
  /// cannot be asked to find it) when less than half of its box is in the image, more than
  /// half of it is hidden behind a nearer cone's box, or under 4 px² remain.
  void label_cones(const Eigen::Vector3d& eye, int W, int H, SceneFrame& out) const {
    out.labels.clear();
    for (std::size_t i = 0; i < frame_.truth.size(); ++i) {
      SceneLabel l;
      l.truth = frame_.truth[i];
      const SceneCone_& c = cones_[frame_.truth_cone[i]];
      l.colour = c.colour;
      l.base = c.base;
      l.range_m = (c.base - eye).head<2>().norm();
      const auto& b = l.truth.box;
      const double full = b.width() * b.height();
      const cv::Rect2d inside = cv::Rect2d(b.x0, b.y0, b.width(), b.height()) & cv::Rect2d(0, 0, W, H);
      l.truth.box = {inside.x, inside.y, inside.x + inside.width, inside.y + inside.height};
      double hidden = 0.0;
      for (std::size_t j = 0; j < frame_.truth.size(); ++j) {
        const SceneCone_& o = cones_[frame_.truth_cone[j]];
        if (j == i || (o.base - eye).head<2>().norm() >= l.range_m) continue;
        const auto& ob = frame_.truth[j].box;
        const cv::Rect2d ov = inside & cv::Rect2d(ob.x0, ob.y0, ob.width(), ob.height());
        hidden = std::max(hidden, ov.area());
      }
      l.ignore = !(full > 0.0) || inside.area() < 0.5 * full || hidden > 0.5 * inside.area() || inside.area() < 4.0;
      out.labels.push_back(l);
    }
  }

  static cv::Scalar random_colour(std::mt19937& rng, int lo, int hi) {
    std::uniform_int_distribution<int> d(lo, hi);
    return cv::Scalar(d(rng), d(rng), d(rng));
  }

  /// Smooth random field in [-1, 1] (a coarse random grid, bicubically enlarged).
  static cv::Mat smooth_noise(int W, int H, int cells, std::mt19937& rng) {
    cv::Mat small(std::max(2, cells * H / W), cells, CV_32FC1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int y = 0; y < small.rows; ++y)
      for (int x = 0; x < small.cols; ++x) small.at<float>(y, x) = u(rng);
    cv::Mat big;
    cv::resize(small, big, cv::Size(W, H), 0, 0, cv::INTER_CUBIC);
    return big;
  }

  /// Ground and sky in the renderer's geometry (same horizon), new appearance.
  static cv::Mat random_background(const cv::Mat& plain, std::mt19937& rng) {
    const int W = plain.cols, H = plain.rows;
    const auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    cv::Mat sky_mask;
    cv::inRange(plain, cv::Scalar(235, 206, 135), cv::Scalar(235, 206, 135), sky_mask);
    // Ground: asphalt grey, grass green or dusty brown, with low- and high-frequency texture.
    cv::Vec3f base;
    switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
      case 0: case 1: { const float g = static_cast<float>(U(50, 160)); base = {g, g, g}; break; }
      case 2: base = {static_cast<float>(U(30, 80)), static_cast<float>(U(90, 150)), static_cast<float>(U(40, 100))}; break;
      default: base = {static_cast<float>(U(60, 110)), static_cast<float>(U(100, 150)), static_cast<float>(U(120, 170))}; break;
    }
    cv::Mat img(H, W, CV_32FC3, cv::Scalar(base[0], base[1], base[2]));
    const cv::Mat low = smooth_noise(W, H, std::uniform_int_distribution<int>(4, 24)(rng), rng);
    cv::Mat low3;
    cv::merge(std::vector<cv::Mat>{low, low, low}, low3);
    img += low3 * U(0.0, 35.0);
    cv::Mat grain(H, W, CV_32FC3);
    cv::randn(grain, 0.0, U(0.0, 18.0));
    img += grain;
    // Sky: vertical gradient between two colours, sometimes a tree line at the horizon.
    const cv::Scalar top = chance_of(rng, 0.6) ? cv::Scalar(U(180, 255), U(120, 200), U(60, 140)) : random_colour(rng, 150, 250);
    const cv::Scalar low_c = random_colour(rng, 160, 255);
    cv::Mat sky(H, W, CV_32FC3);
    for (int y = 0; y < H; ++y) {
      const double t = static_cast<double>(y) / H;
      sky.row(y).setTo(top * (1.0 - t) + low_c * t);
    }
    sky.copyTo(img, sky_mask);
    cv::Mat out;
    img.convertTo(out, CV_8UC3);
    // Horizon y per column: first ground row.
    if (chance_of(rng, 0.5)) {
      const cv::Mat tree = smooth_noise(W, 1, std::uniform_int_distribution<int>(10, 60)(rng), rng);
      const double height = U(0.02, 0.12) * H;
      const cv::Scalar green = cv::Scalar(U(20, 60), U(50, 110), U(20, 60));
      for (int x = 0; x < W; ++x) {
        int horizon = 0;
        while (horizon < H && sky_mask.at<uchar>(horizon, x)) ++horizon;
        const int top_y = std::max(0, horizon - static_cast<int>(height * (1.0 + 0.6 * tree.at<float>(0, x))));
        cv::line(out, {x, top_y}, {x, horizon}, green);
      }
    }
    // Lane lines and painted marks on the ground, distractor blobs anywhere (banners,
    // people, cars: colours include cone-like hues, shapes do not).
    const int lines = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int i = 0; i < lines; ++i) {
      const cv::Scalar c = chance_of(rng, 0.5) ? cv::Scalar(230, 230, 230) : random_colour(rng, 0, 255);
      cv::line(out, {static_cast<int>(U(-W, 2 * W)), H}, {static_cast<int>(U(0, W)), static_cast<int>(U(0.45, 0.7) * H)}, c,
               std::max(1, static_cast<int>(U(0.002, 0.01) * W)));
    }
    const int blobs = std::uniform_int_distribution<int>(0, 8)(rng);
    for (int i = 0; i < blobs; ++i) {
      const cv::Point c(static_cast<int>(U(0, W)), static_cast<int>(U(0.2, 0.8) * H));
      const cv::Size s(static_cast<int>(U(0.01, 0.12) * W), static_cast<int>(U(0.01, 0.12) * H));
      if (chance_of(rng, 0.5))
        cv::ellipse(out, c, s, U(0, 180), 0, 360, random_colour(rng, 0, 255), cv::FILLED);
      else
        cv::rectangle(out, cv::Rect(c, s), random_colour(rng, 0, 255), cv::FILLED);
    }
    return out;
  }

  static bool chance_of(std::mt19937& rng, double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; }

  /// Exposure, white balance, gamma, a shadow, blur, sensor noise.
  static void photometric(cv::Mat& img, std::mt19937& rng, bool plain) {
    const auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const double gain = plain ? U(0.85, 1.15) : U(0.55, 1.4);
    const double wb = plain ? 0.03 : 0.12;
    const double gamma = plain ? 1.0 : U(0.8, 1.25);
    std::array<uchar, 256 * 3> lut{};
    for (int ch = 0; ch < 3; ++ch) {
      const double g = gain * U(1.0 - wb, 1.0 + wb);
      for (int v = 0; v < 256; ++v)
        lut[static_cast<std::size_t>(v * 3 + ch)] =
            cv::saturate_cast<uchar>(255.0 * std::pow(std::min(1.0, g * v / 255.0), gamma));
    }
    cv::Mat lut_mat(1, 256, CV_8UC3, lut.data());
    cv::LUT(img, lut_mat, img);
    const int W = img.cols, H = img.rows;
    if (!plain && chance_of(rng, 0.3)) {  // a shadow over one side of a random line
      cv::Mat m(H, W, CV_8UC1, cv::Scalar(0));
      const cv::Point a(static_cast<int>(U(0, W)), 0), b(static_cast<int>(U(0, W)), H);
      std::vector<cv::Point> poly{a, b, chance_of(rng, 0.5) ? cv::Point(0, H) : cv::Point(W, H),
                                  a.x < W / 2 ? cv::Point(0, 0) : cv::Point(W, 0)};
      cv::fillPoly(m, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
      cv::Mat dark;
      img.convertTo(dark, -1, U(0.55, 0.85));
      dark.copyTo(img, m);
    }
    if (chance_of(rng, plain ? 0.3 : 0.6)) {
      const double s = U(0.3, 1.5) * W / 960.0;
      cv::GaussianBlur(img, img, cv::Size(0, 0), s);
    }
    if (!plain && chance_of(rng, 0.15)) {  // horizontal motion blur
      const int len = std::uniform_int_distribution<int>(3, 9)(rng) * W / 960 + 1;
      cv::Mat k = cv::Mat::ones(1, len, CV_32F) / static_cast<float>(len);
      cv::filter2D(img, img, -1, k);
    }
    cv::Mat noise(H, W, CV_16SC3), img16;
    cv::randn(noise, 0.0, plain ? 3.0 : U(1.0, 8.0));
    img.convertTo(img16, CV_16SC3);
    img16 += noise;
    img16.convertTo(img, CV_8UC3);
  }

  std::vector<vision::SyntheticCamera> cameras_;
  std::vector<cv::Mat> backgrounds_;
  std::vector<SceneCone_> cones_;
  vision::SyntheticFrame frame_;
};

}  // namespace fsd::app
