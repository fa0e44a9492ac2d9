// SPDX-License-Identifier: MIT
#pragma once
// What the perception pipeline would report: cones seen by the near cameras
// (125 deg combined FOV, shorter range) and the stereo camera (45 deg FOV, far
// range), in the vehicle frame, after multi-camera deduplication.
//
// Per frame (at the schedule's sample times, using the truth pose of the
// physics step, see sensor_schedule.hpp):
//  1. geometry: for each camera, the world cones inside its FOV and range
//     (FOV measured at the camera mount around its optical axis); with
//     `occlusion`, a cone is hidden when the ray from the camera to its centre
//     passes through the base disk of a strictly nearer cone that is also in
//     the camera's FOV (cones nearer than min_range_m still occlude);
//  2. misses: each (camera, cone) sighting is dropped with the camera's
//     miss_probability; a cone seen by both cameras is reported once, by the
//     camera with the smaller range sigma at that distance (dedup);
//  3. noise, in polar form around the camera: radial sigma
//       sigma_r(d) = max(range_sigma_min_m, range_sigma_ref_m * (d / ref_range_m)^range_sigma_exponent)
//     (stereo: 0.4 m at 20 m, quadratic as stereo depth error is) and
//     tangential sigma_t(d) = d * bearing_sigma_rad; the reported covariance is
//     exactly the one of the noise applied: sigma_r^2 u u^T + sigma_t^2 t t^T
//     with u the unit ray and t its normal;
//  4. colour: unknown with color_unknown_probability, otherwise one of the three
//     other known classes (uniformly) with color_confusion_probability, otherwise
//     blue and yellow swapped with color_swap_probability (the classifier's most
//     likely confusion; orange is kept);
//  5. false positives: Poisson(false_positive_mean_per_frame) of them (clamped
//     to max_false_positives_per_frame), uniform over the FOV areas of the
//     enabled cameras, random known colour (or unknown), same noise model.
// Output order: true detections by camera then by distance (world order without
// occlusion), then false positives; the order carries no information otherwise.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/cone_contact.hpp"
#include "fsd/sim/sensor_readings.hpp"
#include "fsd/sim/sensor_schedule.hpp"
#include "fsd/sim/sim_random.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

// The world's cone list (WorldCone, world_cones(track)) is the one of
// cone_contact.hpp: DetectedCone::true_index points into world_cones(track),
// i.e. colour classes in ConeColor order (blue, yellow, orange_small,
// orange_big, unknown), within a class the Track's order; virtual boundary
// points are not cones. WorldCone::radius_m is also the occluder radius.

struct ConeCameraOptions {
  bool enabled = true;
  Eigen::Vector2d mount_m = Eigen::Vector2d::Zero();  ///< camera position, vehicle frame
  double heading_rad = 0.0;          ///< optical axis relative to vehicle x, finite
  double fov_rad = deg_to_rad(125.0);  ///< horizontal field of view, (0, 2 pi]
  double min_range_m = 0.5;          ///< closer cones are not detected (>= 0)
  double max_range_m = 12.0;         ///< farther cones are not detected (> min_range_m)
  double range_sigma_ref_m = 0.15;   ///< radial sigma at ref_range_m
  double ref_range_m = 10.0;         ///< > 0
  double range_sigma_exponent = 2.0;  ///< sigma_r grows with (d / ref)^exponent, >= 0
  double range_sigma_min_m = 0.02;   ///< floor of the radial sigma, >= 0
  double bearing_sigma_rad = deg_to_rad(0.3);  ///< tangential sigma = d * bearing_sigma_rad
  double miss_probability = 0.05;    ///< per sighting, in [0, 1]

  /// Radial sigma at distance d.
  double range_sigma_m(double d_m) const noexcept {
    const double x = d_m / ref_range_m;
    const double s = range_sigma_exponent == 2.0 ? range_sigma_ref_m * x * x
                                                 : range_sigma_ref_m * std::pow(x, range_sigma_exponent);
    return std::max(range_sigma_min_m, s);
  }
  double tangential_sigma_m(double d_m) const noexcept { return d_m * bearing_sigma_rad; }

