// SPDX-License-Identifier: MIT
// fsd::estimation benchmark: the fixed-size EKF (predict, each update type, one
// IMU-rate cycle, and the full VehicleEkf::process path) beside a
// straightforward dynamic-size (Eigen::MatrixXd) implementation of the same
// filter, in the same run. Each *_Fixed benchmark also times the dynamic
// version for the same number of iterations and reports
//   fixed_ns, dynamic_ns and speedup = dynamic_ns / fixed_ns
// as counters. Goals (issue 4): predict + one update <= 0.5 us; speedup >= 5.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <ctime>

#include "fsd/estimation.hpp"

namespace fe = fsd::estimation;

namespace {

// The paired timings use this thread's CPU time: the benchmark machine is
// shared, and wall time would charge preemption to whichever side ran then.
struct Clock {
  using time_point = std::chrono::duration<double, std::nano>;
  static time_point now() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec));
  }
};
constexpr double kDt = 0.005;
constexpr double kInf = std::numeric_limits<double>::infinity();
bool g_factored = false;  // dynamic baseline: textbook Joseph (false) or the same factored form as fe::Ekf

// ---------------------------------------------------------------- baseline --
// The same EKF written the obvious way with dynamic matrices.
struct DynamicEkf {
  Eigen::VectorXd x;
  Eigen::MatrixXd P;

  static Eigen::VectorXd f(const Eigen::VectorXd& s) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(8);
    const double c = std::cos(s[2]), sn = std::sin(s[2]);
    d[0] = c * s[3] - sn * s[4];
    d[1] = sn * s[3] + c * s[4];
    d[2] = s[5];
    d[3] = s[6] + s[5] * s[4];
    d[4] = s[7] - s[5] * s[3];
    return d;
  }
  static Eigen::MatrixXd jac(const Eigen::VectorXd& s) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 8);
    const double c = std::cos(s[2]), sn = std::sin(s[2]);
    A(0, 2) = -sn * s[3] - c * s[4];
    A(0, 3) = c;
    A(0, 4) = -sn;
    A(1, 2) = c * s[3] - sn * s[4];
    A(1, 3) = sn;
    A(1, 4) = c;
    A(2, 5) = 1;
    A(3, 4) = s[5];
    A(3, 5) = s[4];
    A(3, 6) = 1;
    A(4, 3) = -s[5];
    A(4, 5) = -s[3];
    A(4, 7) = 1;
    return A;
  }
  void predict(double dt, const Eigen::MatrixXd& Q) {
    const Eigen::MatrixXd A = jac(x + f(x) * (0.5 * dt));
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(8, 8);
    const Eigen::MatrixXd F = I + A * dt + A * A * (0.5 * dt * dt);
    const Eigen::VectorXd k1 = f(x), k2 = f(x + k1 * (dt / 2)), k3 = f(x + k2 * (dt / 2)), k4 = f(x + k3 * dt);
    x = x + (k1 + 2 * k2 + 2 * k3 + k4) * (dt / 6);
    P = F * P * F.transpose() + Q;
    P = 0.5 * (P + P.transpose());
  }
  /// The same factored Joseph update as fe::Ekf, in dynamic matrices.
  bool update_factored(const Eigen::MatrixXd& H, const Eigen::VectorXd& z, const Eigen::MatrixXd& R, double gate) {
    const Eigen::VectorXd y = z - H * x;
    const Eigen::MatrixXd PHt = P * H.transpose();
    const Eigen::MatrixXd S = H * PHt + R;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (y.dot(llt.solve(y)) > gate) return false;
    const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
    x = x + K * y;
    const Eigen::MatrixXd A = P - K * PHt.transpose();
    P = A - (A * H.transpose()) * K.transpose() + (K * R) * K.transpose();
    P = 0.5 * (P + P.transpose());
    return true;
  }
  bool update(const Eigen::MatrixXd& H, const Eigen::VectorXd& z, const Eigen::MatrixXd& R, double gate) {
    const Eigen::VectorXd y = z - H * x;
    const Eigen::MatrixXd S = H * P * H.transpose() + R;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (y.dot(llt.solve(y)) > gate) return false;
    const Eigen::MatrixXd K = llt.solve(H * P).transpose();
    x = x + K * y;
    const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(8, 8) - K * H;
    P = IKH * P * IKH.transpose() + K * R * K.transpose();
    P = 0.5 * (P + P.transpose());
    return true;
  }
  bool step_update(const Eigen::MatrixXd& H, const Eigen::VectorXd& z, const Eigen::MatrixXd& R, double gate);
};

