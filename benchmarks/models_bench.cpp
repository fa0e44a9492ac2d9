// SPDX-License-Identifier: MIT
// Vehicle model cost: one RK4 step, and the state/input Jacobian by automatic
// differentiation (ceres::Jet) beside central differences.
#include <ceres/jet.h>

#include "bench_ratio.hpp"
#include "fsd/models.hpp"

namespace {

template <typename T>
fsd::VehicleState<T> start_state() {
  fsd::VehicleState<T> x;
  x << T(1), T(2), T(0.3), T(12), T(0.2), T(0.4);
  return x;
}

template <template <typename> class Model, typename T>
void BM_Rk4Step(benchmark::State& state) {
  Model<T> model;
  fsd::VehicleState<T> x = start_state<T>();
  const fsd::VehicleInput<T> u(T(0.1), T(800));
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    const auto next = fsd::rk4_step(model, x, u, T(0.005));
    benchmark::DoNotOptimize(next);
  }
}
BENCHMARK(BM_Rk4Step<fsd::DynamicBicycle, double>)->Name("Rk4Step/dynamic/double");
BENCHMARK(BM_Rk4Step<fsd::DynamicBicycle, float>)->Name("Rk4Step/dynamic/float");
BENCHMARK(BM_Rk4Step<fsd::BlendedModel, double>)->Name("Rk4Step/blended/double");
BENCHMARK(BM_Rk4Step<fsd::BlendedModel, float>)->Name("Rk4Step/blended/float");

constexpr int kN = fsd::kVehicleStateSize + fsd::kVehicleInputSize;
using Jet = ceres::Jet<double, kN>;
using Jac = Eigen::Matrix<double, fsd::kVehicleStateSize, kN>;

void BM_JacobianJet(benchmark::State& state) {
  const fsd::DynamicBicycle<Jet> model;
  const auto x0 = start_state<double>();
  const fsd::VehicleInput<double> u0(0.1, 800);
  Jac J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x0);
    fsd::VehicleState<Jet> x;
    fsd::VehicleInput<Jet> u;
    for (int i = 0; i < 6; ++i) x[i] = Jet(x0[i], i);
    for (int i = 0; i < 2; ++i) u[i] = Jet(u0[i], 6 + i);
    const auto f = model(x, u);
    for (int r = 0; r < 6; ++r) J.row(r) = f[r].v.transpose();
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_JacobianJet)->Name("Jacobian/dynamic/jet");

void BM_JacobianCentralDiff(benchmark::State& state) {
  const fsd::DynamicBicycled model;
  Eigen::Matrix<double, kN, 1> z;
  z << start_state<double>(), 0.1, 800;
  Jac J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(z);
    for (int k = 0; k < kN; ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[k]));
      Eigen::Matrix<double, kN, 1> zp = z, zm = z;
      zp[k] += h;
      zm[k] -= h;
      J.col(k) = (model(zp.head<6>(), zp.tail<2>()) - model(zm.head<6>(), zm.tail<2>())) / (2 * h);
    }
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_JacobianCentralDiff)->Name("Jacobian/dynamic/central_diff");

FSD_COMPARE("Jacobian/dynamic/jet", "Jacobian/dynamic/central_diff");
FSD_COMPARE("Rk4Step/dynamic/float", "Rk4Step/dynamic/double");

}  // namespace

FSD_BENCHMARK_MAIN();
