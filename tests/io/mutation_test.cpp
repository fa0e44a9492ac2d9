// SPDX-License-Identifier: MIT
// Arbitrary bytes never crash a reader: mutated copies of every upstream file
// (bit flips, byte insertions and deletions, truncation, spliced lines) and
// random bytes are either read, with every value within the geometry limits, or
// refused with a message that starts with the file name. Fixed seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "data_path.hpp"
#include "fsd/io/track_io.hpp"

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string mutate(std::string s, std::mt19937& rng) {
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    switch (rng() % 6) {
      case 0: s[at] = static_cast<char>(s[at] ^ (1 << (rng() % 8))); break;  // bit flip
      case 1: s.insert(at, 1, static_cast<char>(rng() % 256)); break;
      case 2: s.erase(at, 1 + rng() % 16); break;
      case 3: s.resize(at); break;                                            // truncation
      case 4: s.insert(at, s.substr(rng() % s.size(), 1 + rng() % 200)); break;  // splice
      default: s.insert(at, std::string("1e308,-nan,\xEF\xBB\xBF#:[{\n").substr(rng() % 12, 4)); break;
    }
  }
  return s;
}

void expect_sane(const std::string& content, const std::string& source, std::optional<std::string_view> cl = {}) {
  const auto f = fsd::io::parse_track_file(content, source, cl, "cl.csv");
  if (!f) {
    const auto& m = f.error().message();
    EXPECT_TRUE(m.rfind(source, 0) == 0 || m.rfind("cl.csv", 0) == 0) << m;
    return;
  }
  EXPECT_TRUE(fsd::check_track_coordinates(f->track, fsd::GeometryLimits{}).ok());
  EXPECT_GT(f->track.cone_count(), 0u);
}

TEST(ReaderMutation, MutatedUpstreamFilesNeverCrash) {
  const char* files[] = {"pacsim/FSG19.yaml", "pacsim/skidpad.yaml", "fssim/acceleration.yaml",
                         "eufs_sim/comp_2021.csv", "track_database/fsds_competition_1_cones.csv"};
  const std::string centerline = read(fsd::testing::data_path("tracks/track_database/fsds_competition_1_center_line.csv"));
  std::mt19937 rng(41);
  for (const char* f : files) {
    const std::string original = read(fsd::testing::data_path(std::string("tracks/") + f));
    ASSERT_FALSE(original.empty()) << f;
    for (int k = 0; k < 300; ++k) expect_sane(mutate(original, rng), f);
  }
  const std::string cones = read(fsd::testing::data_path(std::string("tracks/") + files[4]));
  for (int k = 0; k < 200; ++k) expect_sane(cones, "c_cones.csv", mutate(centerline, rng));
}

TEST(ReaderMutation, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  for (int k = 0; k < 2000; ++k) {
    std::string s(rng() % 400, '\0');
    for (char& c : s) c = static_cast<char>(rng() % 256);
    if (k % 4 == 1) s = "fsd_track,1\n" + s;
    if (k % 4 == 2) s = "track:\n  left:\n" + s;
    if (k % 4 == 3) s = "tag,x,y,direction,x_variance,y_variance,xy_covariance\n" + s;
    expect_sane(s, "random.bin");
  }
}

TEST(ReaderMutation, DeeplyNestedYamlIsAnError) {
  const std::string deep = "track:\n  left: " + std::string(100000, '[') + "\n";
  const auto f = fsd::io::parse_track_file(deep, "deep.yaml");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().message().rfind("deep.yaml", 0), 0u) << f.error().message();
}

}  // namespace