Eigen::MatrixXd select_rows(std::initializer_list<int> idx) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(idx.size()), 8);
  int r = 0;
  for (int i : idx) H(r++, i) = 1.0;
  return H;
}

bool DynamicEkf::step_update(const Eigen::MatrixXd& H, const Eigen::VectorXd& z, const Eigen::MatrixXd& R,
                             double gate) {
  return g_factored ? update_factored(H, z, R, gate) : update(H, z, R, gate);
}

fe::VehicleEkfState<double> start_state() {
  fe::VehicleEkfState<double> x;
  x << 10, 5, 0.3, 12, 0.2, 0.4, 1.0, 4.0;
  return x;
}
fe::VehicleEkfCovariance<double> start_cov() {
  fe::VehicleEkfCovariance<double> P = fe::VehicleEkfCovariance<double>::Identity() * 0.01;
  P(0, 3) = P(3, 0) = 0.002;
  return P;
}
fe::VehicleEkfCovariance<double> process_noise() {
  return fe::ProcessNoiseDensity{}.diagonal().asDiagonal() * kDt;
}

/// Times `fixed` in the benchmark loop, then `dynamic` (textbook Joseph) and
/// `dynamic` again with the same factored Joseph update as fe::Ekf, each for
/// the same iteration count. Counters: fixed_ns, dynamic_ns, dynamic_same_alg_ns,
/// speedup (textbook dynamic / fixed) and speedup_same_alg.
template <typename FixedOp, typename DynOp>
void paired(benchmark::State& state, FixedOp fixed, DynOp dynamic) {
  const auto t0 = Clock::now();
  for (auto _ : state) fixed();
  const auto t1 = Clock::now();
  const auto n = state.iterations();
  auto time_dynamic = [&](bool factored) {
    g_factored = factored;
    const auto a = Clock::now();
    for (benchmark::IterationCount i = 0; i < n; ++i) dynamic();
    const auto b = Clock::now();
    return (b - a).count() / static_cast<double>(n);
  };
  const double fixed_ns = (t1 - t0).count() / static_cast<double>(n);
  const double dyn_ns = time_dynamic(false);
  const double dyn_same_ns = time_dynamic(true);
  state.counters["fixed_ns"] = fixed_ns;
  state.counters["dynamic_ns"] = dyn_ns;
  state.counters["dynamic_same_alg_ns"] = dyn_same_ns;
  state.counters["speedup"] = dyn_ns / fixed_ns;
  state.counters["speedup_same_alg"] = dyn_same_ns / fixed_ns;
  // scripts/performance-table.py puts an in-benchmark baseline beside the benchmark.
  state.counters["baseline_ns"] = dyn_ns;
  state.SetLabel("baseline: the textbook MatrixXd EKF");
}

// ------------------------------------------------------------------ predict --
void BM_Predict(benchmark::State& state) {
  fe::Ekf<double, 8> ekf(start_state(), start_cov());
  DynamicEkf dyn{start_state(), start_cov()};
  const auto Q = process_noise();
  const Eigen::MatrixXd Qd = Q;
  paired(
      state,
      [&] {
        (void)ekf.predict(fe::RigidBodyStep{}, kDt, Q);
        benchmark::DoNotOptimize(ekf.x().data());
      },
      [&] {
        dyn.predict(kDt, Qd);
        benchmark::DoNotOptimize(dyn.x.data());
      });
}
BENCHMARK(BM_Predict);

// The same predict through the generic path (Discretized<RigidBodyProcess>:
// dense Jacobian products and dense F P F'), to show what the structure buys.
void BM_PredictGeneric(benchmark::State& state) {
  fe::Ekf<double, 8> ekf(start_state(), start_cov());
  DynamicEkf dyn{start_state(), start_cov()};
  const auto Q = process_noise();
  const Eigen::MatrixXd Qd = Q;
  paired(
      state,
      [&] {
        (void)ekf.predict(fe::Discretized<fe::RigidBodyProcess>{}, kDt, Q);
        benchmark::DoNotOptimize(ekf.x().data());
      },
      [&] {
        dyn.predict(kDt, Qd);
        benchmark::DoNotOptimize(dyn.x.data());
      });
}
BENCHMARK(BM_PredictGeneric);

