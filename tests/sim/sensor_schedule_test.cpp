// SPDX-License-Identifier: MIT
// Timing shared by all sensor simulators: exact sample times, rates, latencies,
// outages, skipped samples, rejected input; and the deterministic RNG.
#include "fsd/sim/sensor_schedule.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/sim/cone_detector_sim.hpp"
#include "fsd/sim/gnss_sim.hpp"
#include "fsd/sim/gss_sim.hpp"
#include "fsd/sim/imu_sim.hpp"
#include "fsd/sim/sim_random.hpp"

namespace fsd::sim {
namespace {

TruthSample truth_at(double t) {
  TruthSample s;
  s.t_s = t;
  s.pose = Pose2d{1.0, 2.0, 0.3};
  s.velocity_mps = Eigen::Vector2d(10.0, 0.5);
  s.yaw_rate_radps = 0.4;
  s.accel_mps2 = Eigen::Vector2d(1.0, 4.0);
  return s;
}

/// Runs `sensor` with physics step `n * dt` over [0, duration) and returns the
/// readings' (t_s, arrival_s) pairs.
template <typename Sensor>
std::vector<std::pair<double, double>> run(Sensor& sensor, double dt, double duration) {
  std::vector<std::pair<double, double>> out;
  typename Sensor::Reading r;
  for (std::int64_t n = 0; static_cast<double>(n) * dt < duration; ++n) {
    if (sensor.poll(truth_at(static_cast<double>(n) * dt), r)) out.emplace_back(r.t_s, r.arrival_s);
  }
  return out;
}

template <typename Sensor>
void expect_exact_timing(Sensor sensor, double dt) {
  const ScheduleOptions& s = sensor.options().schedule;
  const double duration = 10.0;
  const auto readings = run(sensor, dt, duration);
  // Samples k with first + k / rate < duration (all physics steps < duration).
  const auto expected_count = static_cast<std::size_t>(std::ceil((duration - s.first_sample_s) * s.rate_hz));
  ASSERT_EQ(readings.size(), expected_count) << "rate " << s.rate_hz << " dt " << dt;
  for (std::size_t k = 0; k < readings.size(); ++k) {
    const double t_k = s.first_sample_s + static_cast<double>(k) / s.rate_hz;
    EXPECT_EQ(readings[k].first, t_k) << k;  // exact, no drift
    EXPECT_EQ(readings[k].second, t_k + s.latency_s) << k;
    EXPECT_NEAR(readings[k].second - readings[k].first, s.latency_s, 1e-12);
  }
  EXPECT_EQ(sensor.schedule().skipped_samples(), 0u);
}

TEST(SensorSchedule, EverySensorFiresExactlyAtItsRateWithItsLatency) {
  for (double physics_hz : {1000.0, 600.0, 250.0}) {  // 600 Hz: sample times between steps
    const double dt = 1.0 / physics_hz;
    expect_exact_timing(GnssSim::create({}, 1).value(), dt);
    GnssSimOptions g;
    g.schedule.rate_hz = 10.0;
    g.schedule.latency_s = 0.037;
    g.schedule.first_sample_s = 0.013;
    expect_exact_timing(GnssSim::create(g, 1).value(), dt);
    ImuSimOptions i;
    i.schedule.rate_hz = 100.0;
    expect_exact_timing(ImuSim::create(i, 1).value(), dt);
    if (physics_hz >= 200.0) expect_exact_timing(ImuSim::create({}, 1).value(), dt);
    expect_exact_timing(GssSim::create({}, 1).value(), dt);
    expect_exact_timing(ConeDetectorSim::create({}, std::vector<WorldCone>{}, 1).value(), dt);
  }
}

TEST(SensorSchedule, AccumulatedPhysicsClockStillGivesExactCount) {
  // t += dt drifts below the exact sample times; the tolerance absorbs it.
  ImuSim imu = ImuSim::create({}, 3).value();
  ImuReading r;
  double t = 0.0;
  std::size_t n = 0;
  for (int i = 0; i < 10000; ++i, t += 0.001)
    if (imu.poll(truth_at(t), r)) {
      EXPECT_EQ(r.t_s, static_cast<double>(n) / 200.0);
      ++n;
    }
  EXPECT_EQ(n, 2000u);
}

TEST(SensorSchedule, PhysicsSlowerThanSensorSkipsAndCountsSamples) {
  ImuSim imu = ImuSim::create({}, 3).value();  // 200 Hz
  ImuReading r;
  std::size_t n = 0;
  for (int i = 0; i < 100; ++i)  // 100 Hz physics over 1 s
    if (imu.poll(truth_at(i * 0.01), r)) {
      EXPECT_EQ(r.t_s, (2 * i) / 200.0);  // the latest sample time reached
      ++n;
    }
  EXPECT_EQ(n, 100u);
  EXPECT_EQ(imu.schedule().skipped_samples(), 99u);  // every odd sample of [0, 0.99]
}

TEST(SensorSchedule, OutagesHonouredAndReadingsResume) {
  GssSimOptions o;
  o.schedule.outages = {{2.0, 3.5}, {7.25, 7.5}};
  GssSim gss = GssSim::create(o, 5).value();
  const auto readings = run(gss, 0.001, 10.0);
  EXPECT_EQ(readings.size(), 1000u - 150u - 25u);
  for (const auto& [t, arrival] : readings) {
    EXPECT_FALSE(t >= 2.0 && t < 3.5) << t;
    EXPECT_FALSE(t >= 7.25 && t < 7.5) << t;
  }
  // First reading after each outage is exactly at its end (half-open interval).
  auto first_after = [&](double t0) {
    for (const auto& r : readings)
      if (r.first >= t0) return r.first;
    return -1.0;
  };
  EXPECT_EQ(first_after(2.0), 3.5);
  EXPECT_EQ(first_after(7.25), 7.5);
  EXPECT_EQ(first_after(1.99), 1.99);
  EXPECT_EQ(gss.schedule().outage_samples(), 175u);
}

TEST(SensorSchedule, SampleTimesAreComputedFromTheIndex) {
  ScheduleOptions o;
  o.rate_hz = 3.0;  // 1/3 is not representable: accumulation would drift
  SensorSchedule s(o);
  double t = 0.0;
  bool outage = false;
  for (std::int64_t k = 0; k < 30000; ++k) {
    ASSERT_TRUE(s.due(static_cast<double>(k) / 3.0, &t, &outage));
    ASSERT_EQ(t, static_cast<double>(k) / 3.0);
    ASSERT_FALSE(s.due(static_cast<double>(k) / 3.0 + 0.1, &t, &outage));
  }
  EXPECT_EQ(s.skipped_samples(), 0u);
}

TEST(SensorSchedule, RejectsNonFiniteAndBackwardsTimeWithoutStateChange) {
  GnssSim gnss = GnssSim::create({}, 9).value();
  GnssReading r;
  ASSERT_TRUE(gnss.poll(truth_at(0.0), r));
  EXPECT_EQ(gnss.last_error(), PollError::none);
  ASSERT_TRUE(gnss.poll(truth_at(0.05), r));
  TruthSample bad = truth_at(0.1);
  bad.velocity_mps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(gnss.poll(bad, r));
  EXPECT_EQ(gnss.last_error(), PollError::non_finite_input);
  EXPECT_EQ(to_string(gnss.last_error()), "non_finite_input");
  bad = truth_at(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(gnss.poll(bad, r));
  EXPECT_EQ(gnss.last_error(), PollError::non_finite_input);
  EXPECT_FALSE(gnss.poll(truth_at(0.01), r));  // older than 0.05
  EXPECT_EQ(gnss.last_error(), PollError::time_went_backwards);
  EXPECT_EQ(r.t_s, 0.05);  // output untouched by rejected polls
  // The rejected polls did not consume the sample at 0.1.
  ASSERT_TRUE(gnss.poll(truth_at(0.1), r));
  EXPECT_EQ(r.t_s, 0.1);
  EXPECT_EQ(gnss.last_error(), PollError::none);
}

TEST(SensorSchedule, InvalidOptionsNameTheField) {
  std::string why;
  ScheduleOptions s;
  s.rate_hz = 0.0;
  EXPECT_FALSE(s.valid(&why, "schedule."));
  EXPECT_EQ(why, "schedule.rate_hz must be finite and > 0");
  s = {};
  s.latency_s = -0.1;
  EXPECT_FALSE(s.valid(&why));
  EXPECT_NE(why.find("latency_s"), std::string::npos);
  s = {};
  s.first_sample_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.valid(&why));
  EXPECT_NE(why.find("first_sample_s"), std::string::npos);
  s = {};
  s.outages = {{0.0, 1.0}, {3.0, 2.0}};
  EXPECT_FALSE(s.valid(&why));
  EXPECT_NE(why.find("outages[1]"), std::string::npos) << why;
  EXPECT_TRUE(ScheduleOptions{}.valid(&why));

  // No sensor is made from invalid options; the error names the field.
  ImuSimOptions io;
  io.schedule.rate_hz = -1.0;
  auto created = ImuSim::create(io, 1);
  ASSERT_FALSE(created.has_value());
  EXPECT_EQ(created.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(created.error().message().find("ImuSimOptions: schedule.rate_hz"), std::string::npos)
      << created.error().message();
  GnssSimOptions go;
  go.position_sigma_m = -1.0;
  EXPECT_FALSE(GnssSim::create(go, 1));
  EXPECT_TRUE(ImuSim::create({}, 1).has_value());
}

TEST(SensorSchedule, PollIsAllocationFree) {
  GnssSim gnss = GnssSim::create({}, 1).value();
  ImuSim imu = ImuSim::create({}, 1).value();
  GssSim gss = GssSim::create({}, 1).value();
  GnssReading g;
  ImuReading i;
  GssReading s;
  std::size_t n = 0;
  fsd::testing::AllocationCounter counter;
  for (int k = 0; k < 5000; ++k) {
    const TruthSample t = truth_at(k * 0.001);
    n += gnss.poll(t, g) + imu.poll(t, i) + gss.poll(t, s);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(n, 100u + 1000u + 500u);
}

TEST(SimRandom, DeterministicAndSeedDependent) {
  SimRandom a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    EXPECT_EQ(x, y);
    differs |= x != z;
  }
  EXPECT_TRUE(differs);
  EXPECT_NE(derive_seed(1, GnssSim::kSeedStream), derive_seed(1, ImuSim::kSeedStream));
  EXPECT_NE(derive_seed(1, GnssSim::kSeedStream), derive_seed(2, GnssSim::kSeedStream));
}

TEST(SimRandom, DistributionsMatchTheirMoments) {
  SimRandom r(7);
  const int n = 200000;
  double s1 = 0, s2 = 0, u1 = 0, u2 = 0, p1 = 0, p2 = 0;
  int hits = 0;
  std::array<int, 3> idx{};
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s1 += x;
    s2 += x * x;
    const double u = r.uniform();
    ASSERT_TRUE(u >= 0.0 && u < 1.0);
    u1 += u;
    u2 += u * u;
    const double k = r.poisson(1.5, 1000);
    p1 += k;
    p2 += k * k;
    hits += r.bernoulli(0.3);
    ++idx[r.uniform_index(3)];
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.01);
  EXPECT_NEAR(u1 / n, 0.5, 0.003);
  EXPECT_NEAR(u2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(p1 / n, 1.5, 0.015);
  EXPECT_NEAR(p2 / n - (p1 / n) * (p1 / n), 1.5, 0.03);
  EXPECT_NEAR(hits / double(n), 0.3, 0.004);
  for (int c : idx) EXPECT_NEAR(c / double(n), 1.0 / 3.0, 0.004);
  EXPECT_EQ(r.poisson(50.0, 3), 3u);  // clamp
  EXPECT_EQ(r.poisson(0.0, 3), 0u);
}

}  // namespace
}  // namespace fsd::sim
