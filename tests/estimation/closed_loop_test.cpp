// SPDX-License-Identifier: MIT
// The vehicle EKF in closed loop: the simulator's sensors feed the filter and
// the oracle steers on the estimate. Figures are printed for docs/estimation.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "fsd/io/track_io.hpp"
#include "fsd/sim.hpp"
#include "fsd/closed_loop/estimating_driver.hpp"

namespace {

using fsd::estimation::FallbackMode;

struct Outcome {
  fsd::sim::RunResult run;
  fsd::closed_loop::EstimationErrors err;
  double time_gnss_lost_s = 0, time_gss_lost_s = 0, time_both_lost_s = 0;
  double distance_m = 0;
};

Outcome drive(const fsd::Track& track, int laps, const fsd::sim::SensorSuiteOptions& sensors, bool steer_on_estimate,
              std::uint64_t seed = 3) {
  fsd::sim::RunOptions opt;
  opt.laps = laps;
  opt.sensors = sensors;
  opt.seed = seed;
  auto sc = fsd::sim::make_scenario(track, fsd::sim::Discipline::trackdrive, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  auto oracle = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle).value();
  fsd::closed_loop::EstimatingDriver<fsd::sim::OracleDriver> driver(oracle, sensors, {}, steer_on_estimate);
  Outcome o;
  o.run = fsd::sim::run(*sc, driver, opt);
  o.err = driver.errors();
  o.time_gnss_lost_s = driver.ekf().time_in_mode_s(FallbackMode::gnss_lost);
  o.time_gss_lost_s = driver.ekf().time_in_mode_s(FallbackMode::gss_lost);
  o.time_both_lost_s = driver.ekf().time_in_mode_s(FallbackMode::gnss_and_gss_lost);
  for (std::size_t i = 1; i < o.run.log.size(); ++i)
    o.distance_m += std::hypot(o.run.log[i].x_m - o.run.log[i - 1].x_m, o.run.log[i].y_m - o.run.log[i - 1].y_m);
  std::printf("  %s: vx %.4f vy %.4f r %.5f pos %.3f yaw %.5f (RMSE); max |vx err| %.3f; NEES mean %.2f, "
              "in 95%% bounds %.0f%%; DOO %d; modes gnss_lost %.2f s gss_lost %.2f s both %.2f s\n",
              track.name.c_str(), o.err.rmse_vx(), o.err.rmse_vy(), o.err.rmse_r(), o.err.rmse_pos(),
              o.err.rmse_yaw(), o.err.max_vx_error, o.err.mean_nees(), 100 * o.err.nees_in_bounds_fraction(),
              o.run.doo_total, o.time_gnss_lost_s, o.time_gss_lost_s, o.time_both_lost_s);
  return o;
}

fsd::Track fsg19() { return *fsd::io::builtin_track("FSG19"); }

TEST(EkfClosedLoop, NominalOnFsg19SteeringOnTheEstimate) {
  const Outcome o = drive(fsg19(), 4, {}, true);
  ASSERT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_EQ(o.run.doo_total, 0);
  EXPECT_TRUE(o.err.finite);
  EXPECT_LE(o.err.rmse_vx(), 0.05);
  EXPECT_LE(o.err.rmse_r(), 0.01);
  EXPECT_LE(o.err.rmse_pos(), 0.05);
  // No fallback beyond a momentary single-sample timeout.
  EXPECT_LE(o.time_gnss_lost_s + o.time_gss_lost_s + o.time_both_lost_s, 0.1);
}

TEST(EkfClosedLoop, NominalOnTwentyGeneratedTracks) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto track = fsd::sim::generate_track(seed);
    ASSERT_TRUE(track);
    const Outcome o = drive(*track, 2, {}, true, seed);
    EXPECT_TRUE(o.run.finished) << "seed " << seed << ": " << o.run.dnf_reason;
    EXPECT_EQ(o.run.doo_total, 0) << "seed " << seed;
    EXPECT_LE(o.err.rmse_vx(), 0.05) << "seed " << seed;
    EXPECT_LE(o.err.rmse_r(), 0.01) << "seed " << seed;
  }
}