  bool valid(std::string* why = nullptr, std::string_view prefix = "") const {
    using detail::fail_with;
    if (!mount_m.allFinite()) return fail_with(why, prefix, "mount_m must be finite");
    if (!std::isfinite(heading_rad)) return fail_with(why, prefix, "heading_rad must be finite");
    if (!(fov_rad > 0.0 && fov_rad <= 2.0 * std::numbers::pi))
      return fail_with(why, prefix, "fov_rad must be in (0, 2 pi]");
    if (!detail::finite_nonneg(min_range_m)) return fail_with(why, prefix, "min_range_m must be finite and >= 0");
    if (!(std::isfinite(max_range_m) && max_range_m > min_range_m))
      return fail_with(why, prefix, "max_range_m must be finite and > min_range_m");
    if (!detail::finite_nonneg(range_sigma_ref_m))
      return fail_with(why, prefix, "range_sigma_ref_m must be finite and >= 0");
    if (!detail::finite_pos(ref_range_m)) return fail_with(why, prefix, "ref_range_m must be finite and > 0");
    if (!(detail::finite_nonneg(range_sigma_exponent) && range_sigma_exponent <= 8.0))
      return fail_with(why, prefix, "range_sigma_exponent must be in [0, 8]");
    if (!detail::finite_nonneg(range_sigma_min_m))
      return fail_with(why, prefix, "range_sigma_min_m must be finite and >= 0");
    if (!detail::finite_nonneg(bearing_sigma_rad))
      return fail_with(why, prefix, "bearing_sigma_rad must be finite and >= 0");
    if (!detail::probability(miss_probability)) return fail_with(why, prefix, "miss_probability must be in [0, 1]");
    return true;
  }
};

/// Near cameras: two overlapping monocular cameras, 125 deg combined, depth
/// from the ground plane (paper: Basler acA1920-40 pair).
inline ConeCameraOptions default_near_camera() { return ConeCameraOptions{}; }

/// Stereo camera: 45 deg FOV, far range, 0.4 m depth sigma at 20 m (paper:
/// Nerian Karmin3D, 25 cm baseline).
inline ConeCameraOptions default_stereo_camera() {
  ConeCameraOptions c;
  c.fov_rad = deg_to_rad(45.0);
  c.min_range_m = 2.0;
  c.max_range_m = 30.0;
  c.range_sigma_ref_m = 0.4;
  c.ref_range_m = 20.0;
  c.range_sigma_exponent = 2.0;
  c.range_sigma_min_m = 0.03;
  c.bearing_sigma_rad = deg_to_rad(0.15);
  c.miss_probability = 0.05;
  return c;
}

enum class ConeCamera : unsigned char { near_cameras = 0, stereo = 1 };
inline constexpr int kConeCameraCount = 2;

struct ConeDetectorSimOptions {
  /// 20 Hz frames, 50 ms perception latency, no outages.
  ScheduleOptions schedule{.rate_hz = 20.0, .latency_s = 0.05, .first_sample_s = 0.0, .outages = {}};
  ConeCameraOptions near_camera = default_near_camera();
  ConeCameraOptions stereo_camera = default_stereo_camera();
  double color_unknown_probability = 0.05;    ///< reported colour unknown
  double color_confusion_probability = 0.02;  ///< reported as another known class
  double color_swap_probability = 0.0;        ///< blue reported yellow and vice versa
  double false_positive_mean_per_frame = 0.1;  ///< Poisson mean, >= 0
  unsigned max_false_positives_per_frame = 8;  ///< clamp (bounds the output size), <= 1000
  bool occlusion = false;                      ///< hide cones behind nearer cones (WorldCone::radius_m)

  const ConeCameraOptions& camera(int i) const noexcept { return i == 0 ? near_camera : stereo_camera; }

