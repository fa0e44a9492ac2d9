// SPDX-License-Identifier: MIT
#pragma once
// All sensor simulators of the car together: polled every physics step, their
// readings queued until their arrival time and then handed to the driver.
#include <cstdint>
#include <string>
#include <vector>

#include "fsd/sim/cone_detector_sim.hpp"
#include "fsd/sim/gnss_sim.hpp"
#include "fsd/sim/gss_sim.hpp"
#include "fsd/sim/imu_sim.hpp"

namespace fsd::sim {

struct SensorSuiteOptions {
  GnssSimOptions gnss{};
  ImuSimOptions imu{};
  GssSimOptions gss{};
  ConeDetectorSimOptions cones{};

  bool valid(std::string* why = nullptr) const {
    std::string w;
    auto fail = [&](const char* name) {
      if (why) *why = std::string(name) + "." + w;
      return false;
    };
    if (!gnss.valid(&w)) return fail("gnss");
    if (!imu.valid(&w)) return fail("imu");
    if (!gss.valid(&w)) return fail("gss");
    if (!cones.valid(&w)) return fail("cones");
    return true;
  }
};

/// Readings that became available (arrival_s <= now) since the last delivery.
struct SensorFrame {
  std::vector<GnssReading> gnss;
  std::vector<ImuReading> imu;
  std::vector<GssReading> gss;
  std::vector<ConeDetection> cones;
  void clear() noexcept {
    gnss.clear();
    imu.clear();
    gss.clear();
    cones.clear();
  }
};

/// Latest values, for the log: what each sensor last delivered.
struct SensorHealth {
  double gnss_t_s = -1.0, imu_t_s = -1.0, gss_t_s = -1.0, cones_t_s = -1.0;
  GnssFix gnss_fix = GnssFix::rtk;
  Eigen::Vector2d gnss_position_m = Eigen::Vector2d::Zero();
  double gss_vx_mps = 0.0;
  double imu_yaw_rate_radps = 0.0;
  int cones_seen = 0;         ///< cones in the latest detector frame
  int false_cones_seen = 0;   ///< of them: not a real cone
  int wrong_colour_seen = 0;  ///< of them: a real cone reported with another known colour
};

class SensorSuite {
 public:
  /// Every sensor with its own stream of `seed`; invalid options (the error names the
  /// sensor and the field) or a non-finite world cone are an error.
  static Expected<SensorSuite> create(const SensorSuiteOptions& o, std::vector<WorldCone> world,
                                      std::uint64_t seed) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "SensorSuiteOptions: " + why);
    auto gnss = GnssSim::create(o.gnss, seed);
    auto imu = ImuSim::create(o.imu, seed);
    auto gss = GssSim::create(o.gss, seed);
    auto cones = ConeDetectorSim::create(o.cones, std::move(world), seed);
    if (!gnss) return gnss.error();
    if (!imu) return imu.error();
    if (!gss) return gss.error();
    if (!cones) return cones.error();
    return SensorSuite(std::move(*gnss), std::move(*imu), std::move(*gss), std::move(*cones));
  }

  /// Samples every sensor whose sample time has come.
  void poll(const TruthSample& truth) {
    if (gnss_.poll(truth, gnss_scratch_)) pending_.gnss.push_back(gnss_scratch_);
    if (imu_.poll(truth, imu_scratch_)) pending_.imu.push_back(imu_scratch_);
    if (gss_.poll(truth, gss_scratch_)) pending_.gss.push_back(gss_scratch_);
    if (cones_.poll(truth, cone_scratch_)) pending_.cones.push_back(cone_scratch_);
  }

  /// Moves readings with arrival_s <= now into `out` (cleared first), in order.
  void deliver(double now_s, SensorFrame& out) {
    out.clear();
    move_arrived(pending_.gnss, out.gnss, now_s);
    move_arrived(pending_.imu, out.imu, now_s);
    move_arrived(pending_.gss, out.gss, now_s);
    move_arrived(pending_.cones, out.cones, now_s);
    if (!out.gnss.empty()) {
      health_.gnss_t_s = out.gnss.back().t_s;
      health_.gnss_fix = out.gnss.back().fix;
      health_.gnss_position_m = out.gnss.back().position_m;
    }
    if (!out.imu.empty()) {
      health_.imu_t_s = out.imu.back().t_s;
      health_.imu_yaw_rate_radps = out.imu.back().yaw_rate_radps;
    }
    if (!out.gss.empty()) {
      health_.gss_t_s = out.gss.back().t_s;
      health_.gss_vx_mps = out.gss.back().velocity_mps.x();
    }
    if (!out.cones.empty()) {
      health_.cones_t_s = out.cones.back().t_s;
      count_frame(out.cones.back());
    }
  }

  const SensorHealth& health() const noexcept { return health_; }
  /// The cones the detector sees (DetectedCone::true_index points into it).
  const std::vector<WorldCone>& world() const noexcept { return cones_.world(); }

 private:
  /// The latest frame's figures for the log; "unknown" is no colour, not a wrong one.
  void count_frame(const ConeDetection& frame) noexcept {
    const std::vector<WorldCone>& world = cones_.world();
    health_.cones_seen = static_cast<int>(frame.cones.size());
    health_.false_cones_seen = 0;
    health_.wrong_colour_seen = 0;
    for (const DetectedCone& c : frame.cones) {
      const bool real = !c.false_positive && c.true_index >= 0 && static_cast<std::size_t>(c.true_index) < world.size();
      if (!real) {
        ++health_.false_cones_seen;
      } else if (c.color != ConeColor::unknown && c.color != world[static_cast<std::size_t>(c.true_index)].color) {
        ++health_.wrong_colour_seen;
      }
    }
  }

  SensorSuite(GnssSim gnss, ImuSim imu, GssSim gss, ConeDetectorSim cones)
      : gnss_(std::move(gnss)), imu_(std::move(imu)), gss_(std::move(gss)), cones_(std::move(cones)) {
    cones_.reserve(cone_scratch_);
    pending_.gnss.reserve(8);
    pending_.imu.reserve(32);
    pending_.gss.reserve(16);
    pending_.cones.reserve(8);
  }

  template <typename R>
  static void move_arrived(std::vector<R>& pending, std::vector<R>& out, double now_s) {
    std::size_t k = 0;
    while (k < pending.size() && pending[k].arrival_s <= now_s + 1e-12) ++k;
    for (std::size_t i = 0; i < k; ++i) out.push_back(std::move(pending[i]));
    pending.erase(pending.begin(), pending.begin() + static_cast<long>(k));
  }

  GnssSim gnss_;
  ImuSim imu_;
  GssSim gss_;
  ConeDetectorSim cones_;
  GnssReading gnss_scratch_;
  ImuReading imu_scratch_;
  GssReading gss_scratch_;
  ConeDetection cone_scratch_;
  SensorFrame pending_;
  SensorHealth health_;
};

}  // namespace fsd::sim
