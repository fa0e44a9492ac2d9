// SPDX-License-Identifier: MIT
// Plausible files are never refused (issue 41 item 2, issue 35 item 1) and
// implausible geometry is refused with file, line and rule (issue 41 item 1);
// what a reader assumes is a warning (issue 41 item 4).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "data_path.hpp"
#include "fsd/io/track_io.hpp"

namespace {

using fsd::ConeColor;
using fsd::io::parse_track_file;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kEufsHeader = "tag,x,y,direction,x_variance,y_variance,xy_covariance\n";

/// A closed EUFS ring: 12 blue cones on radius 10, 12 yellow on radius 14, car at the gate at angle 0.
std::string eufs_ring(bool with_start = true) {
  std::string s = kEufsHeader;
  if (with_start) s += "car_start,12,0,1.5707963,0,0,0\n";
  for (const char* tag : {"blue", "yellow"})
    for (int i = 0; i < 12; ++i) {
      const double r = std::string(tag) == "blue" ? 10.0 : 14.0, a = 2.0 * 3.141592653589793 * i / 12;
      s += std::string(tag) + "," + std::to_string(r * std::cos(a)) + "," + std::to_string(r * std::sin(a)) +
           ",0,0.01,0.01,0\n";
    }
  return s;
}

fsd::io::TrackFile ok(const std::string& content, const char* source = "t.csv") {
  auto f = parse_track_file(content, source);
  EXPECT_TRUE(f) << source << ": " << (f ? "" : f.error().message());
  return f ? *f : fsd::io::TrackFile{};
}

void expect_error(const std::string& content, const std::string& message, const char* source = "t.csv") {
  const auto f = parse_track_file(content, source);
  ASSERT_FALSE(f) << "accepted: " << message;
  EXPECT_EQ(f.error().message().rfind(source, 0), 0u) << f.error().message();
  EXPECT_NE(f.error().message().find(message), std::string::npos) << f.error().message();
}

// ---- format detection as lenient as the readers ----------------------------

TEST(LenientRead, ByteOrderMarkOnYamlAndCsv) {
  const std::string yaml = read(fsd::testing::data_path("tracks/pacsim/FSG19.yaml"));
  EXPECT_EQ(ok("\xEF\xBB\xBF" + yaml, "fsg.yaml").track.count(ConeColor::blue), 82u);
  EXPECT_EQ(ok("\xEF\xBB\xBF" + eufs_ring()).track.count(ConeColor::yellow), 12u);
  EXPECT_EQ(fsd::io::detect_track_format("\xEF\xBB\xBF" + eufs_ring()), fsd::io::TrackFormat::eufs_csv);
}

TEST(LenientRead, CommentLinesBeforeTheHeader) {
  const auto e = ok("# exported by a tool\n# units: m\n" + eufs_ring());
  EXPECT_EQ(e.track.count(ConeColor::blue), 12u);
  EXPECT_TRUE(e.track.closed);
  const auto f = ok("# canonical\nfsd_track,1\nclosed,1\nstart,0,0,0\ncone,blue,1,2,0,0,0\n");
  EXPECT_EQ(f.track.count(ConeColor::blue), 1u);
  const std::string yaml = read(fsd::testing::data_path("tracks/pacsim/FSG19.yaml"));
  EXPECT_EQ(ok("# FSG 2019\n" + yaml, "fsg.yaml").track.count(ConeColor::yellow), 73u);
}

TEST(LenientRead, ColumnsInAnotherOrderWithSpacesAfterCommas) {
  const auto t = ok("x, y, tag, xy_covariance, y_variance, x_variance, direction\n"
                    "1.5, -2, blue, 0, 0.04, 0.01, 0\n4, 2, yellow, 0, 0.01, 0.01, 0\n")
                     .track;
  ASSERT_EQ(t.count(ConeColor::blue), 1u);
  EXPECT_EQ(t.of(ConeColor::blue)[0].position, Eigen::Vector2d(1.5, -2.0));
  EXPECT_DOUBLE_EQ(t.of(ConeColor::blue)[0].covariance(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(t.of(ConeColor::blue)[0].covariance(1, 1), 0.04);
  const auto e = ok("X,cone_type , Y,std_X,std_Y\n3, big_orange, 4, 0.1, 0.2\n", "e_cones.csv").track;
  ASSERT_EQ(e.count(ConeColor::orange_big), 1u);
  EXPECT_EQ(e.of(ConeColor::orange_big)[0].position, Eigen::Vector2d(3, 4));
}

TEST(LenientRead, YamlBooleansInAnyCase) {
  const std::string yaml = read(fsd::testing::data_path("tracks/pacsim/FSG19.yaml"));
  const auto at = yaml.find("lanesFirstWithLastConnected: true");
  ASSERT_NE(at, std::string::npos);
  for (const char* v : {"True", "TRUE", "yes", "On"}) {
    std::string y = yaml;
    y.replace(at, std::string("lanesFirstWithLastConnected: true").size(),
              std::string("lanesFirstWithLastConnected: ") + v);
    EXPECT_TRUE(ok(y, "fsg.yaml").track.closed) << v;
  }
  std::string y = yaml;
  y.replace(at, std::string("lanesFirstWithLastConnected: true").size(), "lanesFirstWithLastConnected: False");
  EXPECT_FALSE(ok(y, "fsg.yaml").track.closed);
}

TEST(LenientRead, DetectionFailureSaysWhatItLookedForAndFound) {
  expect_error("hello world\nthis is not a track\n",
               "t.csv:1: not a track file: looked for a first line 'fsd_track,1' (fsd_csv), a CSV header naming "
               "the columns tag, x, y (EUFS) or cone_type, X, Y (EPFL), or a YAML key 'track:' (PacSim) or "
               "'cones_left:' / 'cones_right:' (fssim); found 'hello world'");
  expect_error("# a comment\nTag,X,Y\n", ":2: not a track file");
  expect_error("# a comment\nTag,X,Y\n", "found 'Tag,X,Y'");
  expect_error(std::string("\x01\x02zz\n"), "found '\\x01\\x02zz'");
}

// ---- EPFL centerline with a commented header (issue 35) ---------------------

TEST(LenientRead, EpflCenterlineWithACommentedHeaderLoads) {
  const std::string cones = read(fsd::testing::data_path("tracks/track_database/fsds_competition_1_cones.csv"));
  std::string centerline = read(fsd::testing::data_path("tracks/track_database/fsds_competition_1_center_line.csv"));
  ASSERT_EQ(centerline.rfind("x,y,right_width,left_width\n", 0), 0u);
  const auto plain = parse_track_file(cones, "a_cones.csv", centerline, "a_center_line.csv");
  ASSERT_TRUE(plain);
  centerline = "# " + centerline;
  const auto commented = parse_track_file(cones, "a_cones.csv", centerline, "a_center_line.csv");
  ASSERT_TRUE(commented) << commented.error().message();
  ASSERT_TRUE(commented->track.centerline);
  ASSERT_EQ(commented->track.centerline->size(), plain->track.centerline->size());
  EXPECT_EQ(commented->track.centerline->back().x, plain->track.centerline->back().x);
  EXPECT_EQ(commented->track.centerline->back().width_left_m, plain->track.centerline->back().width_left_m);
  EXPECT_TRUE(commented->warnings.empty()) << commented->warnings.front();
  // Commented cones header too.
  EXPECT_EQ(ok("# " + cones, "b_cones.csv").track.count(ConeColor::blue), 85u);
}

TEST(LenientRead, ATrulyMissingColumnIsStillNamed) {
  const std::string cones = "cone_type,X,Y,std_X,std_Y\nblue,1,2,0,0\nyellow,1,5,0,0\n";
  const auto f = parse_track_file(cones, "a_cones.csv", std::string("# x,y,right_width\n1,2,3\n"), "a_center_line.csv");
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message().find("a_center_line.csv:1: missing column 'left_width'"), std::string::npos)
      << f.error().message();
  expect_error("tag,x,y,direction\nblue,1,2,0\n", "t.csv:1: missing column 'x_variance'");
  expect_error("tag,x,y,x,direction,x_variance,y_variance,xy_covariance\nblue,1,2,0\n", "column 'x' appears twice");
}

// ---- PacSim time_keeping entries of any class (issue 35) --------------------

TEST(LenientRead, PacsimTimeKeepingEntriesAreTimingPointsWhateverTheirClass) {
  std::string yaml = read(fsd::testing::data_path("tracks/pacsim/FSG19.yaml"));
  for (std::size_t at = yaml.find("class: timekeeping"); at != std::string::npos; at = yaml.find("class: timekeeping"))
    yaml.replace(at, std::string("class: timekeeping").size(), "class: unknown");
  const auto t = ok(yaml, "fsg.yaml").track;
  EXPECT_EQ(t.timekeeping.size(), 1u);
  EXPECT_EQ(t.count(ConeColor::unknown), 0u);
  EXPECT_DOUBLE_EQ(t.timekeeping[0].a.x(), 7.166975790251246);
}

// ---- duplicates: a warning naming the lines, the lap stays closed -----------

TEST(LenientRead, EveryConeListedTwiceIsAWarningAndTheLapStaysClosed) {
  const std::string once = eufs_ring();
  std::string twice = once;
  twice += once.substr(once.find("blue"));  // every cone again, same order
  const auto f = ok(twice);
  EXPECT_EQ(f.track.count(ConeColor::blue), 24u);  // kept as listed
  EXPECT_TRUE(f.track.closed);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("t.csv: 24 cones are listed twice"), std::string::npos) << f.warnings[0];
  EXPECT_NE(f.warnings[0].find("line 27 repeats line 3"), std::string::npos) << f.warnings[0];
  EXPECT_TRUE(ok(once).warnings.empty());
}

// ---- geometry plausibility on read: file, line and rule ---------------------

TEST(LenientRead, ImplausibleCoordinatesAreRefusedWithFileLineAndRule) {
  std::string yaml = read(fsd::testing::data_path("tracks/pacsim/FSG19.yaml"));
  const auto at = yaml.find("- position: [8.255313378836474");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(yaml.begin(), yaml.begin() + static_cast<long>(at), '\n'));
  for (const char* v : {"1682000000", "1e308", "-10000.5"}) {
    std::string y = yaml;
    y.replace(at, std::string("- position: [8.255313378836474").size(), std::string("- position: [") + v);
    expect_error(y, "fsg.yaml:" + std::to_string(line) + ": extent: left.position x = ", "fsg.yaml");
  }
  std::string y = yaml;
  y.replace(at, std::string("- position: [8.255313378836474").size(), "- position: [10000");
  EXPECT_TRUE(parse_track_file(y, "fsg.yaml"));  // on the limit
  expect_error(kEufsHeader + "blue,1682000000,1,0,0,0,0\n", "t.csv:2: extent: column 'x' = 1682000000 m");
  expect_error("fsd_track,1\ncone,blue,1,2e5,0,0,0\n", "t.csv:2: extent: cone y = 200000 m");
}

