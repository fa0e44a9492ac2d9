// SPDX-License-Identifier: MIT
// Statistical consistency (NEES, NIS) on a self-generated open-loop drive of the
// blended bicycle, and the fallback scenarios with sensors dropped out.
// (Compiled with -O2, see CMakeLists.txt.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "fsd/estimation.hpp"
#include "synthetic.hpp"

namespace fe = fsd::estimation;
using fe::SensorId;

namespace {

struct Metrics {
  double rmse_vx = 0, rmse_vy = 0, rmse_r = 0, rmse_pos = 0, rmse_yaw = 0;
  double mean_nees = 0;
  double final_pos_err = 0, distance = 0;
  bool finite = true;
};

using Filter = std::function<bool(const fe::SensorSample&)>;  // false: drop the sample

/// Runs the filter over a drive; the error is sampled at every IMU yaw-rate tick
/// after `settle_s`. `nees` (if given) collects per-epoch NEES values.
Metrics run(const std::vector<fe::test::TruthPoint>& truth, unsigned seed, const Filter& keep,
            double settle_s, std::vector<double>* nees = nullptr, fe::VehicleEkf* out = nullptr,
            const std::function<void(const fe::VehicleEkf&, double)>& probe = {}) {
  const auto samples = fe::test::sensors(truth, seed);
  fe::VehicleEkf ekf;
  const auto& x0 = truth.front().x;
  EXPECT_TRUE(ekf.initialize({x0[0], x0[1], x0[2]}, 0.0, x0[3]).ok());
  Metrics m;
  int n = 0;
  std::size_t k = 0;
  for (const auto& s : samples) {
    if (!keep(s)) continue;
    (void)ekf.process(s);
    if (fe::sample_sensor(s) != SensorId::imu_yaw_rate) continue;
    const double t = fe::sample_time(s);
    while (k + 1 < truth.size() && truth[k].t_s < t - 1e-9) ++k;
    if (probe) probe(ekf, t);
    const auto e = ekf.estimate();
    m.finite = m.finite && e.x.allFinite() && e.P.allFinite();
    if (t < settle_s) continue;
    const auto err = fe::test::state_error(e.x, truth[k].x);
    m.rmse_vx += err[3] * err[3];
    m.rmse_vy += err[4] * err[4];
    m.rmse_r += err[5] * err[5];
    m.rmse_pos += err.head<2>().squaredNorm();
    m.rmse_yaw += err[2] * err[2];
    const double q = err.dot(e.P.ldlt().solve(err));
    m.mean_nees += q;
    if (nees) nees->push_back(q);
    ++n;
  }
  m.rmse_vx = std::sqrt(m.rmse_vx / n);
  m.rmse_vy = std::sqrt(m.rmse_vy / n);
  m.rmse_r = std::sqrt(m.rmse_r / n);
  m.rmse_pos = std::sqrt(m.rmse_pos / n);
  m.rmse_yaw = std::sqrt(m.rmse_yaw / n);
  m.mean_nees /= n;
  m.final_pos_err = (ekf.estimate().x.head<2>() - truth.back().x.head<2>()).norm();
  for (std::size_t i = 1; i < truth.size(); ++i) m.distance += (truth[i].x.head<2>() - truth[i - 1].x.head<2>()).norm();
  if (out) *out = ekf;
  return m;
}

bool keep_all(const fe::SensorSample&) { return true; }
bool is_gnss(const fe::SensorSample& s) {
  const SensorId id = fe::sample_sensor(s);
  return id == SensorId::gnss_position || id == SensorId::gnss_heading || id == SensorId::gnss_velocity;
}
bool is_gss(const fe::SensorSample& s) { return fe::sample_sensor(s) == SensorId::gss; }

void print(const char* name, const Metrics& m) {
  std::printf("[%s] rmse vx %.4f vy %.4f r %.5f pos %.4f yaw %.5f | mean NEES %.2f | final pos err %.3f m over %.0f m\n",
              name, m.rmse_vx, m.rmse_vy, m.rmse_r, m.rmse_pos, m.rmse_yaw, m.mean_nees, m.final_pos_err, m.distance);
}

const std::vector<fe::test::TruthPoint>& truth30() {
  static const auto t = [] {
    fe::test::DriveOptions o;
    o.duration_s = 30.0;
    return fe::test::drive(o);
  }();
  return t;
}

}  // namespace

