// SPDX-License-Identifier: MIT
#include "fsd/campaign/report.hpp"

#include <gtest/gtest.h>

namespace {

namespace fc = fsd::campaign;

fc::ReportRow row(std::size_t index, const std::string& layout, std::int64_t seed, fc::CaseOutcome o,
                  std::vector<fc::Figure> figures, const fc::Criteria& criteria) {
  fc::ReportRow r;
  r.params.index = index;
  r.params.layout = layout;
  r.params.id = layout + "_s" + std::to_string(seed);
  r.params.mission = "trackdrive";
  r.params.seed = seed;
  r.params.sweep_values = {{"laps", "1"}};
  r.result.outcome = std::move(o);
  r.result.figures = std::move(figures);
  r.verdict = fc::evaluate(criteria, r.result.outcome);
  return r;
}

fc::CaseOutcome ran(bool finished, int doo, std::vector<double> ratios, std::string dnf = "") {
  fc::CaseOutcome o;
  o.run = fc::CaseOutcome::Run::ran;
  o.finished = finished;
  o.doo = doo;
  o.lap_ratios = std::move(ratios);
  o.dnf_reason = std::move(dnf);
  return o;
}

// Two layouts x three seeds, outcomes chosen so every figure below can be counted by hand.
struct SixCases : ::testing::Test {
  void SetUp() override {
    m.name = "six";
    m.campaign_file = "/c/six.yaml";
    m.criteria.max_lap1_ratio = 1.6;
    m.sweep_keys = {"laps"};
    const auto& c = m.criteria;
    rows.push_back(row(0, "A", 1, ran(true, 0, {1.4}), {{"finished", "true"}, {"laps.1.ratio", "1.4"}, {"doo_total", "0"}}, c));
    rows.push_back(row(1, "A", 2, ran(true, 2, {1.42}), {{"finished", "true"}, {"laps.1.ratio", "1.42"}, {"doo_total", "2"}}, c));
    rows.push_back(row(2, "A", 3, ran(true, 0, {1.5, 1.1}),
                       {{"finished", "true"}, {"laps.1.ratio", "1.5"}, {"laps.2.ratio", "1.1"}, {"doo_total", "0"}}, c));
    rows.push_back(row(3, "B", 1, ran(false, 1, {1.45}, "lost"),
                       {{"finished", "false"}, {"dnf_reason", "lost"}, {"laps.1.ratio", "1.45"}, {"doo_total", "1"}}, c));
    rows.push_back(row(4, "B", 2, fc::CaseOutcome{}, {}, c));
    rows.push_back(row(5, "B", 3, ran(true, 0, {1.7}), {{"finished", "true"}, {"laps.1.ratio", "1.7"}, {"doo_total", "0"}}, c));
    for (const auto& r : rows) m.cases.push_back(r.params);
  }
  fc::Manifest m;
  std::vector<fc::ReportRow> rows;
};

TEST_F(SixCases, CountsPassRatesPerGroup) {
  const auto a = fc::aggregate(m, rows);
  EXPECT_EQ(a.cases, 6);
  EXPECT_EQ(a.passed, 2);
  EXPECT_EQ(a.not_run, 1);
  EXPECT_EQ(a.errors, 0);
  ASSERT_EQ(a.groups.size(), 4u);  // layouts A, B; mission; laps = 1
  EXPECT_EQ(a.groups[0].dimension, "layout");
  EXPECT_EQ(a.groups[0].value, "A");
  EXPECT_EQ(a.groups[0].cases, 3);
  EXPECT_EQ(a.groups[0].passed, 2);
  EXPECT_EQ(a.groups[1].value, "B");
  EXPECT_EQ(a.groups[1].passed, 0);
  EXPECT_EQ(a.groups[2].dimension, "mission");
  EXPECT_EQ(a.groups[2].cases, 6);
  EXPECT_EQ(a.groups[3].dimension, "laps");
  EXPECT_EQ(a.groups[3].passed, 2);
}

TEST_F(SixCases, CountsFailureReasonsOncePerCaseMostFrequentFirst) {
  const auto a = fc::aggregate(m, rows);
  ASSERT_EQ(a.reasons.size(), 4u);
  EXPECT_EQ(a.reasons[0].reason, "DOO");  // A s2 and B s1
  EXPECT_EQ(a.reasons[0].cases, 2);
  EXPECT_EQ(a.reasons[1].reason, "DNF: lost");
  EXPECT_EQ(a.reasons[2].reason, "lap 1 ratio");
  EXPECT_EQ(a.reasons[3].reason, "not run");
  for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(a.reasons[i].cases, 1);
}

TEST_F(SixCases, RanksTheWorstCases) {
  // B s1: DNF with 2 failures; A s2: 1 failure, 2 cones; B s3: 1 failure, no cone; then the
  // passing cases by their slowest lap; B s2 has not run and is not ranked.
  EXPECT_EQ(fc::aggregate(m, rows).worst, (std::vector<std::size_t>{3, 1, 5, 2, 0}));
  EXPECT_EQ(fc::aggregate(m, rows, 2).worst, (std::vector<std::size_t>{3, 1}));
  EXPECT_DOUBLE_EQ(fc::badness(rows[3]), 1e5 + 2e3 + 1 + 0.145);
  EXPECT_DOUBLE_EQ(fc::badness(rows[4]), -1.0);
}

TEST_F(SixCases, WritesOneCsvRowPerCaseWithTheUnionOfFigures) {
  const std::string csv = fc::results_csv(m, rows);
  const std::string expected =
      "index,id,layout,mission,seed,seed_offset,profile,laps,status,failures,finished,dnf_reason,laps.1.ratio,laps.2.ratio,"
      "doo_total\n"
      "0,A_s1,A,trackdrive,1,,,1,pass,,true,,1.4,,0\n"
      "1,A_s2,A,trackdrive,2,,,1,fail,DOO (cones hit: 2 (limit 0)),true,,1.42,,2\n"
      "2,A_s3,A,trackdrive,3,,,1,pass,,true,,1.5,1.1,0\n"
      "3,B_s1,B,trackdrive,1,,,1,fail,DNF: lost; DOO (cones hit: 1 (limit 0)),false,lost,1.45,,1\n"
      "4,B_s2,B,trackdrive,2,,,1,not run,not run (no result with this case's hash),,,,,\n"
      "5,B_s3,B,trackdrive,3,,,1,fail,lap 1 ratio (lap 1 1.7000 x (limit 1.600)),true,,1.7,,0\n";
  EXPECT_EQ(csv, expected);
}

TEST_F(SixCases, TheMarkdownSummaryHoldsTheHandCountedFigures) {
  const std::string md = fc::results_md(m, rows, fc::aggregate(m, rows));
  for (const char* line : {"**2 of 6 cases passed (33.3 %)**; 3 failed, 0 fsd-sim errors, 1 not run.",
                           "| A | 3 | 2 | 66.7 % |", "| B | 3 | 0 | 0.0 % |", "| DOO | 2 |",
                           "- lap 1: 1.400 - 1.700 x (median 1.450, 5 cases)",
                           "| 1 | [B_s1](cases/B_s1/summary.json) | fail | DNF: lost; DOO (cones hit: 1 (limit 0)) | 1 | 1.450 |  | "
                           "[report.png](cases/B_s1/report.png) |",
                           "Criteria: finished, DOO <= 0, off-course <= 0, lap 1 <= 1.600 x QSS."})
    EXPECT_NE(md.find(line), std::string::npos) << line << "\nnot in:\n" << md;
}

TEST(Csv, QuotesFieldsThatNeedIt) {
  EXPECT_EQ(fc::csv_field("plain"), "plain");
  EXPECT_EQ(fc::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(fc::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(fc::csv_field("two\nlines"), "\"two\nlines\"");
}

}  // namespace
