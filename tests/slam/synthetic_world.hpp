// SPDX-License-Identifier: MIT
#pragma once
// A small synthetic world for the unit tests: a curvy closed lane with cones
// on both sides, a car driving its centreline, and a cone sensor with known
// noise (independent of fsd::sim, so the unit tests stay fast).
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fsd/slam.hpp"

namespace slam_test {

/// A filter on options the test means to be valid: an error is thrown (gtest reports
/// it as a failure of the test) instead of a filter on other options.
template <typename Slam = fsd::slam::FastSlam>
Slam make_filter(const fsd::slam::FastSlamOptions& o) {
  auto f = Slam::create(o);
  if (!f) throw std::invalid_argument(f.error().message());
  return std::move(f).value();
}

struct TrueObservation {
  fsd::slam::ConeObservation obs;
  int true_index = -1;
};

struct World {
  std::vector<Eigen::Vector2d> centre;  // closed polyline, ~0.1 m spacing
  std::vector<double> s;                // arc length at each centre point
  std::vector<Eigen::Vector2d> cones;
  std::vector<fsd::ConeColor> colors;
  double length = 0;

  /// Oval of radius r0 with a wobble (curvy but unique everywhere).
  static World loop(double r0 = 30.0, double wobble = 6.0, double cone_spacing = 4.0, double half_width = 1.6) {
    World w;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * std::numbers::pi * i / n;
      const double r = r0 + wobble * std::sin(3.0 * t) + 0.5 * wobble * std::cos(5.0 * t);
      w.centre.emplace_back(1.3 * r * std::cos(t), r * std::sin(t));
    }
    w.s.push_back(0.0);
    for (int i = 1; i <= n; ++i) w.s.push_back(w.s.back() + (w.centre[i % n] - w.centre[i - 1]).norm());
    w.length = w.s.back();
    for (double d = 0.0; d + 0.5 * cone_spacing < w.length; d += cone_spacing) {
      const fsd::Pose2d p = w.pose_at(d);
      w.cones.push_back(p.transform(Eigen::Vector2d(0, half_width)));
      w.colors.push_back(fsd::ConeColor::blue);
      w.cones.push_back(p.transform(Eigen::Vector2d(0, -half_width)));
      w.colors.push_back(fsd::ConeColor::yellow);
    }
    return w;
  }

  fsd::Pose2d pose_at(double d) const {
    d = std::fmod(d, length);
    if (d < 0) d += length;
    std::size_t lo = 0, hi = s.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (s[mid] <= d ? lo : hi) = mid;
    }
    const Eigen::Vector2d a = centre[lo % centre.size()], b = centre[hi % centre.size()];
    const double f = (d - s[lo]) / std::max(1e-9, s[hi] - s[lo]);
    const Eigen::Vector2d p = a + f * (b - a);
    return {p.x(), p.y(), std::atan2(b.y() - a.y(), b.x() - a.x())};
  }

  std::vector<fsd::Coned> as_cones() const {
    std::vector<fsd::Coned> out;
    for (std::size_t i = 0; i < cones.size(); ++i) {
      fsd::Coned c;
      c.position = cones[i];
      c.color = colors[i];
      out.push_back(c);
    }
    return out;
  }
};

struct Sensor {
  double min_range = 1.0, max_range = 12.0, fov = 125.0 * std::numbers::pi / 180.0;
  double sigma0 = 0.03, sigma_per_m = 0.01, miss = 0.05;
};

/// Noisy detections (vehicle frame) of `cones` from the true pose.
inline std::vector<TrueObservation> observe(const std::vector<Eigen::Vector2d>& cones,
                                            const std::vector<fsd::ConeColor>& colors, const fsd::Pose2d& truth,
                                            fsd::slam::SlamRandom& rng, const Sensor& s = {}) {
  std::vector<TrueObservation> out;
  for (std::size_t i = 0; i < cones.size(); ++i) {
    const Eigen::Vector2d v = truth.inverse_transform(cones[i]);
    const double d = v.norm();
    if (d < s.min_range || d > s.max_range || std::abs(std::atan2(v.y(), v.x())) > 0.5 * s.fov) continue;
    if (rng.uniform() < s.miss) continue;
    const double sig = s.sigma0 + s.sigma_per_m * d;
    TrueObservation o;
    o.obs.position_m = v + Eigen::Vector2d(rng.normal(sig), rng.normal(sig));
    o.obs.covariance_m2 = Eigen::Matrix2d::Identity() * sig * sig;
    o.obs.color = colors[i];
    o.true_index = static_cast<int>(i);
    out.push_back(o);
  }
  return out;
}

inline std::vector<fsd::slam::ConeObservation> strip(const std::vector<TrueObservation>& t) {
  std::vector<fsd::slam::ConeObservation> o;
  for (const auto& x : t) o.push_back(x.obs);
  return o;
}

}  // namespace slam_test