// Monte Carlo NEES: average over M runs at each epoch, compared with the
// two-sided 95 % bounds of chi2(8 M) / M.
TEST(EstimationConsistency, NeesWithinChiSquareBounds) {
  fe::test::DriveOptions o;
  o.duration_s = 15.0;
  const auto truth = fe::test::drive(o);
  const int M = 10;
  std::vector<double> avg;
  for (int run_i = 0; run_i < M; ++run_i) {
    std::vector<double> nees;
    (void)run(truth, 100 + run_i, keep_all, 1.0, &nees);
    if (avg.empty()) avg.assign(nees.size(), 0.0);
    ASSERT_EQ(nees.size(), avg.size());
    for (std::size_t i = 0; i < nees.size(); ++i) avg[i] += nees[i] / M;
  }
  const double lo = fe::chi_square_quantile(0.025, 8 * M) / M, hi = fe::chi_square_quantile(0.975, 8 * M) / M;
  int inside = 0;
  double mean = 0;
  for (double a : avg) {
    inside += (a >= lo && a <= hi);
    mean += a / avg.size();
  }
  const double frac = static_cast<double>(inside) / avg.size();
  std::printf("NEES: mean %.2f (dof 8), %.1f %% of epochs inside [%.2f, %.2f]\n", mean, 100 * frac, lo, hi);
  // The tuned filter is slightly conservative on this smooth drive (mean NEES
  // about 6.5-7 of 8: the acceleration / yaw-rate random walks are sized for
  // FS-car transients). An overconfident filter (e.g. process noise / 10) has
  // mean NEES > 10 and fails here, so does a grossly conservative one (x 10).
  EXPECT_GT(frac, 0.75);
  EXPECT_GT(mean, 8.0 * 0.75);
  EXPECT_LT(mean, 8.0 * 1.25);
}

TEST(EstimationConsistency, NisOfEverySensorIsChiSquare) {
  const auto& truth = truth30();
  const auto samples = fe::test::sensors(truth, 7);
  fe::VehicleEkf ekf;
  const auto& x0 = truth.front().x;
  ASSERT_TRUE(ekf.initialize({x0[0], x0[1], x0[2]}, 0.0, x0[3]).ok());
  std::array<double, fe::kSensorCount> sum{};
  std::array<int, fe::kSensorCount> n{}, dof{}, rejected{};
  for (const auto& s : samples) {
    const auto r = ekf.process(s);
    const auto i = static_cast<std::size_t>(fe::sample_sensor(s));
    if (fe::sample_time(s) < 1.0 || i == static_cast<std::size_t>(SensorId::steering)) continue;
    sum[i] += r.nis;
    ++n[i];
    dof[i] = r.dof;
    rejected[i] += r.status == fe::UpdateStatus::rejected_gate;
  }
  for (int i = 0; i < fe::kSensorCount - 1; ++i) {
    const double mean = sum[static_cast<std::size_t>(i)] / n[static_cast<std::size_t>(i)];
    std::printf("NIS %-14s mean %.2f (dof %d), gate-rejected %d of %d\n",
                std::string(fe::to_string(static_cast<SensorId>(i))).c_str(), mean,
                dof[static_cast<std::size_t>(i)], rejected[static_cast<std::size_t>(i)], n[static_cast<std::size_t>(i)]);
    // Never overconfident. The 200 Hz IMU streams read states directly whose
    // random-walk noise (sized for transients) dominates S, so their NIS is
    // low on this smooth drive; the lower bound is checked for the others.
    const bool imu = i == static_cast<int>(SensorId::imu_accel) || i == static_cast<int>(SensorId::imu_yaw_rate);
    if (!imu) {
      EXPECT_GT(mean, 0.5 * dof[static_cast<std::size_t>(i)]) << i;
    }
    EXPECT_LT(mean, 1.5 * dof[static_cast<std::size_t>(i)]) << i;
    EXPECT_LE(rejected[static_cast<std::size_t>(i)], n[static_cast<std::size_t>(i)] / 100 + 2) << i;
  }
}

TEST(EstimationConsistency, NominalAccuracy) {
  const Metrics m = run(truth30(), 21, keep_all, 1.0);
  print("nominal", m);
  EXPECT_LT(m.rmse_vx, 0.05);
  EXPECT_LT(m.rmse_r, 0.01);
  EXPECT_LT(m.rmse_pos, 0.05);
}

