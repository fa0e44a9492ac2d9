// SPDX-License-Identifier: MIT
#include "fsd/vision/synthetic_camera.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/cone_projection.hpp"

namespace fsd::vision {

using perception::ConeGeometry;
using perception::ConeKeypointModel;
using perception::PinholeCamera;

namespace {

const cv::Vec3b kGround(110, 110, 110);
const cv::Vec3b kSky(235, 206, 135);
constexpr double kPlateShade = 0.35;  // base plate brightness relative to the body

cv::Mat camera_matrix(const perception::CameraIntrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}
cv::Mat dist_coeffs(const perception::CameraIntrinsics& k) {
  return (cv::Mat_<double>(1, 5) << k.k1, k.k2, k.p1, k.p2, k.k3);
}

/// Paints every pixel whose centre (integer coordinates, OpenCV's convention) lies
/// inside the convex polygon. Exact centre sampling, unlike cv::fillConvexPoly, which
/// also paints the boundary pixels and so grows each band by about half a pixel.
template <typename Paint>
void fill_convex(const std::vector<cv::Point2d>& poly, int W, int H, Paint&& paint) {
  if (poly.size() < 3) return;
  double x0 = poly[0].x, x1 = x0, y0 = poly[0].y, y1 = y0, area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const cv::Point2d& a = poly[i];
    const cv::Point2d& b = poly[(i + 1) % poly.size()];
    area += a.x * b.y - b.x * a.y;
    x0 = std::min(x0, a.x);
    x1 = std::max(x1, a.x);
    y0 = std::min(y0, a.y);
    y1 = std::max(y1, a.y);
  }
  const double sign = area >= 0.0 ? 1.0 : -1.0;
  const int xa = std::max(0, static_cast<int>(std::ceil(x0))), xb = std::min(W - 1, static_cast<int>(std::floor(x1)));
  const int ya = std::max(0, static_cast<int>(std::ceil(y0))), yb = std::min(H - 1, static_cast<int>(std::floor(y1)));
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      bool inside = true;
      for (std::size_t i = 0; i < poly.size() && inside; ++i) {
        const cv::Point2d& a = poly[i];
        const cv::Point2d& b = poly[(i + 1) % poly.size()];
        inside = sign * ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) >= 0.0;
      }
      if (inside) paint(x, y);
    }
}

double depth_sigma(const SyntheticCameraOptions& o, double z) { return o.depth_sigma_at_20m_m * (z / 20.0) * (z / 20.0); }

/// Pixel coordinates of a vehicle-frame point; false behind the camera (or so far off
/// the image that the projection is meaningless).
bool to_pixel(const PinholeCamera& camera, const Eigen::Vector3d& p, cv::Point2d& out) {
  if (!camera.in_front(p, 0.1)) return false;
  const Eigen::Vector2d q = camera.project(p);
  if (!(std::abs(q.x()) < 1e5 && std::abs(q.y()) < 1e5)) return false;
  out = cv::Point2d(q.x(), q.y());
  return true;
}

/// Paints the pixels of one cone: its colour into the image, its id into the id map.
struct ConePainter {
  cv::Mat& image;
  cv::Mat& ids;
  std::uint16_t id;
  auto operator()(const cv::Scalar& colour) const {
    const cv::Vec3b c(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]), static_cast<uchar>(colour[2]));
    return [this, c](int x, int y) {
      image.at<cv::Vec3b>(y, x) = c;
      ids.at<std::uint16_t>(y, x) = id;
    };
  }
};

/// Base plate: the hull of its 8 corners, in the body colour shaded. False (nothing
/// painted) when a corner is not in front of the camera.
bool paint_base_plate(const PinholeCamera& camera, const SceneCone& cone, const ConeGeometry& g,
                      const cv::Scalar& colour, const ConePainter& painter) {
  std::vector<cv::Point2f> hull_in, hull_f;
  bool ok = true;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      for (double z : {0.0, g.base_plate_height_m}) {
        cv::Point2d p;
        ok = ok && to_pixel(camera, cone.base + Eigen::Vector3d(sx * g.base_half_width_m, sy * g.base_half_width_m, z), p);
        hull_in.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
      }
  if (!ok) return false;
  cv::convexHull(hull_in, hull_f);
  std::vector<cv::Point2d> hull(hull_f.begin(), hull_f.end());
  fill_convex(hull, camera.intrinsics.width, camera.intrinsics.height, painter(colour));
  return true;
}