// ------------------------------------------------------------------ updates --
// Each iteration restores the prior (a 72-double copy, in both versions) so
// every update sees the same numbers.
template <typename Model, int M>
void update_bench(benchmark::State& state, const Model& h, std::initializer_list<int> rows,
                  const Eigen::MatrixXd& Hd_extra = Eigen::MatrixXd()) {
  const fe::Ekf<double, 8> prior(start_state(), start_cov());
  fe::Ekf<double, 8> ekf = prior;
  const DynamicEkf dyn_prior{start_state(), start_cov()};
  DynamicEkf dyn = dyn_prior;
  Eigen::MatrixXd Hd = Hd_extra.size() ? Hd_extra : select_rows(rows);
  Eigen::Matrix<double, M, 1> z = h(start_state());
  z.array() += 0.01;
  const Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Identity() * 1e-3;
  const Eigen::VectorXd zd = z;
  const Eigen::MatrixXd Rd = R;
  paired(
      state,
      [&] {
        ekf = prior;
        const auto r = ekf.update(h, z, R, kInf);
        benchmark::DoNotOptimize(r);
        benchmark::DoNotOptimize(ekf.x().data());
      },
      [&] {
        dyn = dyn_prior;
        benchmark::DoNotOptimize(dyn.step_update(Hd, zd, Rd, kInf));
        benchmark::DoNotOptimize(dyn.x.data());
      });
}

void BM_UpdateGnssPosition(benchmark::State& s) { update_bench<fe::GnssPositionModel, 2>(s, {}, {0, 1}); }
void BM_UpdateGnssHeading(benchmark::State& s) { update_bench<fe::GnssHeadingModel, 1>(s, {}, {2}); }
void BM_UpdateGnssVelocity(benchmark::State& s) { update_bench<fe::GnssVelocityModel, 2>(s, {}, {3, 4}); }
void BM_UpdateImuAccel(benchmark::State& s) { update_bench<fe::ImuAccelModel, 2>(s, {}, {6, 7}); }
void BM_UpdateImuYawRate(benchmark::State& s) { update_bench<fe::ImuYawRateModel, 1>(s, {}, {5}); }
void BM_UpdateGss(benchmark::State& s) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 8);
  H(0, 3) = 1;
  H(0, 5) = -0.0;
  H(1, 4) = 1;
  H(1, 5) = -0.6;
  update_bench<fe::GssVelocityModel, 2>(s, fe::GssVelocityModel{-0.6, 0.0}, {}, H);
}
BENCHMARK(BM_UpdateGnssPosition);
BENCHMARK(BM_UpdateGnssHeading);
BENCHMARK(BM_UpdateGnssVelocity);
BENCHMARK(BM_UpdateImuAccel);
BENCHMARK(BM_UpdateImuYawRate);
BENCHMARK(BM_UpdateGss);

// ------------------------------------------- predict + one update, IMU cycle --
void BM_PredictPlusUpdate(benchmark::State& state) {
  fe::Ekf<double, 8> ekf(start_state(), start_cov());
  DynamicEkf dyn{start_state(), start_cov()};
  const auto Q = process_noise();
  const Eigen::MatrixXd Qd = Q;
  const Eigen::Vector2d z(1.0, 4.0);
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 0.01;
  const Eigen::MatrixXd Hd = select_rows({6, 7});
  const Eigen::VectorXd zd = z;
  const Eigen::MatrixXd Rd = R;
  paired(
      state,
      [&] {
        (void)ekf.predict(fe::RigidBodyStep{}, kDt, Q);
        benchmark::DoNotOptimize(ekf.update(fe::ImuAccelModel{}, z, R, kInf));
      },
      [&] {
        dyn.predict(kDt, Qd);
        benchmark::DoNotOptimize(dyn.step_update(Hd, zd, Rd, kInf));
      });
}
BENCHMARK(BM_PredictPlusUpdate);

