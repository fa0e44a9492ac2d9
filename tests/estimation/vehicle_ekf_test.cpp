// SPDX-License-Identifier: MIT
// VehicleEkf: gating, bad input, initialisation, out-of-sequence processing,
// health monitors, fallback modes and the allocation-free hot path.
#include "fsd/estimation/vehicle_ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "alloc_counter.hpp"
#include "synthetic.hpp"

namespace fe = fsd::estimation;
using fe::SensorId;
using fe::UpdateStatus;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Run {
  std::vector<fe::test::TruthPoint> truth;
  std::vector<fe::SensorSample> samples;
};

const Run& short_run() {
  static const Run r = [] {
    fe::test::DriveOptions o;
    o.duration_s = 4.0;
    Run run;
    run.truth = fe::test::drive(o);
    run.samples = fe::test::sensors(run.truth, 11);
    return run;
  }();
  return r;
}

fe::VehicleEkf started(const fe::VehicleEkfOptions& o = {}, double until_s = 2.0) {
  fe::VehicleEkf ekf(o);
  const auto& run = short_run();
  const auto& x0 = run.truth.front().x;
  EXPECT_TRUE(ekf.initialize({x0[0], x0[1], x0[2]}, 0.0, x0[3]).ok());
  for (const auto& s : run.samples) {
    if (fe::sample_time(s) > until_s) break;
    (void)ekf.process(s);
  }
  return ekf;
}

void expect_same_state(const fe::VehicleEkf& a, const fe::VehicleEstimate& b, const char* what) {
  const fe::VehicleEstimate e = a.estimate();
  EXPECT_EQ(e.x, b.x) << what;
  EXPECT_EQ(e.P, b.P) << what;
  EXPECT_EQ(e.t_s, b.t_s) << what;
}

// A GNSS fix at the filter's own time, `sigmas` standard deviations (of S) away.
fe::GnssPositionSample fix_at_sigma(const fe::VehicleEkf& ekf, double sigmas) {
  fe::GnssPositionSample g;
  g.t_s = ekf.time_s();
  const Eigen::Matrix2d S = ekf.filter().P().topLeftCorner<2, 2>() + g.cov_m2;
  const Eigen::Matrix2d L = S.llt().matrixL();
  g.position_m = ekf.filter().x().head<2>() + L * Eigen::Vector2d(sigmas, 0.0);
  return g;
}

}  // namespace

TEST(EstimationVehicleEkf, OptionsValidation) {
  EXPECT_TRUE(fe::VehicleEkfOptions{}.valid());
  auto bad = [](auto mutate, const char* needle) {
    fe::VehicleEkfOptions o;
    mutate(o);
    const auto r = fe::VehicleEkf::create(o);
    ASSERT_FALSE(r.has_value()) << needle;
    EXPECT_EQ(r.error().code(), fsd::StatusCode::invalid_argument);
    EXPECT_NE(r.error().message().find(needle), std::string::npos) << r.error().message();
  };
  bad([](auto& o) { o.gate_probability[2] = 0.0; }, "gate_probability");
  bad([](auto& o) { o.gate_probability[0] = kNaN; }, "gate_probability");
  bad([](auto& o) { o.timeout_s[3] = -1.0; }, "timeout_s");
  bad([](auto& o) { o.oosm_horizon_s = kInf; }, "oosm_horizon_s");
  bad([](auto& o) { o.history_capacity = 0; }, "history_capacity");
  bad([](auto& o) { o.rigid_body_noise.accel_m2ps5 = -1.0; }, "process noise");
  bad([](auto& o) { o.lr_m = 2.0; }, "lr_m");
  bad([](auto& o) { o.max_predict_step_s = 0.1; }, "max_predict_step_s");
  bad([](auto& o) { o.kinematic_max_speed_mps = kNaN; }, "kinematic_max_speed_mps");
  bad([](auto& o) { o.init_speed_std_mps = 0.0; }, "init_");
  EXPECT_TRUE(fe::VehicleEkf::create(fe::VehicleEkfOptions{}).has_value());
}

