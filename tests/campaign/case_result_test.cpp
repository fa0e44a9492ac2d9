// SPDX-License-Identifier: MIT
#include "fsd/campaign/case_result.hpp"

#include <gtest/gtest.h>

#include "campaign_test_util.hpp"

namespace {

namespace fc = fsd::campaign;
using fsd::testing::TempDir;
using fsd::testing::write_file;

const char* kSummary = R"({"mission": "trackdrive", "track": "FSG19", "seed": 3, "finished": false, "dnf": true,
 "dnf_reason": "lost", "laps": [{"time_s": 30.5, "ratio": 1.5, "doo": 1}, {"time_s": 22.25, "ratio": 1.1, "doo": 0}],
 "doo_total": 1, "off_course_total": 0, "realtime_factor": 23.4,
 "slam": {"map_rmse_m": 0.0625, "mapped_cones": 160},
 "modules": {"slam": {"median_ms": 0.5, "p99_ms": 1.5, "calls": 100, "last_failure": null}},
 "control": {"solve_ms_median": 1.2},
 "stack": {"phase": "finished", "mpc_restarts": 2}})";

TEST(CaseResult, ReadsTheOutcomeOfASummary) {
  auto r = fc::parse_summary(kSummary, "summary.json");
  ASSERT_TRUE(r) << r.error().message();
  const auto& o = r->outcome;
  EXPECT_EQ(o.run, fc::CaseOutcome::Run::ran);
  EXPECT_FALSE(o.finished);
  EXPECT_EQ(o.dnf_reason, "lost");
  EXPECT_EQ(o.doo, 1);
  EXPECT_EQ(o.lap_ratios, (std::vector<double>{1.5, 1.1}));
  EXPECT_EQ(o.mpc_restarts, 2);
  EXPECT_EQ(o.map_rmse_m, 0.0625);
}

TEST(CaseResult, FlattensEveryFigureInFileOrderAndSetsTheClockAside) {
  auto r = fc::parse_summary(kSummary, "summary.json");
  ASSERT_TRUE(r);
  std::vector<std::string> keys, values;
  for (const auto& f : r->figures) keys.push_back(f.key), values.push_back(f.value);
  EXPECT_EQ(keys, (std::vector<std::string>{"mission", "track", "seed", "finished", "dnf", "dnf_reason", "laps.1.time_s",
                                             "laps.1.ratio", "laps.1.doo", "laps.2.time_s", "laps.2.ratio", "laps.2.doo",
                                             "doo_total", "off_course_total", "slam.map_rmse_m", "slam.mapped_cones",
                                             "modules.slam.calls", "modules.slam.last_failure", "stack.phase",
                                             "stack.mpc_restarts"}));
  EXPECT_EQ(values[1], "FSG19");  // strings unquoted
  EXPECT_EQ(values[3], "false");
  EXPECT_EQ(values[10], "1.1");   // numbers as their shortest exact text
  EXPECT_EQ(values[14], "0.0625");
  EXPECT_EQ(values[17], "");      // null
  std::vector<std::string> clock;
  for (const auto& f : r->timings) clock.push_back(f.key);
  EXPECT_EQ(clock, (std::vector<std::string>{"realtime_factor", "modules.slam.median_ms", "modules.slam.p99_ms",
                                              "control.solve_ms_median"}));
}

TEST(CaseResult, WallClockFiguresAreRecognised) {
  EXPECT_TRUE(fc::is_wall_clock_figure("realtime_factor"));
  EXPECT_TRUE(fc::is_wall_clock_figure("modules.mpc.max_ms"));
  EXPECT_TRUE(fc::is_wall_clock_figure("control.solve_ms_max"));
  EXPECT_TRUE(fc::is_wall_clock_figure("wall_s"));
  EXPECT_FALSE(fc::is_wall_clock_figure("time_s"));
  EXPECT_FALSE(fc::is_wall_clock_figure("modules.mpc.calls"));
  EXPECT_FALSE(fc::is_wall_clock_figure("laps.3.ratio"));
}

TEST(CaseResult, ASummaryWithoutItsFiguresIsAParseErrorNamingTheFile) {
  auto r = fc::parse_summary(R"({"finished": true})", "x/summary.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message().substr(0, 16), "x/summary.json: ");
  EXPECT_FALSE(fc::parse_summary("{oops", "s.json"));
}

TEST(CaseResult, ACaseFolderIsReadOnlyWithTheCasesHash) {
  TempDir dir("case_result");
  EXPECT_EQ(fc::load_case_result(dir.path(), "h1").outcome.run, fc::CaseOutcome::Run::not_run);
  EXPECT_FALSE(fc::has_result(dir.path(), "h1"));
  write_file(dir / "result.json", fc::run_record_json({"c", "h1", 1, 0, 12.5}));
  EXPECT_FALSE(fc::has_result(dir.path(), "h1"));  // exit 1 (DNF) promises a summary
  write_file(dir / "summary.json", kSummary);
  EXPECT_TRUE(fc::has_result(dir.path(), "h1"));
  EXPECT_FALSE(fc::has_result(dir.path(), "h2"));
  const auto r = fc::load_case_result(dir.path(), "h1");
  EXPECT_EQ(r.outcome.run, fc::CaseOutcome::Run::ran);
  ASSERT_FALSE(r.timings.empty());
  EXPECT_EQ(r.timings[0].key, "wall_s");
  EXPECT_EQ(r.timings[0].value, "12.5");
  EXPECT_EQ(fc::load_case_result(dir.path(), "h2").outcome.run, fc::CaseOutcome::Run::not_run);
}

TEST(CaseResult, RefusalsAndCrashesAreErrorsWithWhatFsdSimSaid) {
  TempDir dir("case_error");
  write_file(dir / "result.json", fc::run_record_json({"c", "h", 2, 0, 0.1}));
  write_file(dir / "stderr.txt", "fsd-sim: starting\nfsd-sim: --laps only applies to trackdrive\n\n");
  EXPECT_TRUE(fc::has_result(dir.path(), "h"));
  auto r = fc::load_case_result(dir.path(), "h");
  EXPECT_EQ(r.outcome.run, fc::CaseOutcome::Run::error);
  EXPECT_EQ(r.outcome.error, "fsd-sim exit 2: fsd-sim: --laps only applies to trackdrive");
  write_file(dir / "result.json", fc::run_record_json({"c", "h", 0, 11, 0.1}));
  r = fc::load_case_result(dir.path(), "h");
  EXPECT_EQ(r.outcome.error.substr(0, 36), "fsd-sim ended by signal 11 (Segmenta");
}

TEST(CaseResult, RunRecordsRoundTrip) {
  const fc::RunRecord in{"FSG19_trackdrive_s1", "0123456789abcdef", 1, 0, 3.25};
  auto out = fc::parse_run_record(fc::run_record_json(in), "r.json");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->id, in.id);
  EXPECT_EQ(out->hash, in.hash);
  EXPECT_EQ(out->exit_code, 1);
  EXPECT_EQ(out->wall_s, 3.25);
  EXPECT_FALSE(fc::parse_run_record("{\"id\": 1}", "r.json"));
}

}  // namespace