// One 200 Hz IMU tick: predict, acceleration update, yaw-rate update.
void BM_ImuCycle(benchmark::State& state) {
  fe::Ekf<double, 8> ekf(start_state(), start_cov());
  DynamicEkf dyn{start_state(), start_cov()};
  const auto Q = process_noise();
  const Eigen::MatrixXd Qd = Q;
  const Eigen::Vector2d za(1.0, 4.0);
  const Eigen::Matrix2d Ra = Eigen::Matrix2d::Identity() * 0.01;
  const Eigen::Matrix<double, 1, 1> zr(0.4), Rr(2.5e-5);
  const Eigen::MatrixXd Ha = select_rows({6, 7}), Hr = select_rows({5});
  const Eigen::VectorXd zad = za, zrd = zr;
  const Eigen::MatrixXd Rad = Ra, Rrd = Rr;
  paired(
      state,
      [&] {
        (void)ekf.predict(fe::RigidBodyStep{}, kDt, Q);
        benchmark::DoNotOptimize(ekf.update(fe::ImuAccelModel{}, za, Ra, kInf));
        benchmark::DoNotOptimize(ekf.update(fe::ImuYawRateModel{}, zr, Rr, kInf));
      },
      [&] {
        dyn.predict(kDt, Qd);
        benchmark::DoNotOptimize(dyn.step_update(Ha, zad, Rad, kInf));
        benchmark::DoNotOptimize(dyn.step_update(Hr, zrd, Rrd, kInf));
      });
}
BENCHMARK(BM_ImuCycle);

// The full VehicleEkf path for one IMU tick (two samples: validation, mode and
// health bookkeeping, snapshot into the out-of-sequence history, predict and
// update), beside the dynamic baseline's bare IMU cycle.
void BM_VehicleEkfImuTick(benchmark::State& state) {
  fe::VehicleEkf ekf;
  (void)ekf.initialize({10, 5, 0.3}, 0.0, 12.0);
  DynamicEkf dyn{start_state(), start_cov()};
  const Eigen::MatrixXd Qd = process_noise();
  const Eigen::MatrixXd Ha = select_rows({6, 7}), Hr = select_rows({5});
  const Eigen::VectorXd zad = Eigen::Vector2d(1.0, 4.0), zrd = Eigen::Matrix<double, 1, 1>(0.4);
  const Eigen::MatrixXd Rad = Eigen::Matrix2d::Identity() * 0.01, Rrd = Eigen::Matrix<double, 1, 1>(2.5e-5);
  double t = 0.0;
  paired(
      state,
      [&] {
        t += kDt;
        benchmark::DoNotOptimize(ekf.process(fe::ImuAccelSample{t, {1.0, 4.0}, Eigen::Matrix2d::Identity() * 0.01}));
        benchmark::DoNotOptimize(ekf.process(fe::ImuYawRateSample{t, 0.4, 2.5e-5}));
      },
      [&] {
        dyn.predict(kDt, Qd);
        benchmark::DoNotOptimize(dyn.step_update(Ha, zad, Rad, kInf));
        benchmark::DoNotOptimize(dyn.step_update(Hr, zrd, Rrd, kInf));
      });
}
BENCHMARK(BM_VehicleEkfImuTick);

// A GNSS fix arriving 100 ms late: rewind and re-process ~60 later samples.
void BM_VehicleEkfLateGnss100ms(benchmark::State& state) {
  fe::VehicleEkf ekf;
  (void)ekf.initialize({10, 5, 0.3}, 0.0, 12.0);
  double t = 0.0;
  for (int i = 0; i < 200; ++i) {
    t += kDt;
    (void)ekf.process(fe::ImuAccelSample{t, {1.0, 4.0}, Eigen::Matrix2d::Identity() * 0.01});
    (void)ekf.process(fe::ImuYawRateSample{t, 0.4, 2.5e-5});
  }
  const fe::VehicleEkf base = ekf;
  for (auto _ : state) {
    state.PauseTiming();
    ekf = base;
    state.ResumeTiming();
    const auto e = ekf.estimate();
    benchmark::DoNotOptimize(
        ekf.process(fe::GnssPositionSample{t - 0.1, e.x.head<2>(), Eigen::Matrix2d::Identity() * 4e-4}));
  }
}
BENCHMARK(BM_VehicleEkfLateGnss100ms);

}  // namespace

BENCHMARK_MAIN();