TEST(EstimationVehicleEkf, GateThresholdsAreChiSquare) {
  const fe::VehicleEkf ekf;
  EXPECT_NEAR(ekf.gate(SensorId::gnss_position), -2.0 * std::log(1.0 - 0.999), 1e-6);
  EXPECT_NEAR(ekf.gate(SensorId::imu_yaw_rate), 10.827566, 1e-5);
  fe::VehicleEkfOptions o;
  o.gate_probability[static_cast<int>(SensorId::gss)] = 1.0;
  EXPECT_EQ(fe::VehicleEkf(o).gate(SensorId::gss), kInf);
  EXPECT_TRUE(std::isnan(ekf.gate(static_cast<SensorId>(42))));
}

TEST(EstimationVehicleEkf, TenSigmaFixRejectedTwoSigmaAccepted) {
  fe::VehicleEkf ekf = started();
  const fe::VehicleEstimate before = ekf.estimate();
  const auto r10 = ekf.process(fix_at_sigma(ekf, 10.0));
  EXPECT_EQ(r10.status, UpdateStatus::rejected_gate);
  EXPECT_NEAR(r10.nis, 100.0, 1e-6);
  expect_same_state(ekf, before, "10 sigma fix");
  const auto r2 = ekf.process(fix_at_sigma(ekf, 2.0));
  EXPECT_EQ(r2.status, UpdateStatus::accepted);
  EXPECT_NEAR(r2.nis, 4.0, 1e-6);
  EXPECT_NE(ekf.estimate().x, before.x);
}

TEST(EstimationVehicleEkf, ConsistentFixesAreRarelyRejected) {
  fe::VehicleEkfOptions o;
  o.history_capacity = 4;  // cheap copies
  const fe::VehicleEkf base = started(o);
  const Eigen::Matrix2d R = fe::GnssPositionSample{}.cov_m2;
  const Eigen::Matrix2d S = base.filter().P().topLeftCorner<2, 2>() + R;
  const Eigen::Matrix2d L = S.llt().matrixL();
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(0.0, 1.0);
  int rejected = 0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    fe::VehicleEkf ekf = base;
    fe::GnssPositionSample fix;
    fix.t_s = ekf.time_s();
    fix.position_m = ekf.filter().x().head<2>() + L * Eigen::Vector2d(g(rng), g(rng));
    rejected += ekf.process(fix).status == UpdateStatus::rejected_gate;
  }
  EXPECT_LE(rejected, n * 3 / 1000);  // 0.1 % expected at 99.9 %
  EXPECT_GE(rejected, 1);             // and the gate does act
}