  bool valid(std::string* why = nullptr) const {
    using detail::fail_with;
    if (!schedule.valid(why, "schedule.")) return false;
    if (!near_camera.valid(why, "near_camera.")) return false;
    if (!stereo_camera.valid(why, "stereo_camera.")) return false;
    if (!detail::probability(color_unknown_probability))
      return fail_with(why, "", "color_unknown_probability must be in [0, 1]");
    if (!detail::probability(color_confusion_probability))
      return fail_with(why, "", "color_confusion_probability must be in [0, 1]");
    if (!detail::probability(color_swap_probability))
      return fail_with(why, "", "color_swap_probability must be in [0, 1]");
    if (!(color_unknown_probability + color_confusion_probability + color_swap_probability <= 1.0))
      return fail_with(why, "",
                       "color_unknown_probability + color_confusion_probability + color_swap_probability must be <= 1");
    if (!(detail::finite_nonneg(false_positive_mean_per_frame) && false_positive_mean_per_frame <= 100.0))
      return fail_with(why, "", "false_positive_mean_per_frame must be in [0, 100]");
    if (max_false_positives_per_frame > 1000) return fail_with(why, "", "max_false_positives_per_frame must be <= 1000");
    return true;
  }
};

/// One geometric sighting: world cone `index` inside `camera`'s FOV and range
/// and not occluded (before misses and noise).
struct ConeSighting {
  int index = -1;
  ConeCamera camera = ConeCamera::near_cameras;
  double range_m = 0.0;  ///< from the camera mount
  Eigen::Vector2d relative_m = Eigen::Vector2d::Zero();  ///< cone - mount, vehicle frame
};

namespace detail {
/// Straightforward reference for the geometry step (full trig per cone and
/// camera, all-pairs occlusion test with angles): the tests' brute-force truth
/// and the benchmark's baseline. Appends to `out`, camera 0 first, world order.
inline void reference_sightings(const ConeDetectorSimOptions& o, const std::vector<WorldCone>& world,
                                const Pose2d& pose, std::vector<ConeSighting>& out) {
  for (int ci = 0; ci < kConeCameraCount; ++ci) {
    const ConeCameraOptions& cam = o.camera(ci);
    if (!cam.enabled) continue;
    auto polar = [&](const WorldCone& w, double* d, double* bearing) {
      const Eigen::Vector2d r = pose.inverse_transform(w.position) - cam.mount_m;
      *d = std::hypot(r.x(), r.y());
      *bearing = angle_diff(std::atan2(r.y(), r.x()), cam.heading_rad);
      return r;
    };
    auto in_fov = [&](double d, double bearing) {
      return d <= cam.max_range_m && std::abs(bearing) <= 0.5 * cam.fov_rad;
    };
    for (std::size_t j = 0; j < world.size(); ++j) {
      double dj = 0, bj = 0;
      const Eigen::Vector2d rj = polar(world[j], &dj, &bj);
      if (!in_fov(dj, bj) || dj < cam.min_range_m || dj <= 0.0) continue;
      bool hidden = false;
      for (std::size_t k = 0; o.occlusion && k < world.size() && !hidden; ++k) {
        double dk = 0, bk = 0;
        polar(world[k], &dk, &bk);
        if (k == j || !in_fov(dk, bk) || !(dk < dj)) continue;
        const double radius = world[k].radius_m;
        const double half_width = dk <= radius ? std::numbers::pi / 2 : std::asin(radius / dk);
        hidden = std::abs(angle_diff(bk, bj)) < half_width;
      }
      if (!hidden) out.push_back(ConeSighting{static_cast<int>(j), static_cast<ConeCamera>(ci), dj, rj});
    }
  }
}
}  // namespace detail

class ConeDetectorSim {
 public:
  using Options = ConeDetectorSimOptions;
  using Reading = ConeDetection;
  static constexpr std::uint64_t kSeedStream = 0x434F4E45;  // "CONE"