/// Body bands between the stripe boundaries, each the quad of the cone's silhouette
/// (across the lateral axis `right`) at its lower and upper height; stops at the first
/// band not in front of the camera.
void paint_body_bands(const PinholeCamera& camera, const SceneCone& cone, const ConeGeometry& g,
                      const Eigen::Vector3d& right, const ConePainter& painter) {
  std::vector<double> zs{g.base_plate_height_m};
  for (int s = 0; s < g.stripes; ++s) {
    zs.push_back(g.stripe_z0_m[static_cast<std::size_t>(s)]);
    zs.push_back(g.stripe_z1_m[static_cast<std::size_t>(s)]);
  }
  zs.push_back(g.height_m);
  const int W = camera.intrinsics.width, H = camera.intrinsics.height;
  for (std::size_t b = 0; b + 1 < zs.size(); ++b) {
    const double z0 = zs[b], z1 = zs[b + 1];
    std::vector<cv::Point2d> quad(4);
    const bool ok = to_pixel(camera, cone.base + right * -g.radius_at(z0) + Eigen::Vector3d(0, 0, z0), quad[0]) &&
                    to_pixel(camera, cone.base + right * g.radius_at(z0) + Eigen::Vector3d(0, 0, z0), quad[1]) &&
                    to_pixel(camera, cone.base + right * g.radius_at(z1) + Eigen::Vector3d(0, 0, z1), quad[2]) &&
                    to_pixel(camera, cone.base + right * -g.radius_at(z1) + Eigen::Vector3d(0, 0, z1), quad[3]);
    if (!ok) break;
    const bool stripe = b % 2 == 1;  // bands alternate body, stripe, body, ...
    fill_convex(quad, W, H,
                painter(stripe ? SyntheticCamera::stripe_colour(cone.colour) : SyntheticCamera::body_colour(cone.colour)));
  }
}

}  // namespace

bool SyntheticCameraOptions::valid(std::string* why) const {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (!(pixel_noise_sigma >= 0.0)) return fail("pixel_noise_sigma must be >= 0");
  if (!(depth_sigma_at_20m_m >= 0.0)) return fail("depth_sigma_at_20m_m must be >= 0");
  if (!(depth_pixel_fraction >= 0.0 && depth_pixel_fraction <= 1.0)) return fail("depth_pixel_fraction must be in [0, 1]");
  if (!(max_depth_m > 0.0)) return fail("max_depth_m must be > 0");
  return true;
}

cv::Scalar SyntheticCamera::body_colour(ConeColor c) {
  switch (c) {
    case ConeColor::blue: return {200, 70, 10};
    case ConeColor::yellow: return {10, 215, 240};
    case ConeColor::orange_small:
    case ConeColor::orange_big: return {10, 110, 250};
    case ConeColor::unknown: break;
  }
  return {60, 60, 60};
}
cv::Scalar SyntheticCamera::stripe_colour(ConeColor c) {
  return c == ConeColor::yellow ? cv::Scalar(25, 25, 25) : cv::Scalar(245, 245, 245);
}

Expected<SyntheticCamera> SyntheticCamera::create(const PinholeCamera& camera, const SyntheticCameraOptions& options) {
  std::string why;
  if (!camera.valid(&why)) return Status(StatusCode::invalid_argument, "camera: " + why);
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "SyntheticCameraOptions: " + why);
  return SyntheticCamera(camera, options);
}

