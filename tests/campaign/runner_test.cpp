// SPDX-License-Identifier: MIT
#include "fsd/campaign/runner.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "campaign_test_util.hpp"
#include "fsd/campaign/campaign_file.hpp"
#include "fsd/campaign/case_hash.hpp"
#include "fsd/campaign/report.hpp"

namespace {

namespace fc = fsd::campaign;
namespace fs = std::filesystem;
using fsd::testing::TempDir;
using fsd::testing::write_file;

// A stand-in for fsd-sim: a deterministic summary from --seed (seed % 3 == 0: DNF, odd:
// one cone), a random wall-clock figure; seed 13 is refused, seed 14 crashes.
const char* kFakeSim = R"(#!/bin/bash
out=""; seed=""
while [ $# -gt 0 ]; do
  case "$1" in --out) out="$2"; shift 2;; --seed) seed="$2"; shift 2;; *) shift;; esac
done
case "$seed" in
  13) echo "fsd-sim: starting" >&2; echo "fsd-sim: seed 13 is refused" >&2; exit 2;;
  14) kill -SEGV $$;;
esac
sleep 0.15
fin=true; [ $((seed % 3)) -eq 0 ] && fin=false
printf '{"finished": %s, "doo_total": %d, "off_course_total": 0, "laps": [{"ratio": 1.%02d}], "realtime_factor": %d}\n' \
  $fin $((seed % 2)) $seed $RANDOM > "$out/summary.json"
[ "$fin" = true ]
)";

class Runner : public ::testing::Test {
 protected:
  Runner() : dir_("runner_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    write_file(dir_ / "fsd-sim", kFakeSim);
    ::chmod((dir_ / "fsd-sim").c_str(), 0755);
  }

  std::vector<fc::PreparedCase> cases(const std::string& seeds, const std::string& sim_hash = "") {
    write_file(dir_ / "c.yaml", "layouts:\n  - builtin: FSG19\nsensor_seeds: " + seeds + "\n");
    auto spec = fc::load_campaign(dir_ / "c.yaml");
    EXPECT_TRUE(spec) << spec.error().message();
    auto expanded = fc::expand_cases(*spec);
    auto pc = fc::prepare_cases(*expanded, sim_hash.empty() ? *fc::file_hash(dir_ / "fsd-sim") : sim_hash);
    EXPECT_TRUE(pc);
    manifest_ = fc::make_manifest(*spec, *pc);
    return *pc;
  }

  fc::RunnerOptions options(const std::string& out, int jobs = 2) {
    fc::RunnerOptions o;
    o.jobs = jobs;
    o.fsd_sim = dir_ / "fsd-sim";
    o.out_dir = dir_ / out;
    return o;
  }

  std::string csv(const std::string& out) { return fc::results_csv(manifest_, fc::load_rows(manifest_, dir_ / out)); }

  /// Hidden folders in DIR/cases: temporary folders of cases in flight.
  int hidden(const std::string& out) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_ / out / "cases")) n += e.path().filename().string()[0] == '.' ? 1 : 0;
    return n;
  }

  TempDir dir_;
  fc::Manifest manifest_;
};

TEST_F(Runner, RunsEveryCaseOnceAndSkipsThemOnTheNextRun) {
  const auto pc = cases("1-6");
  auto sum = fc::run_cases(pc, options("out"));
  ASSERT_TRUE(sum) << sum.error().message();
  EXPECT_EQ(sum->selected, 6u);
  EXPECT_EQ(sum->ran, 6u);
  EXPECT_EQ(sum->skipped, 0u);
  EXPECT_FALSE(sum->stopped);
  EXPECT_EQ(hidden("out"), 0);
  for (const auto& c : pc) EXPECT_TRUE(fc::has_result(fc::case_dir(dir_ / "out", c.c.id), c.hash)) << c.c.id;
  const auto rows = fc::load_rows(manifest_, dir_ / "out");
  EXPECT_EQ(fc::aggregate(manifest_, rows).passed, 2);  // seeds 2 and 4: finished, no cone
  EXPECT_NE(fsd::testing::read_file(fc::case_dir(dir_ / "out", pc[0].c.id) / "command.txt").find("--seed 1"), std::string::npos);
  auto again = fc::run_cases(pc, options("out"));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->ran, 0u);
  EXPECT_EQ(again->skipped, 6u);
}

TEST_F(Runner, ACaseWithOtherInputsRunsAgain) {
  ASSERT_TRUE(fc::run_cases(cases("1-2"), options("out")));
  auto sum = fc::run_cases(cases("1-2", "another-simulator"), options("out"));
  ASSERT_TRUE(sum);
  EXPECT_EQ(sum->ran, 2u);
}