TEST(LenientRead, TooManyConesIsRefusedOnTheLineThatExceedsTheLimit) {
  fsd::GeometryLimits limits;
  limits.max_cones = 20;
  const auto f = parse_track_file(eufs_ring(), "t.csv", std::nullopt, "centerline", limits);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message().find("t.csv:23: cone_count: more than 20 cones"), std::string::npos)
      << f.error().message();
}

TEST(LenientRead, VariancesMustBeVariances) {
  expect_error(kEufsHeader + "blue,1,1,0,-0.01,0.01,0\n", "t.csv:2: column 'x_variance': '-0.01' is negative");
  expect_error(kEufsHeader + "blue,1,1,0,0.01,0.01,0.5\n", "t.csv:2: covariance: xy^2 exceeds xx * yy");
  expect_error("cone_type,X,Y,std_X,std_Y\nblue,1,1,1e200,0\n", "t.csv:2: std_X/std_Y: the variance");
  expect_error("fsd_track,1\ncone,blue,1,2,0,0,-1\n", "t.csv:2: cov_yy: '-1' is negative");
}

// ---- missing companions and start poses: warnings with the default used ------

TEST(LenientRead, EufsWithoutCarStartWarnsAndStartsAtTheFirstGate) {
  const auto f = ok(eufs_ring(false));
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("t.csv: the file gives no start pose; using one at the gate of the first blue cone"),
            std::string::npos)
      << f.warnings[0];
  // First blue cone (10, 0), nearest yellow (14, 0): gate centre (12, 0); counter-clockwise
  // ring with blue inside, so the car faces +y.
  EXPECT_NEAR(f.track.start.x, 12.0, 1e-9);
  EXPECT_NEAR(f.track.start.y, 0.0, 1e-9);
  EXPECT_NEAR(f.track.start.yaw, 0.5 * 3.141592653589793, 1e-9);
}