SyntheticCamera::SyntheticCamera(const PinholeCamera& camera, const SyntheticCameraOptions& options)
    : camera_(camera), options_(options), rng_(options.seed) {
  const int W = camera_.intrinsics.width, H = camera_.intrinsics.height;
  // Undistorted ray of every pixel centre, by OpenCV (fast even in Debug builds).
  std::vector<cv::Point2f> px(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) px[static_cast<std::size_t>(y) * W + x] = cv::Point2f(static_cast<float>(x), static_cast<float>(y));
  std::vector<cv::Point2f> n;
  cv::undistortPoints(px, n, camera_matrix(camera_.intrinsics), dist_coeffs(camera_.intrinsics));
  background_.create(H, W, CV_8UC3);
  background_depth_.create(H, W, CV_32FC1);
  const Eigen::Matrix3d& R = camera_.R_vehicle_camera;
  const double h = camera_.t_vehicle_camera.z();
  for (int y = 0; y < H; ++y) {
    auto* img = background_.ptr<cv::Vec3b>(y);
    auto* dep = background_depth_.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      const cv::Point2f& q = n[static_cast<std::size_t>(y) * W + x];
      // Vehicle-frame z of the camera ray (x, y, 1): the ground z = 0 is hit at depth
      // (along the optical axis) h / -ray_z.
      const double rz = R(2, 0) * q.x + R(2, 1) * q.y + R(2, 2);
      const double depth = rz < 0.0 ? h / -rz : INFINITY;
      if (depth < options_.max_depth_m) {
        img[x] = kGround;
        dep[x] = static_cast<float>(depth);
      } else {
        img[x] = kSky;
        dep[x] = NAN;
      }
    }
  }
}

std::vector<std::size_t> SyntheticCamera::far_to_near(std::span<const SceneCone> cones) const {
  std::vector<std::size_t> order(cones.size());
  std::iota(order.begin(), order.end(), 0);
  const Eigen::Vector3d eye = camera_.t_vehicle_camera;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return (cones[a].base - eye).head<2>().squaredNorm() > (cones[b].base - eye).head<2>().squaredNorm();
  });
  return order;
}

void SyntheticCamera::render_cone(const SceneCone& cone, std::size_t idx, cv::Mat& ids, SyntheticFrame& frame,
                                  std::normal_distribution<double>& unit) {
  const ConeKeypointModel& model = ConeKeypointModel::of(perception::cone_size(cone.colour));
  const ConeGeometry& g = model.geometry;
  const auto det = perception::project_cone(camera_, cone.colour, cone.base);
  if (!det) return;
  const Eigen::Vector3d eye = camera_.t_vehicle_camera;
  const Eigen::Vector3d right = ConeKeypointModel::lateral_axis<double>(cone.base, eye);
  const Eigen::Vector3d toward = -(cone.base - eye).cwiseProduct(Eigen::Vector3d(1, 1, 0)).normalized();
  const double z_true = perception::cone_depth(camera_, cone.colour, cone.base);
  const double sigma = depth_sigma(options_, z_true);
  const double offset = sigma * std::sqrt(1.0 - options_.depth_pixel_fraction * options_.depth_pixel_fraction) * unit(rng_);
  const auto id = static_cast<std::uint16_t>(std::min<std::size_t>(idx + 1, 65535));

  const ConePainter painter{frame.image, ids, id};
  if (!paint_base_plate(camera_, cone, g, body_colour(cone.colour) * kPlateShade, painter)) return;
  paint_body_bands(camera_, cone, g, right, painter);
  if (options_.render_depth) {
    const double zc = camera_.to_camera(Eigen::Vector3d(cone.base + toward * g.radius_at(0.5 * g.height_m))).z();
    paint_cone_depth(*det, ids, id, zc, offset, sigma, frame, unit);
  }
  frame.truth.push_back(*det);
  frame.truth_cone.push_back(idx);
}

