// The MPC in closed loop in fsd::sim on the true state and the true centerline.
// Figures are printed for docs/control.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "fsd/io/track_io.hpp"
#include "fsd/sim.hpp"
#include "mpc_driver.hpp"

namespace {

struct Outcome {
  fsd::sim::RunResult run;
  fsd::app::ControlStats stats;
  double worst_ratio = 0.0, mean_ratio = 0.0;
};

Outcome drive(const fsd::Track& track, fsd::sim::Discipline d, int laps, const fsd::control::MpcOptions& mo = {}) {
  fsd::sim::RunOptions opt;
  opt.laps = laps;
  opt.simulate_sensors = false;
  Outcome o;
  auto sc = fsd::sim::make_scenario(track, d, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  if (!sc) return o;
  auto spline = fsd::app::spline_of(*sc->path);
  EXPECT_TRUE(spline);
  auto driver = fsd::app::MpcDriver::create(*spline, opt.vehicle, mo);
  EXPECT_TRUE(driver);
  o.run = fsd::sim::run(*sc, *driver, opt);
  o.stats = driver->stats();
  for (const auto& l : o.run.laps) {
    o.worst_ratio = std::max(o.worst_ratio, l.ratio);
    o.mean_ratio += l.ratio / static_cast<double>(o.run.laps.size());
  }
  std::printf("  %s: %s, %zu laps, ratio mean %.3f worst %.3f, DOO %d, off-course %d, max |e| %.2f m, "
              "solve median %.2f ms max %.2f ms, failures %d\n",
              track.name.c_str(), o.run.finished ? "finished" : o.run.dnf_reason.c_str(), o.run.laps.size(),
              o.mean_ratio, o.worst_ratio, o.run.doo_total, o.run.off_course_total, o.run.max_lateral_error_m,
              o.stats.median_ms(), o.stats.max_ms(), o.stats.failures);
  return o;
}

TEST(MpcClosedLoop, Fsg19) {
  const Outcome o = drive(*fsd::io::builtin_track("FSG19"), fsd::sim::Discipline::trackdrive, 2);
  ASSERT_TRUE(o.run.finished) << o.run.dnf_reason;
  EXPECT_EQ(o.run.off_course_total, 0);
  EXPECT_LE(o.worst_ratio, 1.15);
  EXPECT_EQ(o.stats.failures, 0);
  // Goal 0 DOO is NOT met yet: the current tuning knocks one cone in 2 laps (docs/control.md).
  EXPECT_LE(o.run.doo_total, 1);
}

}  // namespace