TEST_F(Runner, AStoppedCampaignLosesOnlyTheCasesInFlightAndResumesToTheSameTable) {
  const auto pc = cases("1-6");
  ASSERT_TRUE(fc::run_cases(pc, options("whole")));
  std::atomic<bool> stop{false};
  auto o = options("resumed");
  o.stop = &stop;
  auto sum = fc::run_cases(pc, o, [&](const fc::Progress& p) {
    if (p.done >= 2) stop = true;
  });
  ASSERT_TRUE(sum);
  EXPECT_TRUE(sum->stopped);
  EXPECT_GE(sum->ran, 2u);
  EXPECT_LT(sum->ran, 6u);
  EXPECT_EQ(hidden("resumed"), 0);  // the cases in flight left nothing behind
  std::size_t recorded = 0;
  for (const auto& c : pc) recorded += fc::has_result(fc::case_dir(dir_ / "resumed", c.c.id), c.hash) ? 1 : 0;
  EXPECT_EQ(recorded, sum->ran);
  auto rest = fc::run_cases(pc, options("resumed"));
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->skipped, sum->ran);
  EXPECT_EQ(rest->ran, 6u - sum->ran);
  EXPECT_EQ(csv("resumed"), csv("whole"));
}

TEST_F(Runner, ARefusedCaseIsRecordedAndNoMoreCasesStart) {
  const auto pc = cases("11-16");
  auto sum = fc::run_cases(pc, options("out", 1));
  ASSERT_TRUE(sum);
  EXPECT_EQ(sum->ran, 3u);  // 11, 12, 13
  EXPECT_EQ(sum->refused, 1u);
  EXPECT_EQ(sum->first_refusal, "FSG19_trackdrive_s13: fsd-sim: seed 13 is refused");
  const auto rows = fc::load_rows(manifest_, dir_ / "out");
  EXPECT_EQ(rows[2].result.outcome.run, fc::CaseOutcome::Run::error);
  EXPECT_EQ(rows[2].result.outcome.error, "fsd-sim exit 2: fsd-sim: seed 13 is refused");
  EXPECT_EQ(rows[3].result.outcome.run, fc::CaseOutcome::Run::not_run);
}

TEST_F(Runner, ACrashIsRecordedAsAnErrorAndOnlyTheSelectedCasesRun) {
  const auto pc = cases("11-16");
  auto o = options("out");
  o.only = fc::IndexRange{3, 4};  // seeds 14 (crashes) and 15
  auto sum = fc::run_cases(pc, o);
  ASSERT_TRUE(sum);
  EXPECT_EQ(sum->selected, 2u);
  EXPECT_EQ(sum->ran, 2u);
  const auto rows = fc::load_rows(manifest_, dir_ / "out");
  EXPECT_EQ(rows[3].result.outcome.run, fc::CaseOutcome::Run::error);
  EXPECT_EQ(rows[3].result.outcome.error.substr(0, 26), "fsd-sim ended by signal 11");
  EXPECT_EQ(rows[4].result.outcome.run, fc::CaseOutcome::Run::ran);
  EXPECT_EQ(rows[0].result.outcome.run, fc::CaseOutcome::Run::not_run);
}

TEST_F(Runner, RefusesImpossibleOptions) {
  const auto pc = cases("1-2");
  auto o = options("out");
  o.jobs = -1;
  EXPECT_FALSE(fc::run_cases(pc, o));
  o = options("out");
  o.fsd_sim = dir_ / "c.yaml";  // not executable
  auto r = fc::run_cases(pc, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message().find("is not an executable"), std::string::npos);
  o = options("out");
  o.only = fc::IndexRange{2, 3};
  r = fc::run_cases(pc, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message(), "--only 2..3: the campaign has cases 0..1");
  o.only = fc::IndexRange{1, 9};  // a last chunk that runs past the end: the cases that exist
  r = fc::run_cases(pc, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->selected, 1u);
}

TEST(IndexRange, ParsesOneIndexOrARange) {
  auto r = fc::parse_index_range("3..7");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 3u);
  EXPECT_EQ(r->last, 7u);
  r = fc::parse_index_range("5");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 5u);
  EXPECT_EQ(r->last, 5u);
  for (const char* bad : {"", "7..3", "a..b", "-1..2", "1..", "1.2"}) EXPECT_FALSE(fc::parse_index_range(bad)) << bad;
}

}  // namespace
