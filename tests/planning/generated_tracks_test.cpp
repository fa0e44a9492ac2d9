// SPDX-License-Identifier: MIT
// Full-map centerline search on 100 generated tracks (fsd::sim's generator gives the
// true centerline): the gate polyline covers >= 99 % of it within 0.3 m and never
// crosses a boundary; plus the same on the colour-blind map.
#include <gtest/gtest.h>

#include <cstdio>

#include "fsd/planning/centerline.hpp"
#include "fsd/sim/track_generator.hpp"
#include "test_tracks.hpp"

namespace {

using namespace fsd;
using namespace fsd::planning;
using namespace fsd::planning::testing;

double covered_fraction(const std::vector<Eigen::Vector2d>& truth, const std::vector<Eigen::Vector2d>& path,
                        double tol) {
  const auto dense = densify(truth, true, 0.25);
  std::size_t in = 0;
  for (const auto& p : dense) in += distance_to_polyline(p, path, true) <= tol;
  return static_cast<double>(in) / static_cast<double>(dense.size());
}

void run_generated(bool colour_blind) {
  int closed = 0, crossings = 0;
  double worst = 1.0, sum = 0.0;
  std::uint64_t worst_seed = 0;
  const int n = 100;
  for (std::uint64_t seed = 0; seed < n; ++seed) {
    auto t = sim::generate_track(seed);
    ASSERT_TRUE(t) << "seed " << seed;
    if (colour_blind)
      for (auto& v : t->cones)
        for (auto& c : v)
          if (c.color == ConeColor::blue || c.color == ConeColor::yellow) c.color = ConeColor::unknown;
    const auto cl = compute_track_centerline(*t);
    ASSERT_TRUE(cl) << "seed " << seed << ": " << cl.error().to_string();
    closed += cl->closed;
    EXPECT_TRUE(cl->closed) << "seed " << seed << ": " << cl->message;
    const auto truth = centerline_points(*t);
    const double cov = covered_fraction(truth, cl->gate_points, 0.3);
    EXPECT_GE(cov, 0.99) << "seed " << seed;
    const int x = boundary_crossings(cl->gate_points, true, *t);
    EXPECT_EQ(x, 0) << "seed " << seed;
    crossings += x;
    sum += cov;
    if (cov < worst) {
      worst = cov;
      worst_seed = seed;
    }
  }
  std::printf("generated tracks%s: %d/%d closed, mean coverage %.2f %%, worst %.2f %% (seed %llu), "
              "%d boundary crossings\n",
              colour_blind ? " colour-blind" : "", closed, n, 100.0 * sum / n, 100.0 * worst,
              static_cast<unsigned long long>(worst_seed), crossings);
}

TEST(GeneratedTracks, FullMapCoversTheTrueCenterline) { run_generated(false); }
TEST(GeneratedTracks, FullMapColourBlind) { run_generated(true); }

}  // namespace