TEST(EstimationVehicleEkf, NonFiniteFieldsAreRejectedAndStateUntouched) {
  fe::VehicleEkf ekf = started();
  const fe::VehicleEstimate before = ekf.estimate();
  const double t = ekf.time_s() + 0.01;
  std::vector<std::pair<fe::SensorSample, const char*>> bad;
  for (double v : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 2; ++i) {
      fe::GnssPositionSample gp{t, {1, 1}, Eigen::Matrix2d::Identity()};
      gp.position_m[i] = v;
      bad.emplace_back(gp, "gnss position");
      fe::GnssVelocitySample gv{t, {1, 1}, Eigen::Matrix2d::Identity()};
      gv.velocity_mps[i] = v;
      bad.emplace_back(gv, "gnss velocity");
      fe::ImuAccelSample ia{t, {1, 1}, Eigen::Matrix2d::Identity()};
      ia.accel_mps2[i] = v;
      bad.emplace_back(ia, "imu accel");
      fe::GssSample gs{t, {1, 1}, Eigen::Matrix2d::Identity()};
      gs.velocity_mps[i] = v;
      bad.emplace_back(gs, "gss");
    }
    for (int i = 0; i < 4; ++i) {
      fe::GnssPositionSample gp{t, {1, 1}, Eigen::Matrix2d::Identity()};
      gp.cov_m2(i / 2, i % 2) = v;
      bad.emplace_back(gp, "gnss position cov");
      fe::GssSample gs{t, {1, 1}, Eigen::Matrix2d::Identity()};
      gs.cov_m2ps2(i / 2, i % 2) = v;
      bad.emplace_back(gs, "gss cov");
      fe::ImuAccelSample ia{t, {1, 1}, Eigen::Matrix2d::Identity()};
      ia.cov_m2ps4(i / 2, i % 2) = v;
      bad.emplace_back(ia, "imu cov");
      fe::GnssVelocitySample gv{t, {1, 1}, Eigen::Matrix2d::Identity()};
      gv.cov_m2ps2(i / 2, i % 2) = v;
      bad.emplace_back(gv, "gnss velocity cov");
    }
    bad.emplace_back(fe::GnssHeadingSample{t, v, 1e-4}, "heading");
    bad.emplace_back(fe::GnssHeadingSample{t, 0.1, v}, "heading var");
    bad.emplace_back(fe::ImuYawRateSample{t, v, 1e-4}, "yaw rate");
    bad.emplace_back(fe::ImuYawRateSample{t, 0.1, v}, "yaw rate var");
    bad.emplace_back(fe::SteeringSample{t, v}, "steering");
    bad.emplace_back(fe::ImuYawRateSample{v, 0.1, 1e-4}, "timestamp");
    bad.emplace_back(fe::GssSample{v, {1, 1}, Eigen::Matrix2d::Identity()}, "timestamp");
  }
  // Impossible covariances.
  bad.emplace_back(fe::GnssPositionSample{t, {1, 1}, -Eigen::Matrix2d::Identity()}, "negative cov");
  bad.emplace_back(fe::ImuYawRateSample{t, 0.1, 0.0}, "zero variance");
  Eigen::Matrix2d asym = Eigen::Matrix2d::Identity();
  asym(0, 1) = 0.5;
  bad.emplace_back(fe::GssSample{t, {1, 1}, asym}, "asymmetric cov");
  bad.emplace_back(fe::SteeringSample{t, 2.0}, "impossible steering");
  for (const auto& [s, what] : bad) {
    const auto r = ekf.process(s);
    EXPECT_EQ(r.status, UpdateStatus::rejected_invalid) << what;
    EXPECT_STRNE(r.reason, "") << what;
    expect_same_state(ekf, before, what);
  }
  EXPECT_TRUE(ekf.health(SensorId::gss)->last_invalid);
  EXPECT_GE(ekf.health(SensorId::gss)->rejected_invalid, 9u);
}

TEST(EstimationVehicleEkf, UnknownSensorIdIsRejected) {
  fe::VehicleEkf ekf = started();
  const fe::VehicleEstimate before = ekf.estimate();
  fe::RawSample raw;
  raw.sensor = static_cast<SensorId>(42);
  raw.t_s = ekf.time_s() + 0.01;
  const auto r = ekf.process(raw);
  EXPECT_EQ(r.status, UpdateStatus::rejected_invalid);
  EXPECT_STREQ(r.reason, "unknown sensor id");
  expect_same_state(ekf, before, "unknown id");
  EXPECT_EQ(ekf.health(static_cast<SensorId>(42)), nullptr);
  EXPECT_EQ(fe::to_string(static_cast<SensorId>(42)), "unknown_sensor");
  // A known raw sample works like the typed one.
  raw.sensor = SensorId::imu_yaw_rate;
  raw.value = {ekf.estimate().yaw_rate_radps(), 0.0};
  raw.cov = {1e-4, 0, 0, 0};
  EXPECT_EQ(ekf.process(raw).status, UpdateStatus::accepted);
}

