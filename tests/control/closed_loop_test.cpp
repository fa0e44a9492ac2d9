// SPDX-License-Identifier: MIT
// The MPC in closed loop in fsd::sim on the true state and the true centerline (issue 7's
// goals): 10 laps of FSG19 and of 20 generated tracks, Acceleration, Skidpad, and swapping
// the centerline while driving. The truth is the simulator's: its cone contacts (DOO), its
// track limits (off-course), its lap timer against its QSS lap-time bound. One TEST per
// track group so ctest runs them in parallel; every run prints the figures of
// docs/control.md (laps, lap/QSS ratio mean and worst, DOO, off-course, max |e|, solve
// median/max). Solve times are wall clock on a shared machine: printed, not asserted (the
// speed goals are the benchmark's). Under AddressSanitizer the trackdrive runs are 2 laps
// (sanitizer_build.hpp); the 10-lap figures are the release suite's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

#include "fsd/io/track_io.hpp"
#include "fsd/sim.hpp"
#include "fsd/closed_loop/mpc_driver.hpp"
#include "sanitizer_build.hpp"

namespace {

using fsd::closed_loop::MpcDriver;

struct Outcome {
  fsd::sim::RunResult run;
  fsd::closed_loop::ControlStats stats;
  double worst_ratio = 0.0, mean_ratio = 0.0;
  // Progress checks (the MPC's progress of the measured state against the simulator's).
  double max_progress_error_m = 0.0;  ///< |MPC progress - true path s| over the solves
  double max_progress_backstep_m = 0.0;
};

/// Wraps the MPC driver: after every solve it compares the MPC's progress with the true
/// path progress (tracked with a hint like the runner does) and calls `hook` (swaps).
struct ProbeDriver {
  MpcDriver& mpc;
  const fsd::sim::ReferencePath& path;
  std::function<void(double t_s, MpcDriver&)> hook;
  Outcome& out;
  double s_true = std::numeric_limits<double>::quiet_NaN();
  double last_progress = std::numeric_limits<double>::quiet_NaN();
  std::size_t solves = 0;
  bool compare_progress = false;  ///< open paths: spline progress = path s (same origin)

