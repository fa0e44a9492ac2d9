// SPDX-License-Identifier: MIT
#include "fsd/io/track_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "data_path.hpp"

namespace {

using fsd::ConeColor;
using fsd::io::read_track;
using fsd::testing::data_path;

struct Expect {
  const char* file;
  std::size_t blue, yellow, orange_small, orange_big, unknown;
  bool closed;
  std::size_t virtual_points, timekeeping_lines;
  bool has_centerline;
};

void PrintTo(const Expect& e, std::ostream* os) { *os << e.file; }

class UpstreamTrack : public ::testing::TestWithParam<Expect> {};

TEST_P(UpstreamTrack, LoadsWithTheRightCounts) {
  const Expect& e = GetParam();
  const auto t = read_track(data_path(std::string("tracks/") + e.file));
  ASSERT_TRUE(t) << t.error().to_string();
  EXPECT_EQ(t->count(ConeColor::blue), e.blue);
  EXPECT_EQ(t->count(ConeColor::yellow), e.yellow);
  EXPECT_EQ(t->count(ConeColor::orange_small), e.orange_small);
  EXPECT_EQ(t->count(ConeColor::orange_big), e.orange_big);
  EXPECT_EQ(t->count(ConeColor::unknown), e.unknown);
  EXPECT_EQ(t->closed, e.closed);
  EXPECT_EQ(t->virtual_boundary.size(), e.virtual_points);
  EXPECT_EQ(t->timekeeping.size(), e.timekeeping_lines);
  EXPECT_EQ(t->centerline.has_value(), e.has_centerline);
}

// Counts are independent of the reader: grep/awk counts of each class in the files.
INSTANTIATE_TEST_SUITE_P(
    AllFormats, UpstreamTrack,
    ::testing::Values(Expect{"pacsim/FSG19.yaml", 82, 73, 0, 0, 0, true, 0, 1, false},
                      Expect{"pacsim/acceleration.yaml", 14, 14, 31, 8, 0, false, 6, 2, false},
                      Expect{"pacsim/skidpad.yaml", 29, 29, 11, 4, 0, false, 4, 1, false},
                      Expect{"eufs_sim/comp_2021.csv", 156, 156, 0, 4, 0, true, 0, 0, false},
                      Expect{"track_database/fsds_competition_1_cones.csv", 85, 85, 0, 4, 0, true,
                             0, 0, true},
                      Expect{"fssim/acceleration.yaml", 14, 14, 42, 8, 0, false, 0, 2, false},
                      Expect{"fssim/skidpad.yaml", 29, 29, 12, 4, 0, false, 0, 1, false}),
    [](const auto& info) {
      std::string n = info.param.file;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(TrackIo, PacsimDetailsArePreserved) {
  const auto t = read_track(data_path("tracks/pacsim/FSG19.yaml"));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->name, "FSG19");
  EXPECT_DOUBLE_EQ(t->of(ConeColor::blue).front().position.x(), -0.74);
  EXPECT_DOUBLE_EQ(t->of(ConeColor::blue).front().position.y(), 1.682);
  EXPECT_DOUBLE_EQ(t->timekeeping[0].a.x(), 7.166975790251246);
  EXPECT_DOUBLE_EQ(t->timekeeping[0].b.y(), 6.806625052193919);
  // A closed lap of FSG19 is 200-500 m by the rules; both boundaries must be too.
  EXPECT_GT(t->left_length_m(), 200.0);
  EXPECT_LT(t->left_length_m(), 500.0);
}

TEST(TrackIo, EufsStartPoseAndCovariance) {
  const auto t = read_track(data_path("tracks/eufs_sim/comp_2021.csv"));
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(t->start.x, 20.92226);
  EXPECT_DOUBLE_EQ(t->start.y, -14.0325);
  EXPECT_DOUBLE_EQ(t->start.yaw, -3.126684);
  EXPECT_DOUBLE_EQ(t->of(ConeColor::blue).front().covariance(0, 0), 0.01);
}

TEST(TrackIo, EpflCenterlineIsLoadedWithWidths) {
  const auto t = read_track(data_path("tracks/track_database/fsds_competition_1_cones.csv"));
  ASSERT_TRUE(t);
  ASSERT_TRUE(t->centerline);
  EXPECT_GT(t->centerline->size(), 50u);
  const auto& p = t->centerline->front();
  EXPECT_DOUBLE_EQ(p.x, -2.740283249999957427e-01);
  EXPECT_DOUBLE_EQ(p.width_left_m, 1.726328125000002434e+00);
  // Start pose inferred from the first centerline segment (the file has none).
  EXPECT_DOUBLE_EQ(t->start.x, p.x);
  EXPECT_NEAR(t->start.yaw, std::atan2(6.871884770000008302 - 5.571884770000004927, 0.0), 1e-9);
}

TEST(TrackIo, DetectsFormatFromContentNotExtension) {
  // PacSim YAML saved with a .csv name still reads as PacSim.
  const auto src = data_path("tracks/pacsim/FSG19.yaml");
  const auto tmp = std::filesystem::temp_directory_path() / "fsd_detect_test.csv";
  std::filesystem::copy_file(src, tmp, std::filesystem::copy_options::overwrite_existing);
  const auto t = read_track(tmp);
  ASSERT_TRUE(t) << t.error().to_string();
  EXPECT_EQ(t->count(ConeColor::blue), 82u);
  std::filesystem::remove(tmp);
}

bool same(const fsd::Track& a, const fsd::Track& b) {
  if (a.name != b.name || a.closed != b.closed || a.start.x != b.start.x || a.start.y != b.start.y ||
      a.start.yaw != b.start.yaw || a.virtual_boundary != b.virtual_boundary ||
      a.timekeeping.size() != b.timekeeping.size() || a.centerline.has_value() != b.centerline.has_value())
    return false;
  for (std::size_t i = 0; i < a.timekeeping.size(); ++i)
    if (a.timekeeping[i].a != b.timekeeping[i].a || a.timekeeping[i].b != b.timekeeping[i].b) return false;
  for (std::size_t c = 0; c < fsd::kConeColorCount; ++c) {
    if (a.cones[c].size() != b.cones[c].size()) return false;
    for (std::size_t i = 0; i < a.cones[c].size(); ++i) {
      const auto &x = a.cones[c][i], &y = b.cones[c][i];
      if (x.position != y.position || x.covariance != y.covariance || x.color != y.color ||
          x.belief.mass != y.belief.mass)
        return false;
    }
  }
  if (a.centerline)
    for (std::size_t i = 0; i < a.centerline->size(); ++i) {
      const auto &p = (*a.centerline)[i], &q = (*b.centerline)[i];
      if (p.x != q.x || p.y != q.y || p.width_left_m != q.width_left_m || p.width_right_m != q.width_right_m)
        return false;
    }
  return true;
}

TEST(TrackIo, CanonicalFormatRoundTripsEveryUpstreamFileExactly) {
  for (const char* f : {"pacsim/FSG19.yaml", "pacsim/acceleration.yaml", "pacsim/skidpad.yaml",
                        "eufs_sim/comp_2021.csv", "track_database/fsds_competition_1_cones.csv",
                        "fssim/acceleration.yaml", "fssim/skidpad.yaml"}) {
    auto t = read_track(data_path(std::string("tracks/") + f));
    ASSERT_TRUE(t) << f;
    // Exercise the colour belief and an awkward double as well.
    t->cones[0].front().belief.add(ConeColor::blue, 0.1f);
    t->start.yaw = 0.1 + 0.2;
    const auto text = fsd::io::format_track(*t);
    ASSERT_TRUE(text) << f << ": " << text.error().to_string();
    const auto back = fsd::io::parse_track(*text, "roundtrip");
    ASSERT_TRUE(back) << f << ": " << back.error().to_string();
    EXPECT_TRUE(same(*t, *back)) << f;
    EXPECT_EQ(*fsd::io::format_track(*back), *text) << f;
  }
}

TEST(TrackIo, WriteAndReadFile) {
  const auto t = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(t);
  const auto tmp = std::filesystem::temp_directory_path() / "fsd_write_test.fsdtrack";
  ASSERT_TRUE(fsd::io::write_track(*t, tmp).ok());
  const auto back = read_track(tmp);
  ASSERT_TRUE(back);
  EXPECT_TRUE(same(*t, *back));
  std::filesystem::remove(tmp);
  EXPECT_FALSE(fsd::io::write_track(*t, "/nonexistent-dir/x.csv").ok());
}

TEST(TrackIo, BuiltinTracks) {
  const auto t = fsd::io::builtin_track();
  ASSERT_TRUE(t);
  EXPECT_EQ(t->name, "FSG19");
  EXPECT_EQ(t->count(ConeColor::blue), 82u);
  const auto bad = fsd::io::builtin_track("Monza");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message().find("available: FSG19, acceleration, skidpad"), std::string::npos);
}

// ---- broken files -----------------------------------------------------------

struct Broken {
  const char* name;
  const char* content;
  const char* message;  // expected substring, including the line number
};

void PrintTo(const Broken& b, std::ostream* os) { *os << b.name; }

class BrokenFile : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenFile, GivesAnErrorNamingFileLineAndProblem) {
  const Broken& b = GetParam();
  const auto t = fsd::io::parse_track(b.content, "broken.txt");
  ASSERT_FALSE(t) << b.name << " was accepted";
  EXPECT_EQ(t.error().code(), fsd::StatusCode::parse_error);
  EXPECT_NE(t.error().message().find(b.message), std::string::npos)
      << b.name << ": got '" << t.error().message() << "'";
  EXPECT_EQ(t.error().message().rfind("broken.txt", 0), 0u) << t.error().message();
}