TEST(EkfClosedLoop, GnssOutageThirtySeconds) {
  fsd::sim::SensorSuiteOptions s;
  s.gnss.schedule.outages = {{40.0, 70.0}};
  // Position drift: compare the estimate with the truth at the end of the outage.
  fsd::sim::RunOptions opt;
  opt.laps = 3;
  opt.sensors = s;
  const auto track = fsg19();
  auto sc = fsd::sim::make_scenario(track, fsd::sim::Discipline::trackdrive, opt.vehicle);
  ASSERT_TRUE(sc);
  auto oracle = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle).value();
  struct Probe {
    fsd::closed_loop::EstimatingDriver<fsd::sim::OracleDriver> inner;
    double drift_m = -1, start_s = -1;
    fsd::sim::VehicleCommand step(const fsd::sim::DriverInput& in) {
      const auto cmd = inner.step(in);
      if (in.t_s >= 69.99 && drift_m < 0) drift_m = inner.last_position_error_m();
      return cmd;
    }
    void request_stop() { inner.request_stop(); }
  } probe{fsd::closed_loop::EstimatingDriver<fsd::sim::OracleDriver>(oracle, s, {}, true)};
  const auto r = fsd::sim::run(*sc, probe, opt);
  ASSERT_TRUE(r.finished) << r.dnf_reason;
  double dist = 0;  // distance driven during the outage
  for (std::size_t i = 1; i < r.log.size(); ++i)
    if (r.log[i].t_s > 40.0 && r.log[i].t_s <= 70.0)
      dist += std::hypot(r.log[i].x_m - r.log[i - 1].x_m, r.log[i].y_m - r.log[i - 1].y_m);
  const auto& e = probe.inner.errors();
  const double lost = probe.inner.ekf().time_in_mode_s(FallbackMode::gnss_lost);
  std::printf("  GNSS outage 30 s: vx RMSE %.4f, r RMSE %.5f, drift %.3f m over %.0f m (%.2f %%), gnss_lost %.2f s, DOO %d\n",
              e.rmse_vx(), e.rmse_r(), probe.drift_m, dist, 100 * probe.drift_m / dist, lost, r.doo_total);
  EXPECT_LE(e.rmse_vx(), 0.08);
  EXPECT_GE(probe.drift_m, 0.0);
  EXPECT_LE(probe.drift_m, 0.01 * dist);
  // The mode switches within one GNSS timeout (0.3 s) of the last fix and back after.
  EXPECT_NEAR(lost, 30.0, 0.35);
  EXPECT_EQ(r.doo_total, 0);
}

TEST(EkfClosedLoop, GssOutageThirtySeconds) {
  fsd::sim::SensorSuiteOptions s;
  s.gss.schedule.outages = {{40.0, 70.0}};
  const Outcome o = drive(fsg19(), 3, s, true);
  ASSERT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_LE(o.err.rmse_vx(), 0.08);
  EXPECT_LE(o.err.rmse_r(), 0.01);
  EXPECT_NEAR(o.time_gss_lost_s, 30.0, 0.15);  // GSS timeout 0.1 s
}

TEST(EkfClosedLoop, GnssAndGssLostTenSeconds) {
  fsd::sim::SensorSuiteOptions s;
  s.gnss.schedule.outages = {{40.0, 50.0}};
  s.gss.schedule.outages = {{40.0, 50.0}};
  // IMU + steering only: the position drifts, so the oracle keeps steering on
  // the truth here; the filter is judged on its own.
  const Outcome o = drive(fsg19(), 3, s, false);
  ASSERT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_TRUE(o.err.finite);
  EXPECT_LE(o.err.max_vx_error, 0.3);
  EXPECT_NEAR(o.time_both_lost_s, 10.0, 0.35);
}

}  // namespace