  /// The only way to build the detector. `world` is the list true_index points into (see
  /// world_cones()). Invalid options (the error names the field) or a cone with a
  /// non-finite position, a negative radius or an invalid colour are an error.
  static Expected<ConeDetectorSim> create(Options options, std::vector<WorldCone> world, std::uint64_t seed) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "ConeDetectorSimOptions: " + why);
    for (std::size_t i = 0; i < world.size(); ++i) {
      const WorldCone& w = world[i];
      if (!w.position.allFinite() || !detail::finite_nonneg(w.radius_m) ||
          static_cast<unsigned>(w.color) >= kConeColorCount)
        return Status(StatusCode::invalid_argument,
                      "ConeDetectorSim: world cone " + std::to_string(i) +
                          " has a non-finite position, a negative radius or an invalid colour");
    }
    return ConeDetectorSim(std::move(options), std::move(world), seed);
  }
  static Expected<ConeDetectorSim> create(Options options, const Track& track, std::uint64_t seed) {
    return create(std::move(options), world_cones(track), seed);
  }

  /// Largest number of cones one frame can hold.
  std::size_t max_output_size() const noexcept { return world_.size() + options_.max_false_positives_per_frame; }
  /// Reserves `out` so poll() never allocates into it.
  void reserve(ConeDetection& out) const { out.cones.reserve(max_output_size()); }

  /// Call every physics step; true when a frame stamped with the exact sample
  /// time was written to `out` (cones replaced). If `out` was not reserve()d,
  /// the first frame grows it once (allocation); after that poll() allocates nothing.
  bool poll(const TruthSample& truth, Reading& out) noexcept {
    double t = 0.0;
    if (!schedule_.gate(truth, &t)) return false;
    out.t_s = t;
    out.arrival_s = t + options_.schedule.latency_s;
    out.cones.clear();
    if (out.cones.capacity() < max_output_size()) out.cones.reserve(max_output_size());
    compute_sightings(truth.pose);

    // Misses, then dedup: the best (smallest range sigma) camera that saw it.
    for (int ci = 0; ci < kConeCameraCount; ++ci) {
      const ConeCameraOptions& cam = options_.camera(ci);
      for (const Candidate& c : cameras_[static_cast<std::size_t>(ci)].candidates) {
        if (c.hidden || c.d2 < cameras_[static_cast<std::size_t>(ci)].min_range2) continue;
        if (cam.miss_probability > 0.0 && rng_.bernoulli(cam.miss_probability)) continue;
        Best& b = best_[static_cast<std::size_t>(c.index)];
        const double sigma = cam.range_sigma_m(std::sqrt(c.d2));
        if (b.camera < 0 || sigma < b.sigma) b = Best{sigma, ci};
      }
    }
    for (int ci = 0; ci < kConeCameraCount; ++ci) {
      const ConeCameraOptions& cam = options_.camera(ci);
      for (const Candidate& c : cameras_[static_cast<std::size_t>(ci)].candidates) {
        Best& b = best_[static_cast<std::size_t>(c.index)];
        if (b.camera != ci) continue;
        b = Best{};  // reset for the next frame (and emit only once)
        DetectedCone d;
        const WorldCone& w = world_[static_cast<std::size_t>(c.index)];
        add_noise(cam, c.rel, d);
        d.color = report_color(w.color);
        d.false_positive = false;
        d.true_index = c.index;
        out.cones.push_back(d);
      }
    }
    add_false_positives(out);
    return true;
  }

  /// The geometry step alone (no misses, no noise, no RNG use): every cone
  /// inside a camera's FOV and range and not occluded. Replaces `out`.
  void sightings(const Pose2d& pose, std::vector<ConeSighting>& out) noexcept {
    out.clear();
    compute_sightings(pose);
    for (int ci = 0; ci < kConeCameraCount; ++ci) {
      const Camera& cam = cameras_[static_cast<std::size_t>(ci)];
      for (const Candidate& c : cam.candidates)
        if (!c.hidden && c.d2 >= cam.min_range2)
          out.push_back(ConeSighting{c.index, static_cast<ConeCamera>(ci), std::sqrt(c.d2), c.rel});
    }
  }

  const Options& options() const noexcept { return options_; }
  const std::vector<WorldCone>& world() const noexcept { return world_; }
  const SensorSchedule& schedule() const noexcept { return schedule_; }
  PollError last_error() const noexcept { return schedule_.last_error(); }

 private:
  ConeDetectorSim(Options options, std::vector<WorldCone> world, std::uint64_t seed)
      : options_(std::move(options)),
        schedule_(options_.schedule),
        rng_(derive_seed(seed, kSeedStream)),
        world_(std::move(world)) {
    cull_radius_m_ = 0.0;
    double fp_area_total = 0.0;
    for (int ci = 0; ci < kConeCameraCount; ++ci) {
      const ConeCameraOptions& cam = options_.camera(ci);
      Camera& c = cameras_[static_cast<std::size_t>(ci)];
      c.axis = Eigen::Vector2d(std::cos(cam.heading_rad), std::sin(cam.heading_rad));
      c.cos_half_fov = std::cos(0.5 * cam.fov_rad);
      c.max_range2 = cam.max_range_m * cam.max_range_m;
      c.min_range2 = cam.min_range_m * cam.min_range_m;
      c.candidates.reserve(world_.size());
      if (cam.enabled) {
        cull_radius_m_ = std::max(cull_radius_m_, cam.mount_m.norm() + cam.max_range_m);
        c.fp_area = 0.5 * cam.fov_rad * (c.max_range2 - c.min_range2);
        fp_area_total += c.fp_area;
      }
    }
    fp_area_total_ = fp_area_total;
    best_.assign(world_.size(), Best{});
  }

  struct Candidate {
    int index = -1;
    double d2 = 0.0;  ///< squared range from the mount
    Eigen::Vector2d rel = Eigen::Vector2d::Zero();  ///< cone - mount, vehicle frame
    bool hidden = false;
  };
  struct Camera {
    Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
    double cos_half_fov = 0.0, max_range2 = 0.0, min_range2 = 0.0, fp_area = 0.0;
    std::vector<Candidate> candidates;
  };
  struct Best {
    double sigma = 0.0;
    int camera = -1;
  };

  // FOV test without trig: the angle between r and the axis is <= h iff
  // r.axis >= |r| cos(h), compared in squares with the sign of cos(h).
  static bool in_fov(const Camera& cam, double rx, double ry, double d2) noexcept {
    const double x = rx * cam.axis.x() + ry * cam.axis.y();
    const double c = cam.cos_half_fov;
    if (c >= 0.0) return x >= 0.0 && x * x >= d2 * c * c;
    return x >= 0.0 || x * x <= d2 * c * c;
  }

  void compute_sightings(const Pose2d& pose) noexcept {
    const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
    const double cull2 = cull_radius_m_ * cull_radius_m_;
    for (Camera& cam : cameras_) cam.candidates.clear();
    for (std::size_t j = 0; j < world_.size(); ++j) {
      const double dx = world_[j].position.x() - pose.x, dy = world_[j].position.y() - pose.y;
      if (dx * dx + dy * dy > cull2) continue;  // early rejection before any rotation
      const double qx = cy * dx + sy * dy, qy = -sy * dx + cy * dy;  // vehicle frame
      for (int ci = 0; ci < kConeCameraCount; ++ci) {
        const ConeCameraOptions& opt = options_.camera(ci);
        if (!opt.enabled) continue;
        Camera& cam = cameras_[static_cast<std::size_t>(ci)];
        const double rx = qx - opt.mount_m.x(), ry = qy - opt.mount_m.y();
        const double d2 = rx * rx + ry * ry;
        if (d2 > cam.max_range2 || d2 <= 0.0 || !in_fov(cam, rx, ry, d2)) continue;
        cam.candidates.push_back(Candidate{static_cast<int>(j), d2, Eigen::Vector2d(rx, ry), false});
      }
    }
    if (!options_.occlusion) return;
    for (Camera& cam : cameras_) {
      auto& cs = cam.candidates;
      std::sort(cs.begin(), cs.end(), [](const Candidate& a, const Candidate& b) {
        return a.d2 < b.d2 || (a.d2 == b.d2 && a.index < b.index);
      });
      // j is hidden when the ray to its centre passes within radius of a
      // strictly nearer cone i: i.j > 0 and |i x j| / |j| < radius_i.
      for (std::size_t j = 1; j < cs.size(); ++j) {
        for (std::size_t i = 0; i < j && cs[i].d2 < cs[j].d2; ++i) {
          const double radius = world_[static_cast<std::size_t>(cs[i].index)].radius_m;
          const double dot = cs[i].rel.x() * cs[j].rel.x() + cs[i].rel.y() * cs[j].rel.y();
          const double cross = cs[i].rel.x() * cs[j].rel.y() - cs[i].rel.y() * cs[j].rel.x();
          if (dot > 0.0 && cross * cross < radius * radius * cs[j].d2) {
            cs[j].hidden = true;
            break;
          }
        }
      }
    }
  }

  // Polar noise around the camera; covariance of exactly that noise. Scalar
  // code: this runs per reported cone, also in Debug test builds.
  void add_noise(const ConeCameraOptions& cam, const Eigen::Vector2d& rel, DetectedCone& d) noexcept {
    const double dist = std::sqrt(rel.x() * rel.x() + rel.y() * rel.y());
    const double ux = rel.x() / dist, uy = rel.y() / dist;  // ray u; its normal is (-uy, ux)
    const double sr = cam.range_sigma_m(dist), st = cam.tangential_sigma_m(dist);
    const double er = sr * rng_.normal(), et = st * rng_.normal();
    d.position_m.x() = cam.mount_m.x() + rel.x() + er * ux - et * uy;
    d.position_m.y() = cam.mount_m.y() + rel.y() + er * uy + et * ux;
    const double vr = sr * sr, vt = st * st;
    d.covariance_m2(0, 0) = vr * ux * ux + vt * uy * uy;
    d.covariance_m2(1, 1) = vr * uy * uy + vt * ux * ux;
    d.covariance_m2(0, 1) = d.covariance_m2(1, 0) = (vr - vt) * ux * uy;
  }

  ConeColor report_color(ConeColor truth) noexcept {
    if (truth == ConeColor::unknown) return ConeColor::unknown;
    const double pu = options_.color_unknown_probability, pc = options_.color_confusion_probability;
    const double ps = options_.color_swap_probability;
    if (pu <= 0.0 && pc <= 0.0 && ps <= 0.0) return truth;
    const double u = rng_.uniform();
    if (u < pu) return ConeColor::unknown;
    if (u < pu + pc) {
      const auto t = static_cast<std::uint64_t>(truth);
      const std::uint64_t k = rng_.uniform_index(3);
      return static_cast<ConeColor>(k >= t ? k + 1 : k);
    }
    if (u < pu + pc + ps) {
      if (truth == ConeColor::blue) return ConeColor::yellow;
      if (truth == ConeColor::yellow) return ConeColor::blue;
    }
    return truth;
  }

  void add_false_positives(ConeDetection& out) noexcept {
    if (!(options_.false_positive_mean_per_frame > 0.0) || !(fp_area_total_ > 0.0)) return;
    const unsigned n = rng_.poisson(options_.false_positive_mean_per_frame, options_.max_false_positives_per_frame);
    for (unsigned i = 0; i < n; ++i) {
      // Camera with probability proportional to its FOV area, then uniform in the sector.
      double a = rng_.uniform() * fp_area_total_;
      int ci = 0;
      for (; ci < kConeCameraCount - 1; ++ci) {
        const Camera& c = cameras_[static_cast<std::size_t>(ci)];
        if (options_.camera(ci).enabled && a < c.fp_area) break;
        a -= c.fp_area;
      }
      if (!options_.camera(ci).enabled) ci = 0;  // only reachable with rounding; camera 0 then has area
      const ConeCameraOptions& cam = options_.camera(ci);
      const Camera& c = cameras_[static_cast<std::size_t>(ci)];
      const double range = std::sqrt(rng_.uniform(c.min_range2, c.max_range2));
      const double bearing = cam.heading_rad + (rng_.uniform() - 0.5) * cam.fov_rad;
      const Eigen::Vector2d rel(range * std::cos(bearing), range * std::sin(bearing));
      DetectedCone d;
      add_noise(cam, rel.squaredNorm() > 0.0 ? rel : Eigen::Vector2d(1e-6, 0.0), d);
      d.color = report_color(static_cast<ConeColor>(rng_.uniform_index(4)));
      d.false_positive = true;
      d.true_index = -1;
      out.cones.push_back(d);
    }
  }

  Options options_;
  SensorSchedule schedule_;
  SimRandom rng_;
  std::vector<WorldCone> world_;
  std::array<Camera, kConeCameraCount> cameras_{};
  std::vector<Best> best_;
  double cull_radius_m_ = 0.0;
  double fp_area_total_ = 0.0;
};

}  // namespace fsd::sim
