// SPDX-License-Identifier: MIT
// The rules checker on lists out of driving order and on duplicates (issue 35
// item 1, issue 41 item 2), and its O(n log n) kernels against the all-pairs
// versions they replaced (lane width, crossings, curvature windows, turn chords).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "data_path.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/sim/track_generator.hpp"
#include "fsd/sim/track_rules.hpp"

namespace {

using fsd::ConeColor;
using fsd::Track;
using fsd::sim::TrackRule;
namespace d = fsd::sim::detail;

Track shuffled(Track t, std::uint64_t seed) {
  d::SplitMix64 rng(seed);
  for (ConeColor c : {ConeColor::blue, ConeColor::yellow}) {
    auto& v = t.of(c);
    for (std::size_t i = v.size() - 1; i > 0; --i)
      std::swap(v[i], v[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i)))]);
  }
  return t;
}

fsd::sim::TrackRulesReport check(const Track& t) {
  const auto r = fsd::sim::check_track_rules(t);
  EXPECT_TRUE(r) << r.error().message();
  return r ? *r : fsd::sim::TrackRulesReport{};
}

bool has_note(const fsd::sim::TrackRulesReport& r, const std::string& note) {
  return std::find(r.notes.begin(), r.notes.end(), note) != r.notes.end();
}

TEST(TrackRulesOrder, ShuffledListsOfValidTracksAreValidWithANote) {
  std::vector<Track> tracks;
  for (const char* rel : {"tracks/pacsim/FSG19.yaml", "tracks/eufs_sim/comp_2021.csv",
                          "tracks/track_database/fsds_competition_1_cones.csv"})
    tracks.push_back(*fsd::io::read_track(fsd::testing::data_path(rel)));
  for (std::uint64_t seed = 0; seed < 40; ++seed) tracks.push_back(*fsd::sim::generate_track(seed));
  for (const Track& t : tracks) {
    const auto clean = check(t);
    ASSERT_TRUE(clean.ok()) << t.name << "\n" << clean.summary();
    EXPECT_TRUE(clean.notes.empty()) << t.name << ": " << clean.notes.front();
    const auto r = check(shuffled(t, 3));
    EXPECT_TRUE(r.ok()) << t.name << "\n" << r.summary();
    EXPECT_TRUE(has_note(r, "left (blue) boundary list out of order (reordered)")) << t.name;
    EXPECT_TRUE(has_note(r, "right (yellow) boundary list out of order (reordered)")) << t.name;
    EXPECT_NE(r.summary().find("note: left (blue) boundary list out of order (reordered)"), std::string::npos);
    // Same measurements as the clean lists, to rounding of the summed lengths.
    EXPECT_NEAR(r.lap_length_m, clean.lap_length_m, 1e-6 * clean.lap_length_m) << t.name;
    EXPECT_DOUBLE_EQ(r.max_cone_gap_m, clean.max_cone_gap_m) << t.name;
  }
}

TEST(TrackRulesOrder, EveryConeListedTwiceIsValidWithANote) {
  Track t = *fsd::io::builtin_track("FSG19");
  const std::size_t n = t.cone_count();
  for (auto& list : t.cones) {
    const auto copy = list;
    list.insert(list.end(), copy.begin(), copy.end());
  }
  const auto r = check(t);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_TRUE(has_note(r, std::to_string(n) + " duplicate cones (listed twice) merged")) << r.summary();
}

TEST(TrackRulesOrder, CoordinatesOutsideTheExtentAreInvalidValues) {
  Track t = *fsd::io::builtin_track("FSG19");
  t.of(ConeColor::blue)[10].position.x() = 1682000000.0;
  const auto r = check(t);
  EXPECT_TRUE(r.has(TrackRule::invalid_value)) << r.summary();
  EXPECT_EQ(r.violations.size(), 1u) << r.summary();
}

// ---- the kernels against their all-pairs versions ---------------------------

/// The all-pairs lane width the grid search replaced (windowed, arc-interpolated).
std::vector<double> brute_width(const d::Boundary& a, const d::Boundary& other, double window, double max_width) {
  std::vector<double> w(a.n(), std::numeric_limits<double>::infinity());
  const double la = a.length, lo = other.length;
  std::size_t o0 = 0;
  for (std::size_t j = 0; j < other.n(); ++j)
    if (d::dist(a.p[0], other.p[j]) < d::dist(a.p[0], other.p[o0])) o0 = j;
  for (std::size_t i = 0; i < a.n(); ++i)
    for (std::size_t j = 0; j < other.segments(); ++j) {
      const double f0 = other.arc(o0, j) / lo, f1 = f0 + d::dist(other.p[j], other.p[other.next(j)]) / lo;
      double df = std::abs(a.s[i] / la - f0), df1 = std::abs(a.s[i] / la - f1);
      df = std::min(df, 1.0 - df);
      df1 = std::min(df1, std::abs(1.0 - df1));
      if (df > window && df1 > window) continue;
      w[i] = std::min(w[i], d::point_arc_distance(a.p[i], other.p[j], other.p[other.next(j)], other.seg_kappa[j]));
    }
  for (double& x : w)
    if (x > max_width) x = std::numeric_limits<double>::infinity();
  return w;
}