TEST(EstimationVehicleEkf, TimestampFarAheadIsRejected) {
  fe::VehicleEkf ekf = started();
  const fe::VehicleEstimate before = ekf.estimate();
  const auto r = ekf.process(fe::ImuYawRateSample{ekf.time_s() + 1e6, 0.0, 1e-4});
  EXPECT_EQ(r.status, UpdateStatus::rejected_invalid);
  expect_same_state(ekf, before, "far future");
}

TEST(EstimationVehicleEkf, InitialisesFromFirstGnssFix) {
  fe::VehicleEkf ekf;
  EXPECT_FALSE(ekf.initialized());
  EXPECT_EQ(ekf.process(fe::ImuYawRateSample{0.0, 0.1, 1e-4}).status, UpdateStatus::rejected_uninitialized);
  EXPECT_EQ(ekf.process(fe::GnssHeadingSample{0.0, 0.1, 1e-4}).status, UpdateStatus::rejected_uninitialized);
  EXPECT_EQ(ekf.process(fe::SteeringSample{0.0, 0.05}).status, UpdateStatus::buffered);
  const auto r = ekf.process(fe::GnssPositionSample{0.01, {12.0, -3.0}, Eigen::Matrix2d::Identity() * 4e-4});
  EXPECT_EQ(r.status, UpdateStatus::accepted);
  ASSERT_TRUE(ekf.initialized());
  EXPECT_EQ(ekf.estimate().X_m(), 12.0);
  EXPECT_EQ(ekf.estimate().Y_m(), -3.0);
  EXPECT_EQ(ekf.estimate().P(0, 0), 4e-4);
  EXPECT_EQ(ekf.time_s(), 0.01);
  // Heading is unknown: the first heading sample is accepted and fixes it.
  EXPECT_EQ(ekf.process(fe::GnssHeadingSample{0.02, 2.5, 1e-4}).status, UpdateStatus::accepted);
  EXPECT_NEAR(ekf.estimate().yaw_rad(), 2.5, 1e-3);
}

TEST(EstimationVehicleEkf, InitialisesFromPose) {
  fe::VehicleEkf ekf;
  EXPECT_FALSE(ekf.initialize({kNaN, 0, 0}, 0.0).ok());
  EXPECT_FALSE(ekf.initialized());
  ASSERT_TRUE(ekf.initialize({1.0, 2.0, 7.0}, 5.0).ok());
  EXPECT_EQ(ekf.estimate().X_m(), 1.0);
  EXPECT_NEAR(ekf.estimate().yaw_rad(), fsd::wrap_angle(7.0), 1e-15);
  EXPECT_EQ(ekf.time_s(), 5.0);
  EXPECT_EQ(ekf.estimate().vx_mps(), 0.0);
  // Older samples than the initialisation are stale.
  EXPECT_EQ(ekf.process(fe::ImuYawRateSample{4.9, 0.0, 1e-4}).status, UpdateStatus::rejected_stale);
}

TEST(EstimationVehicleEkf, LateGnssInsideHorizonEqualsInOrder) {
  const auto& run = short_run();
  const auto& x0 = run.truth.front().x;
  fe::VehicleEkf in_order, late;
  ASSERT_TRUE(in_order.initialize({x0[0], x0[1], x0[2]}, 0.0, x0[3]).ok());
  ASSERT_TRUE(late.initialize({x0[0], x0[1], x0[2]}, 0.0, x0[3]).ok());
  for (const auto& s : run.samples) (void)in_order.process(s);
  // Every GNSS sample arrives 100 ms late: after the IMU/GSS samples of the next 100 ms.
  // (std::sort with the original index as tie-break: std::stable_sort's
  // nothrow temporary buffer trips ASan with the test allocation counter.)
  std::vector<std::tuple<double, std::size_t, fe::SensorSample>> arrivals;
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const auto& s = run.samples[i];
    const SensorId id = fe::sample_sensor(s);
    const bool gnss = id == SensorId::gnss_position || id == SensorId::gnss_heading || id == SensorId::gnss_velocity;
    arrivals.emplace_back(fe::sample_time(s) + (gnss ? 0.1 + 1e-6 : 0.0), i, s);
  }
  std::sort(arrivals.begin(), arrivals.end(), [](const auto& a, const auto& b) {
    return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) < std::get<0>(b) : std::get<1>(a) < std::get<1>(b);
  });
  int replays = 0;
  for (const auto& [arrival, index, s] : arrivals) {
    const auto r = late.process(s);
    replays += r.replayed > 0;
    EXPECT_NE(r.status, UpdateStatus::rejected_stale);
  }
  EXPECT_GT(replays, 50);
  const auto a = in_order.estimate(), b = late.estimate();
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((a.P - b.P).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(in_order.health(SensorId::gnss_position)->accepted, late.health(SensorId::gnss_position)->accepted);
}