/// Depth of the cone pixels (inside its box, showing its id): the facing surface at zc,
/// the cone's correlated offset and a per-pixel share of the noise.
void SyntheticCamera::paint_cone_depth(const perception::Detection& det, const cv::Mat& ids, std::uint16_t id,
                                       double zc, double offset, double sigma, SyntheticFrame& frame,
                                       std::normal_distribution<double>& unit) {
  const int W = camera_.intrinsics.width, H = camera_.intrinsics.height;
  const cv::Rect r = cv::Rect(cv::Point(static_cast<int>(std::floor(det.box.x0)) - 1, static_cast<int>(std::floor(det.box.y0)) - 1),
                              cv::Point(static_cast<int>(std::ceil(det.box.x1)) + 2, static_cast<int>(std::ceil(det.box.y1)) + 2)) &
                     cv::Rect(0, 0, W, H);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const auto* idr = ids.ptr<std::uint16_t>(y);
    auto* dep = frame.depth.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x)
      if (idr[x] == id)
        dep[x] = static_cast<float>(zc + offset + sigma * options_.depth_pixel_fraction * unit(rng_));
  }
}

/// Per-pixel depth noise on the ground (the cones got theirs when painted).
void SyntheticCamera::add_ground_depth_noise(const cv::Mat& ids, SyntheticFrame& frame) const {
  const int W = camera_.intrinsics.width, H = camera_.intrinsics.height;
  cv::Mat noise(H, W, CV_32FC1);
  cv::randn(noise, 0.0, 1.0);
  for (int y = 0; y < H; ++y) {
    const auto* idr = ids.ptr<std::uint16_t>(y);
    const auto* nz = noise.ptr<float>(y);
    auto* dep = frame.depth.ptr<float>(y);
    for (int x = 0; x < W; ++x)
      if (idr[x] == 0 && std::isfinite(dep[x]))
        dep[x] += static_cast<float>(depth_sigma(options_, dep[x]) * options_.depth_pixel_fraction) * nz[x];
  }
}

void SyntheticCamera::add_pixel_noise(SyntheticFrame& frame) const {
  const int W = camera_.intrinsics.width, H = camera_.intrinsics.height;
  cv::Mat noise(H, W, CV_16SC3);
  cv::randn(noise, 0.0, options_.pixel_noise_sigma);
  cv::Mat img16;
  frame.image.convertTo(img16, CV_16SC3);
  img16 += noise;
  img16.convertTo(frame.image, CV_8UC3);
}

/// The truth in input order, like the cone list (cones are painted far to near).
void SyntheticCamera::sort_truth_by_cone(SyntheticFrame& frame) {
  std::vector<std::size_t> perm(frame.truth.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t b) { return frame.truth_cone[a] < frame.truth_cone[b]; });
  std::vector<perception::Detection> truth;
  std::vector<std::size_t> idxs;
  for (std::size_t p : perm) {
    truth.push_back(frame.truth[p]);
    idxs.push_back(frame.truth_cone[p]);
  }
  frame.truth = std::move(truth);
  frame.truth_cone = std::move(idxs);
}

Status SyntheticCamera::render(std::span<const SceneCone> cones, SyntheticFrame& frame) {
  for (const SceneCone& c : cones)
    if (!c.base.allFinite()) return Status(StatusCode::invalid_argument, "cone position is not finite");
  background_.copyTo(frame.image);
  if (options_.render_depth) background_depth_.copyTo(frame.depth);
  frame.truth.clear();
  frame.truth_cone.clear();
  const int W = camera_.intrinsics.width, H = camera_.intrinsics.height;
  cv::Mat ids(H, W, CV_16UC1, cv::Scalar(0));  // which cone each pixel shows (1-based)
  // Far to near, so nearer cones overwrite (occlude) farther ones.
  std::normal_distribution<double> unit(0.0, 1.0);
  for (std::size_t idx : far_to_near(cones)) render_cone(cones[idx], idx, ids, frame, unit);
  if (options_.render_depth && options_.depth_sigma_at_20m_m > 0.0) add_ground_depth_noise(ids, frame);
  if (options_.pixel_noise_sigma > 0.0) add_pixel_noise(frame);
  sort_truth_by_cone(frame);
  return {};
}

}  // namespace fsd::vision