constexpr const char* kPacsimHead =
    "track:\n  version: 1.0\n  lanesFirstWithLastConnected: true\n";

INSTANTIATE_TEST_SUITE_P(
    Table, BrokenFile,
    ::testing::Values(
        Broken{"empty", "", "broken.txt: empty file"},
        Broken{"whitespace", "  \n\n \n", "empty file"},
        Broken{"not a track", "hello world\nthis is not a track\n", "broken.txt:1: not a track file"},
        Broken{"epfl centerline alone", "x,y,right_width,left_width\n1,2,3,4\n", "EPFL centerline file"},
        Broken{"eufs missing column", "tag,x,y,direction\nblue,1,2,0\n", ":1: missing column 'x_variance'"},
        Broken{"eufs non-numeric", "tag,x,y,direction,x_variance,y_variance,xy_covariance\nblue,1,abc,0,0,0,0\n",
               ":2: column 'y': 'abc' is not a number"},
        Broken{"eufs NaN", "tag,x,y,direction,x_variance,y_variance,xy_covariance\nblue,nan,1,0,0,0,0\n",
               ":2: column 'x': 'nan' is not finite"},
        Broken{"eufs unknown class", "tag,x,y,direction,x_variance,y_variance,xy_covariance\n\npurple,1,1,0,0,0,0\n",
               ":3: unknown cone tag 'purple'"},
        Broken{"eufs short row", "tag,x,y,direction,x_variance,y_variance,xy_covariance\nblue,1,1\n",
               ":2: expected 7 columns, found 3"},
        // Found by fuzzing: a bad covariance number threw inside Eigen's comma initializer,
        // whose destructor then aborted (Eigen assertions on: the asan and dev presets).
        Broken{"eufs bad variance", "tag,x,y,direction,x_variance,y_variance,xy_covariance\nblue,1,2,0,0.01,0.\xfc,0\n",
               ":2: column 'y_variance'"},
        Broken{"eufs header only", "tag,x,y,direction,x_variance,y_variance,xy_covariance\n", "track has no cones"},
        Broken{"epfl unknown type", "cone_type,X,Y,Z,std_X,std_Y,std_Z,right,left\ngreen,1,2,0,0,0,0,0,1\n",
               ":2: unknown cone_type 'green'"},
        Broken{"epfl inf", "cone_type,X,Y,Z,std_X,std_Y,std_Z,right,left\nblue,1,inf,0,0,0,0,0,1\n",
               ":2: column 'Y': 'inf' is not finite"},
        Broken{"pacsim truncated", "track:\n  left:\n  - position: [1.0, 2.0\n", ":4: invalid YAML"},
        Broken{"pacsim missing right", "track:\n  left:\n  - position: [1.0, 2.0, 0.0]\n    class: blue\n",
               "missing list 'right'"},
        Broken{"pacsim unknown class",
               "track:\n  left:\n  - position: [1.0, 2.0, 0.0]\n    class: green\n  right: []\n",
               ":4: unknown cone class 'green'"},
        Broken{"pacsim bad number",
               "track:\n  left:\n  - position: [1.0, x2, 0.0]\n    class: blue\n  right: []\n",
               ":3: left.position: 'x2' is not a number"},
        Broken{"pacsim NaN", "track:\n  left:\n  - position: [.nan, 2, 0.0]\n    class: blue\n  right: []\n",
               ":3: left.position: '.nan' is not a number"},
        Broken{"pacsim bad flag", "track:\n  lanesFirstWithLastConnected: maybe\n  left: []\n  right: []\n",
               ":2: lanesFirstWithLastConnected must be true or false"},
        Broken{"pacsim odd timekeeping",
               "track:\n  left:\n  - position: [1, 2, 0]\n    class: blue\n  right: []\n  time_keeping:\n"
               "  - position: [0, 4, 0]\n    class: timekeeping\n",
               "timekeeping points must come in pairs"},
        Broken{"pacsim list not list", "track:\n  left: 5\n  right: []\n", ":2: 'left' must be a list"},
        Broken{"fssim point", "cones_left:\n- - 1.0\ncones_right: []\n", ":2: cones_left: expected a list [x, y]"},
        Broken{"fsd bad magic", "fsd_track,2\n", ":1: first line must be 'fsd_track,1'"},
        Broken{"fsd unknown record", "fsd_track,1\nclosed,1\nwheel,1,2\n", ":3: unknown record 'wheel'"},
        Broken{"fsd unknown colour", "fsd_track,1\ncone,green,1,2,0,0,0\n", ":2: unknown cone class 'green'"},
        Broken{"fsd field count", "fsd_track,1\ncone,blue,1,2\n", ":2: record 'cone' has 4 fields"},
        Broken{"fsd bad covariance", "fsd_track,1\ncone,blue,1,2,0.01,x,0.01\n", ":2: cov_xy"},
        // Found by fuzzing: the writer refused the name the reader had accepted.
        Broken{"fsd name with a control character", "fsd_track,1\nname,FSG\x1c" "19\ncone,blue,1,2,0,0,0\n",
               ":2: name: contains a control character"}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(TrackIo, MissingFileAndBrokenCenterlineNameTheRightFile) {
  const auto missing = read_track("/no/such/track.yaml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code(), fsd::StatusCode::not_found);
  EXPECT_NE(missing.error().message().find("/no/such/track.yaml"), std::string::npos);

  const auto dir = std::filesystem::temp_directory_path() / "fsd_epfl_broken";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "t_cones.csv") << "cone_type,X,Y,Z,std_X,std_Y,std_Z,right,left\nblue,1,2,0,0,0,0,0,1\n";
  std::ofstream(dir / "t_center_line.csv") << "x,y,right_width,left_width\n1,2,3\n";
  const auto t = read_track(dir / "t_cones.csv");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message().find("t_center_line.csv:2: expected 4 columns"), std::string::npos)
      << t.error().message();
  std::filesystem::remove_all(dir);
}

TEST(TrackIo, AFsdCsvNameIsTrimmedAndWrittenBackTheSame) {
  const auto t = fsd::io::parse_track("fsd_track,1\nname,  FSG 2019 \ncone,blue,1,2,0,0,0\n", "spaced.csv");
  ASSERT_TRUE(t) << t.error().message();
  EXPECT_EQ(t->name, "FSG 2019");
  const auto written = fsd::io::format_track(*t);
  ASSERT_TRUE(written) << written.error().message();
  const auto back = fsd::io::parse_track(*written, "back.csv");
  ASSERT_TRUE(back) << back.error().message();
  EXPECT_EQ(back->name, "FSG 2019");
}

}  // namespace