TEST(LenientRead, EufsWithoutCarStartUsesTheBigOrangeLine) {
  std::string s = eufs_ring(false);
  s += "big_orange,11.7,-0.2,0,0,0,0\nbig_orange,11.7,0.2,0,0,0,0\nbig_orange,12.3,-0.2,0,0,0,0\nbig_orange,12.3,0.2,0,0,0,0\n";
  const auto f = ok(s);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("0.30 m behind the start line through the big orange cones at (12.00, 0.00)"),
            std::string::npos)
      << f.warnings[0];
  EXPECT_NEAR(f.track.start.x, 12.0, 1e-9);
  EXPECT_NEAR(f.track.start.y, -0.3, 1e-9);
}

TEST(LenientRead, EpflConesWithoutTheirCenterlineWarn) {
  const std::string cones = read(fsd::testing::data_path("tracks/track_database/fsds_competition_1_cones.csv"));
  const auto f = ok(cones, "/x/fsds_competition_1_cones.csv");
  EXPECT_FALSE(f.track.centerline);
  ASSERT_EQ(f.warnings.size(), 2u);
  EXPECT_NE(f.warnings[0].find("no EPFL centerline file (fsds_competition_1_center_line.csv)"), std::string::npos)
      << f.warnings[0];
  EXPECT_NE(f.warnings[1].find("no start pose; using one 0.30 m behind the start line"), std::string::npos)
      << f.warnings[1];
  // The file's own centerline starts at the line, heading +y (tests/io/track_io_test.cpp).
  EXPECT_NEAR(f.track.start.yaw, 0.5 * 3.141592653589793, 0.05);
  EXPECT_NEAR(f.track.start.x, -0.274, 0.3);
}

}  // namespace