TEST(EstimationVehicleEkf, SampleOlderThanHorizonIsStale) {
  fe::VehicleEkf ekf = started();
  const fe::VehicleEstimate before = ekf.estimate();
  const auto r = ekf.process(fe::GnssPositionSample{ekf.time_s() - 0.6, {0, 0}, Eigen::Matrix2d::Identity()});
  EXPECT_EQ(r.status, UpdateStatus::rejected_stale);
  expect_same_state(ekf, before, "stale");
  EXPECT_EQ(ekf.health(SensorId::gnss_position)->rejected_stale, 1u);
  // Capacity smaller than the horizon: old-but-inside-horizon is stale too.
  fe::VehicleEkfOptions o;
  o.history_capacity = 10;
  fe::VehicleEkf small = started(o);
  EXPECT_EQ(small.buffered(), 10u);
  EXPECT_EQ(small.process(fe::ImuYawRateSample{small.time_s() - 0.3, 0.0, 1e-4}).status,
            UpdateStatus::rejected_stale);
}

TEST(EstimationVehicleEkf, HeadingJumpIsDetected) {
  fe::VehicleEkf ekf = started();
  const double t = ekf.time_s() + 0.05;
  const double yaw = ekf.estimate().yaw_rad() + ekf.estimate().yaw_rate_radps() * 0.05;
  const auto r = ekf.process(fe::GnssHeadingSample{t, fsd::wrap_angle(yaw + 1.0), 2.5e-5});
  EXPECT_EQ(r.status, UpdateStatus::rejected_unhealthy);
  EXPECT_TRUE(ekf.health(SensorId::gnss_heading)->heading_jump);
}

TEST(EstimationVehicleEkf, StuckGssIsDetectedAndGssDropped) {
  // The test drive accelerates: freeze the GSS at its value at 1 s.
  const auto& run = short_run();
  const auto& x0 = run.truth.front().x;
  fe::VehicleEkf ekf;
  ASSERT_TRUE(ekf.initialize({x0[0], x0[1], x0[2]}, 0.0, x0[3]).ok());
  bool have_frozen = false;
  fe::GssSample frozen;
  double stuck_at = -1.0, truth_dv = 0.0;
  for (const auto& s : run.samples) {
    fe::SensorSample in = s;
    if (auto* g = std::get_if<fe::GssSample>(&in); g && g->t_s >= 1.0) {
      if (!have_frozen) {
        frozen = *g;
        have_frozen = true;
      }
      g->velocity_mps = frozen.velocity_mps;
    }
    (void)ekf.process(in);
    if (stuck_at < 0 && ekf.health(SensorId::gss)->stuck) stuck_at = fe::sample_time(in);
  }
  ASSERT_GT(stuck_at, 1.0);
  // The IMU must have integrated > 2 m/s of vx change by then.
  for (const auto& p : run.truth)
    if (p.t_s <= stuck_at) truth_dv = p.x[3] - frozen.velocity_mps[0];
  EXPECT_GT(std::abs(truth_dv), 1.7);
  EXPECT_LT(std::abs(truth_dv), 2.5);
  EXPECT_GT(ekf.health(SensorId::gss)->rejected_unhealthy, 10u);
  EXPECT_EQ(ekf.mode(), fe::FallbackMode::gss_lost);
}