d::Sides noisy_sides(std::uint64_t seed, double noise) {
  Track t = *fsd::sim::generate_track(seed);
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::normal_distribution<double> n(0.0, noise);
  for (auto& c : t.of(ConeColor::blue)) c.position += Eigen::Vector2d(n(rng), n(rng));
  for (auto& c : t.of(ConeColor::yellow)) c.position += Eigen::Vector2d(n(rng), n(rng));
  d::Sides s{d::make_boundary(t.of(ConeColor::blue), true), d::make_boundary(t.of(ConeColor::yellow), true)};
  d::compute_segment_curvature(s[0]);
  d::compute_segment_curvature(s[1]);
  return s;
}

TEST(TrackRulesKernels, LaneWidthEqualsTheAllPairsSearch) {
  for (std::uint64_t seed = 0; seed < 20; ++seed)
    for (double noise : {0.0, 0.5, 3.0}) {
      d::Sides s = noisy_sides(seed, noise);
      for (double max_width : {50.0, 4.0}) {
        const auto want = brute_width(s[0], s[1], 0.2, max_width);
        d::compute_width(s[0], s[1], 0.2, max_width);
        ASSERT_EQ(s[0].width.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i)
          EXPECT_EQ(s[0].width[i], want[i]) << "seed " << seed << " noise " << noise << " cone " << i;
      }
    }
}

TEST(TrackRulesKernels, CrossingsEqualTheAllPairsTest) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const d::Sides s = noisy_sides(seed, seed % 2 ? 2.0 : 6.0);  // tangled boundaries
    std::vector<std::array<std::size_t, 4>> want;
    for (std::size_t k = 0; k < 2; ++k)
      for (std::size_t i = 0; i < s[k].segments(); ++i)
        for (std::size_t j = i + 2; j < s[k].segments(); ++j)
          if (!(i == 0 && j + 1 == s[k].segments()) &&
              d::segments_intersect(s[k].p[i], s[k].p[s[k].next(i)], s[k].p[j], s[k].p[s[k].next(j)]))
            want.push_back({k, i, k, j});
    for (std::size_t i = 0; i < s[0].segments(); ++i)
      for (std::size_t j = 0; j < s[1].segments(); ++j)
        if (d::segments_intersect(s[0].p[i], s[0].p[s[0].next(i)], s[1].p[j], s[1].p[s[1].next(j)]))
          want.push_back({0, i, 1, j});
    std::sort(want.begin(), want.end());
    const auto all = d::find_crossings(s, std::numeric_limits<std::size_t>::max());
    auto got = all.first[0];
    got.insert(got.end(), all.first[1].begin(), all.first[1].end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want) << "seed " << seed;
    EXPECT_EQ(all.total[0] + all.total[1], want.size()) << "seed " << seed;
    EXPECT_FALSE(want.empty()) << "seed " << seed << ": the test needs crossings";
    // Capped: the first 5 of each rule in order, all counted.
    const auto capped = d::find_crossings(s, 5);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(capped.total[k], all.total[k]);
      const std::size_t n = std::min<std::size_t>(5, all.first[k].size());
      EXPECT_EQ(capped.first[k], std::vector<d::SegmentPair>(all.first[k].begin(), all.first[k].begin() + static_cast<std::ptrdiff_t>(n)));
    }
  }
}

TEST(TrackRulesKernels, CurvatureWindowsEqualTheStepWalk) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    d::Sides s = noisy_sides(seed, 0.3);
    for (bool closed : {true, false}) {
      d::Boundary b = s[0];
      b.closed = closed;
      if (!closed) b.length = b.s.back();
      for (double window : {0.5, 3.0, 8.0, 1e4}) {
        const std::size_t n = b.n();
        for (std::size_t i = 0; i < n; ++i) {
          if (!closed && (i == 0 || i + 1 == n)) continue;
          std::size_t j = i, k = i;
          double dj = 0.0, dk = 0.0;
          for (std::size_t step = 0; step < n / 2 && dj < window; ++step) {
            if (!closed && j == 0) break;
            dj += d::dist(b.p[b.prev(j)], b.p[j]);
            j = b.prev(j);
          }
          for (std::size_t step = 0; step < n / 2 && dk < window; ++step) {
            if (!closed && k + 1 == n) break;
            dk += d::dist(b.p[k], b.p[b.next(k)]);
            k = b.next(k);
          }
          EXPECT_EQ((i + n - d::window_steps(b, i, window, -1)) % n, j) << i << " window " << window;
          EXPECT_EQ((i + d::window_steps(b, i, window, +1)) % n, k) << i << " window " << window;
        }
      }
    }
  }
}

TEST(TrackRulesKernels, LargestChordEqualsAllPairs) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (std::size_t n : {2u, 10u, 65u, 300u, 2000u}) {
    std::vector<d::P2> pts;
    for (std::size_t i = 0; i < n; ++i) pts.push_back({u(rng), u(rng)});
    if (n == 2000)
      for (std::size_t i = 0; i < n; ++i) pts[i] = {40.0 * std::cos(0.003 * i), 40.0 * std::sin(0.003 * i)};
    double want = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) want = std::max(want, d::dist(pts[i], pts[j]));
    EXPECT_NEAR(d::max_pairwise_distance(pts), want, 1e-12 * want) << n;
  }
}

}  // namespace