TEST(EstimationConsistency, GnssOutageSwitchesModeAndStaysAccurate) {
  // GNSS lost from 5 s to 25 s (the drive is 30 s).
  const double t0 = 5.0, t1 = 25.0;
  double switched_at = -1, back_at = -1;
  double drift_at_t1 = 0, dist = 0;
  const auto& truth = truth30();
  auto keep = [&](const fe::SensorSample& s) {
    const double t = fe::sample_time(s);
    return !(is_gnss(s) && t > t0 && t < t1);
  };
  fe::VehicleEkf ekf;
  auto probe = [&](const fe::VehicleEkf& f, double t) {
    if (t > t0 && switched_at < 0 && f.mode() == fe::FallbackMode::gnss_lost) switched_at = t;
    if (t > t1 && back_at < 0 && f.mode() == fe::FallbackMode::all_sensors) back_at = t;
    if (t <= t1) {
      const std::size_t k = static_cast<std::size_t>(std::lround(t / 0.005));
      drift_at_t1 = (f.estimate().x.head<2>() - truth[k].x.head<2>()).norm();
    }
  };
  const Metrics m = run(truth, 22, keep, 1.0, nullptr, &ekf, probe);
  for (std::size_t i = 1; i < truth.size() && truth[i].t_s <= t1; ++i)
    if (truth[i].t_s > t0) dist += (truth[i].x.head<2>() - truth[i - 1].x.head<2>()).norm();
  print("gnss lost 20 s", m);
  std::printf("  mode switch after %.3f s, back %.3f s after GNSS returns; drift %.3f m over %.0f m (%.2f %%)\n",
              switched_at - t0, back_at - t1, drift_at_t1, dist, 100 * drift_at_t1 / dist);
  const double timeout = ekf.options().timeout_s[0];
  EXPECT_GT(switched_at, t0);
  EXPECT_LE(switched_at - t0, timeout + 0.06);  // last fix at <= t0, one timeout, one GNSS period
  EXPECT_GT(back_at, t1);
  EXPECT_LT(back_at - t1, 0.06);
  EXPECT_NEAR(ekf.time_in_mode_s(fe::FallbackMode::gnss_lost), t1 - t0, 0.5);
  EXPECT_LT(m.rmse_vx, 0.08);
  EXPECT_LT(drift_at_t1 / dist, 0.01);
  EXPECT_TRUE(m.finite);
}

TEST(EstimationConsistency, GssOutageSwitchesMode) {
  const double t0 = 5.0, t1 = 25.0;
  double switched_at = -1;
  auto keep = [&](const fe::SensorSample& s) {
    const double t = fe::sample_time(s);
    return !(is_gss(s) && t > t0 && t < t1);
  };
  auto probe = [&](const fe::VehicleEkf& f, double t) {
    if (t > t0 && switched_at < 0 && f.mode() == fe::FallbackMode::gss_lost) switched_at = t;
  };
  fe::VehicleEkf ekf;
  const Metrics m = run(truth30(), 23, keep, 1.0, nullptr, &ekf, probe);
  print("gss lost 20 s", m);
  EXPECT_GT(switched_at, t0);
  EXPECT_LE(switched_at - t0, ekf.options().timeout_s[5] + 0.011);
  EXPECT_NEAR(ekf.time_in_mode_s(fe::FallbackMode::gss_lost), t1 - t0, 0.3);
  EXPECT_EQ(ekf.mode(), fe::FallbackMode::all_sensors);
  EXPECT_LT(m.rmse_vx, 0.05);
  EXPECT_LT(m.rmse_r, 0.01);
}

TEST(EstimationConsistency, BothLostUsesKinematicModelAndStaysFinite) {
  const double t0 = 10.0, t1 = 20.0;
  double switched_at = -1;
  bool kinematic_seen = false;
  double max_vx_err = 0, sq = 0;
  int n = 0;
  const auto& truth = truth30();
  auto keep = [&](const fe::SensorSample& s) {
    const double t = fe::sample_time(s);
    return !((is_gss(s) || is_gnss(s)) && t > t0 && t < t1);
  };
  auto probe = [&](const fe::VehicleEkf& f, double t) {
    if (t > t0 && switched_at < 0 && f.mode() == fe::FallbackMode::gnss_and_gss_lost) switched_at = t;
    kinematic_seen = kinematic_seen || f.estimate().kinematic_model;
    if (t > t0 && t < t1) {
      const std::size_t k = static_cast<std::size_t>(std::lround(t / 0.005));
      const double e = f.estimate().vx_mps() - truth[k].x[3];
      max_vx_err = std::max(max_vx_err, std::abs(e));
      sq += e * e;
      ++n;
    }
  };
  fe::VehicleEkf ekf;
  const Metrics m = run(truth, 24, keep, 1.0, nullptr, &ekf, probe);
  const double rmse = std::sqrt(sq / n);
  std::printf("[both lost 10 s] vx rmse in outage %.3f m/s, max %.3f m/s; switch after %.3f s\n", rmse,
              max_vx_err, switched_at - t0);
  print("both lost 10 s (whole run)", m);
  EXPECT_TRUE(m.finite);
  EXPECT_TRUE(kinematic_seen);
  EXPECT_GT(switched_at, t0);
  EXPECT_LE(switched_at - t0, ekf.options().timeout_s[0] + 0.06);
  EXPECT_LT(rmse, 0.3);
  EXPECT_EQ(ekf.mode(), fe::FallbackMode::all_sensors);
}