// GNSS and GSS lost on a gentle curve (steering 0.02 rad) with IMU and steering only:
// a_x = 0, a_y = v r, yaw rate r = slip_factor v tan(d) / L, vy = 0 (what the rigid
// body integrates exactly). Returns the largest |vx error| over 2 s.
double vx_error_on_curve(const fe::VehicleEkfOptions& o, double v, double slip_factor, bool* kinematic) {
  const double steer = 0.02, r = slip_factor * v * std::tan(steer) / o.wheelbase_m;
  fe::VehicleEkf ekf(o);
  EXPECT_TRUE(ekf.initialize({0.0, 0.0, 0.0}, 0.0, v).ok());
  *kinematic = false;
  double worst = 0.0;
  for (int k = 1; k <= 400; ++k) {  // 200 Hz
    const double t = 0.005 * k;
    (void)ekf.process(fe::ImuAccelSample{t, Eigen::Vector2d(0.0, v * r), Eigen::Matrix2d::Identity() * 0.01});
    (void)ekf.process(fe::ImuYawRateSample{t, r, 0.005 * 0.005});
    (void)ekf.process(fe::SteeringSample{t, steer});
    *kinematic = *kinematic || ekf.estimate().kinematic_model;
    worst = std::max(worst, std::abs(ekf.estimate().vx_mps() - v));
  }
  EXPECT_EQ(ekf.mode(), fe::FallbackMode::gnss_and_gss_lost);
  return worst;
}

// The kinematic fallback ties r to vx tan(d) / L, true for rolling tyres, not for
// slipping ones at speed: in the stack (FSG19, both lost at 24 m/s, hard braking) it
// drove vx to hundreds of m/s within 1 s. Above kinematic_max_speed_mps the rigid
// body integrates the IMU instead.
TEST(EstimationVehicleEkf, KinematicFallbackOnlyBelowItsSpeed) {
  fe::VehicleEkfOptions o;
  bool kinematic = true;
  EXPECT_LT(vx_error_on_curve(o, 24.0, 0.8, &kinematic), 0.01);  // 20 % less yaw than the bicycle
  EXPECT_FALSE(kinematic);
  (void)vx_error_on_curve(o, 5.0, 1.0, &kinematic);
  EXPECT_TRUE(kinematic);
  o.kinematic_max_speed_mps = 1e9;  // the model's bias at speed
  EXPECT_GT(vx_error_on_curve(o, 24.0, 0.8, &kinematic), 0.03);
  EXPECT_TRUE(kinematic);
}

TEST(EstimationVehicleEkf, HotPathAllocatesNothing) {
  fe::test::DriveOptions o;
  o.duration_s = 20.0;
  const auto truth = fe::test::drive(o);
  const auto samples = fe::test::sensors(truth, 5);
  fe::VehicleEkf ekf;
  ASSERT_TRUE(ekf.initialize({truth[0].x[0], truth[0].x[1], truth[0].x[2]}, 0.0, truth[0].x[3]).ok());
  std::vector<fe::SensorSample> rest;
  for (const auto& s : samples) {
    if (fe::sample_time(s) > 0.5) rest.push_back(s);
    else (void)ekf.process(s);
  }
  ASSERT_GE(rest.size(), 9000u);
  fsd::testing::AllocationCounter counter;
  int n = 0;
  for (std::size_t i = 0; i < rest.size() && n < 10000; ++i, ++n) {
    (void)ekf.process(rest[i]);
    if (i % 100 == 50) {  // a late sample: rewind and re-process
      fe::SensorSample late = rest[i - 20];
      (void)ekf.process(late);
    }
  }
  {
    fe::VehicleEstimate e;
    EXPECT_TRUE(ekf.extrapolate(ekf.time_s() + 0.02, e));
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(n, 9000);
}
