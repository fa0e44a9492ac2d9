// SPDX-License-Identifier: MIT
// Runs the vehicle EKF over samples.csv (time order, one sample a line) and compares the
// estimate with truth.csv at every truth time: the position error while GNSS is there,
// beside the raw GNSS fixes' own error, and the drift after the GNSS is lost.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fsd/estimation.hpp"

namespace est = fsd::estimation;

struct Truth {
  double t_s, x_m, y_m, yaw_rad, vx_mps;
};

// One CSV line "t_s,sensor,value0,value1" to a sample with the default covariance.
bool parse_sample(const std::string& line, est::SensorSample* out) {
  std::stringstream in(line);
  std::string t, name, a, b;
  if (!std::getline(in, t, ',') || !std::getline(in, name, ',') || !std::getline(in, a, ',') ||
      !std::getline(in, b))
    return false;
  const double ts = std::stod(t), v0 = std::stod(a), v1 = std::stod(b);
  if (name == "imu_accel") *out = est::ImuAccelSample{ts, {v0, v1}};
  else if (name == "imu_yaw_rate") *out = est::ImuYawRateSample{ts, v0};
  else if (name == "gss") *out = est::GssSample{ts, {v0, v1}};
  else if (name == "gnss_position") *out = est::GnssPositionSample{ts, {v0, v1}};
  else if (name == "gnss_heading") *out = est::GnssHeadingSample{ts, v0};
  else if (name == "gnss_velocity") *out = est::GnssVelocitySample{ts, {v0, v1}};
  else return false;
  return true;
}

int main() {
  std::ifstream samples("samples.csv"), truth_file("truth.csv");
  if (!samples || !truth_file) {
    std::fprintf(stderr, "run from the folder that holds samples.csv and truth.csv\n");
    return 2;
  }
  std::vector<Truth> truth;
  std::string line;
  std::getline(truth_file, line);  // header
  while (std::getline(truth_file, line)) {
    Truth p{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &p.t_s, &p.x_m, &p.y_m, &p.yaw_rad, &p.vx_mps) == 5)
      truth.push_back(p);
  }

  auto ekf = est::VehicleEkf::create(est::VehicleEkfOptions{});  // default options
  if (!ekf) return 1;
  std::size_t next = 0, accepted = 0, rejected = 0, with_gnss = 0;
  double sq_ekf = 0.0, sq_gnss = 0.0, last_error = 0.0, last_gnss_t = 0.0;
  // Compares the estimate with the truth at every truth time up to t_s.
  const auto compare_until = [&](double t_s) {
    for (; next < truth.size() && truth[next].t_s <= t_s + 1e-9; ++next) {
      if (!ekf->initialized()) continue;
      const est::VehicleEstimate e = ekf->estimate();
      last_error = std::hypot(e.X_m() - truth[next].x_m, e.Y_m() - truth[next].y_m);
      if (truth[next].t_s >= 1.0 && truth[next].t_s <= last_gnss_t) {  // converged, GNSS there
        sq_ekf += last_error * last_error;
        ++with_gnss;
      }
    }
  };
  std::getline(samples, line);  // header
  while (std::getline(samples, line)) {
    est::SensorSample s;
    if (!parse_sample(line, &s)) {
      std::fprintf(stderr, "samples.csv: bad line '%s'\n", line.c_str());
      return 2;
    }
    compare_until(est::sample_time(s) - 1e-6);  // every sample before this time is in
    if (const auto* g = std::get_if<est::GnssPositionSample>(&s)) {
      last_gnss_t = g->t_s;
      const Truth& p = truth[static_cast<std::size_t>(std::lround(g->t_s * 10.0))];
      if (g->t_s >= 1.0) sq_gnss += (g->position_m - Eigen::Vector2d(p.x_m, p.y_m)).squaredNorm();
    }
    const auto r = ekf->process(s);
    (r.status == est::UpdateStatus::accepted ? accepted : rejected) += 1;
  }
  compare_until(truth.back().t_s);

  const double rms_ekf = std::sqrt(sq_ekf / static_cast<double>(with_gnss));
  const double rms_gnss = std::sqrt(sq_gnss / static_cast<double>(with_gnss));
  const est::VehicleEstimate e = ekf->estimate();
  std::printf("%zu samples fused, %zu rejected (before the first GNSS fix or gated)\n", accepted, rejected);
  std::printf("with GNSS (1-%.0f s): position RMS error %.4f m (the raw GNSS fixes: %.4f m)\n", last_gnss_t,
              rms_ekf, rms_gnss);
  std::printf("after %.0f s without GNSS: position error %.3f m, speed %.2f m/s (true %.2f)\n",
              truth.back().t_s - last_gnss_t, last_error, e.vx_mps(), truth.back().vx_mps);
  std::printf("result rms_error_m %.4f\nresult rms_gnss_m %.4f\nresult rms_ratio %.3f\n", rms_ekf, rms_gnss,
              rms_ekf / rms_gnss);
  std::printf("result outage_s %.1f\nresult outage_error_m %.3f\n", truth.back().t_s - last_gnss_t, last_error);
  return 0;
}