  fsd::sim::VehicleCommand step(const fsd::sim::DriverInput& in) {
    if (hook) hook(in.t_s, mpc);
    const fsd::sim::VehicleCommand c = mpc.step(in);
    if (mpc.stats().solve_ms.size() != solves) {
      solves = mpc.stats().solve_ms.size();
      const Eigen::Vector2d pos = in.truth.pose.translation();
      s_true = std::isnan(s_true) ? path.project(pos).s_m : path.project(pos, s_true).s_m;
      const double p = mpc.last().progress_m;
      if (compare_progress) out.max_progress_error_m = std::max(out.max_progress_error_m, std::abs(p - s_true));
      if (!std::isnan(last_progress))
        out.max_progress_backstep_m = std::max(out.max_progress_backstep_m, last_progress - p);
      last_progress = p;
    }
    return c;
  }
  void request_stop() { mpc.request_stop(); }
};

Outcome drive(const fsd::Track& track, fsd::sim::Discipline d, int laps,
              std::function<void(double, MpcDriver&)> hook = {}) {
  fsd::sim::RunOptions opt;
  opt.laps = laps;
  opt.simulate_sensors = false;
  Outcome o;
  auto sc = fsd::sim::make_scenario(track, d, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  if (!sc) return o;
  auto spline = fsd::closed_loop::spline_of(*sc->path);
  EXPECT_TRUE(spline);
  if (!spline) return o;
  auto driver = MpcDriver::create(*spline, opt.vehicle);
  EXPECT_TRUE(driver);
  if (!driver) return o;
  ProbeDriver probe{*driver, *sc->path, std::move(hook), o};
  probe.compare_progress = !sc->path->closed();
  o.run = fsd::sim::run(*sc, probe, opt);
  o.stats = driver->stats();
  for (const auto& l : o.run.laps) {
    o.worst_ratio = std::max(o.worst_ratio, l.ratio);
    o.mean_ratio += l.ratio / static_cast<double>(o.run.laps.size());
  }
  std::printf("  %-22s %s, %zu laps, ratio mean %.3f worst %.3f, DOO %d, off-course %d, max |e| %.2f m, "
              "solve median %.2f ms max %.2f ms, failures %d, QPs above tolerance %d/%zu, max QP iterations %d\n",
              track.name.c_str(), o.run.finished ? "finished" : o.run.dnf_reason.c_str(), o.run.laps.size(),
              o.mean_ratio, o.worst_ratio, o.run.doo_total, o.run.off_course_total, o.run.max_lateral_error_m,
              o.stats.median_ms(), o.stats.max_ms(), o.stats.failures, o.stats.max_iteration_solves,
              o.stats.solve_ms.size(), o.stats.qp_iterations_max);
  return o;
}

/// Issue 7's trackdrive goals for one run of `laps` laps.
void expect_trackdrive_goals(const Outcome& o, int laps, const std::string& name) {
  ASSERT_TRUE(o.run.finished) << name << ": " << o.run.dnf_reason;
  EXPECT_EQ(static_cast<int>(o.run.laps.size()), laps) << name;
  EXPECT_EQ(o.run.doo_total, 0) << name;
  EXPECT_EQ(o.run.off_course_total, 0) << name;
  EXPECT_EQ(o.stats.failures, 0) << name;
  for (std::size_t i = 0; i < o.run.laps.size(); ++i)
    EXPECT_LE(o.run.laps[i].ratio, 1.15) << name << " lap " << i + 1;
}

constexpr int kLaps = fsd::testing::full_or_sanitized(10, 2);

TEST(MpcClosedLoop, Fsg19TenLaps) {
  const Outcome o = drive(*fsd::io::builtin_track("FSG19"), fsd::sim::Discipline::trackdrive, kLaps);
  expect_trackdrive_goals(o, kLaps, "FSG19");
}

void generated_group(int first_seed, int last_seed) {
  for (int seed = first_seed; seed <= last_seed; ++seed) {
    auto track = fsd::sim::generate_track(static_cast<std::uint64_t>(seed));
    ASSERT_TRUE(track) << "seed " << seed << ": " << track.error().message();
    const Outcome o = drive(*track, fsd::sim::Discipline::trackdrive, kLaps);
    expect_trackdrive_goals(o, kLaps, "generated seed " + std::to_string(seed));
  }
}
TEST(MpcClosedLoop, GeneratedSeeds1To5) { generated_group(1, 5); }
TEST(MpcClosedLoop, GeneratedSeeds6To10) { generated_group(6, 10); }
TEST(MpcClosedLoop, GeneratedSeeds11To15) { generated_group(11, 15); }
TEST(MpcClosedLoop, GeneratedSeeds16To20) { generated_group(16, 20); }

TEST(MpcClosedLoop, Acceleration) {
  const Outcome o = drive(*fsd::sim::acceleration_layout(), fsd::sim::Discipline::acceleration, 1);
  ASSERT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_TRUE(o.run.stopped_in_exit_lane);
  EXPECT_EQ(o.run.laps.size(), 1u);
  EXPECT_EQ(o.run.doo_total, 0);
  EXPECT_EQ(o.run.off_course_total, 0);
  EXPECT_EQ(o.stats.failures, 0);
  EXPECT_LE(o.worst_ratio, 1.15);
  EXPECT_LT(o.max_progress_error_m, 0.5);
  EXPECT_LT(o.max_progress_backstep_m, 0.05);
}

// The skidpad path is open and crosses itself at the centre: the MPC's progress must follow
// the driven branch (hinted by the previous solution), never jump to the other circle.
TEST(MpcClosedLoop, Skidpad) {
  const Outcome o = drive(*fsd::sim::skidpad_layout(), fsd::sim::Discipline::skidpad, 1);
  ASSERT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_TRUE(o.run.skidpad.sequence_ok) << o.run.skidpad.error;
  EXPECT_TRUE(o.run.stopped_in_exit_lane);
  EXPECT_EQ(o.run.laps.size(), 4u);
  EXPECT_EQ(o.run.doo_total, 0);
  EXPECT_EQ(o.run.off_course_total, 0);
  EXPECT_EQ(o.stats.failures, 0);
  EXPECT_LE(o.worst_ratio, 1.15);
  std::printf("  skidpad progress: max |MPC - true| %.3f m, max backward step %.3f m\n", o.max_progress_error_m,
              o.max_progress_backstep_m);
  EXPECT_LT(o.max_progress_error_m, 0.5);
  EXPECT_LT(o.max_progress_backstep_m, 0.05);
}

/// The simulator's centerline as a spline with `spacing_m` and its origin moved by
/// `origin_fraction` of the length: another parametrisation of the same curve, like the
/// splines a planner hands over while the car drives.
fsd::planning::CenterlineSpline respaced(const fsd::sim::ReferencePath& path, double spacing_m,
                                         double origin_fraction) {
  std::vector<Eigen::Vector2d> pts;
  const double L = path.length_m();
  const int n = static_cast<int>(std::round(L / spacing_m));
  for (int i = 0; i < n; ++i) pts.push_back(path.point_at(std::fmod(L * (origin_fraction + double(i) / n), L)));
  return fsd::planning::CenterlineSpline::fit(pts, true).value();
}

// Swapping the centerline mid-lap, every 100 ms from 8 s on, between two parametrisations
// (2 m spacing, origin at the start line; 1.7 m spacing, origin 37 % of a lap on): the car
// keeps to the trackdrive goals.
TEST(MpcClosedLoop, CenterlineSwappedWhileDriving) {
  const fsd::Track track = *fsd::io::builtin_track("FSG19");
  fsd::sim::RunOptions opt;
  auto sc = fsd::sim::make_scenario(track, fsd::sim::Discipline::trackdrive, opt.vehicle);
  ASSERT_TRUE(sc);
  const auto a = fsd::closed_loop::spline_of(*sc->path).value();
  const auto b = respaced(*sc->path, 1.7, 0.37);
  int swaps = 0, failed = 0;
  double next_swap = 8.0;
  const Outcome o = drive(track, fsd::sim::Discipline::trackdrive, 2, [&](double t, MpcDriver& d) {
    if (t + 1e-9 < next_swap) return;
    next_swap += 0.1;
    if (!d.set_centerline(swaps % 2 == 0 ? b : a).ok()) ++failed;
    ++swaps;
  });
  std::printf("  %d centerline swaps\n", swaps);
  EXPECT_GT(swaps, 300);
  EXPECT_EQ(failed, 0);
  expect_trackdrive_goals(o, 2, "FSG19 with swaps");
  EXPECT_LT(o.run.max_lateral_error_m, 0.75);
}

}  // namespace
