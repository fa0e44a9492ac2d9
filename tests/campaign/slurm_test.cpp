// SPDX-License-Identifier: MIT
#include "fsd/campaign/slurm.hpp"

#include <gtest/gtest.h>

#include "fsd/campaign/progress.hpp"

namespace {

namespace fc = fsd::campaign;

TEST(Slurm, OneArrayTaskPerChunk) {
  EXPECT_EQ(fc::chunk_count(0, 10), 0u);
  EXPECT_EQ(fc::chunk_count(1, 10), 1u);
  EXPECT_EQ(fc::chunk_count(10, 10), 1u);
  EXPECT_EQ(fc::chunk_count(11, 10), 2u);
  EXPECT_EQ(fc::chunk_count(230, 4), 58u);
}

TEST(Slurm, TheScriptRunsEachChunkIntoTheSharedFolder) {
  fc::SlurmOptions o;
  o.partition = "batch";
  o.chunk = 4;
  o.cpus_per_task = 2;
  o.time_limit_min = 30;
  const std::string s = fc::slurm_script(o, 10, {"/opt/fsd/bin/fsd-campaign", "/home/t/c.yaml", "/shared/out", "/opt/fsd/bin/fsd-sim"});
  for (const char* line : {"#!/bin/bash\n", "#SBATCH --array=0-2\n", "#SBATCH --partition=batch\n", "#SBATCH --cpus-per-task=2\n",
                           "#SBATCH --time=30\n", "#SBATCH --output=/shared/out/slurm/task-%A_%a.log\n",
                           "first=$(( SLURM_ARRAY_TASK_ID * chunk ))\n", "chunk=4\n", "cases=10\n",
                           "exec /opt/fsd/bin/fsd-campaign run /home/t/c.yaml --out /shared/out --only \"$first..$last\" -j "
                           "\"${SLURM_CPUS_PER_TASK:-1}\" --fsd-sim /opt/fsd/bin/fsd-sim\n"})
    EXPECT_NE(s.find(line), std::string::npos) << line << "\nnot in:\n" << s;
  // Task 2 runs cases 8..9: the last chunk is clipped to the case count.
  EXPECT_NE(s.find("if [ \"$last\" -ge \"$cases\" ]; then last=$(( cases - 1 )); fi"), std::string::npos);
  EXPECT_EQ(fc::slurm_script(fc::SlurmOptions{}, 3, {"a", "b", "c", "d"}).find("--partition"), std::string::npos);
}

TEST(Slurm, OptionsAreChecked) {
  fc::SlurmOptions o;
  std::string why;
  EXPECT_TRUE(o.valid(&why));
  o.chunk = 0;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "chunk must be at least 1 case per array task");
  o = {};
  o.partition = "a b; rm -rf /";
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "partition: letters, digits and _ - . , only");
}

TEST(Slurm, ShellQuotingSurvivesQuotes) {
  EXPECT_EQ(fc::shell_quote("/plain/path-1.yaml"), "/plain/path-1.yaml");
  EXPECT_EQ(fc::shell_quote(""), "''");
  EXPECT_EQ(fc::shell_quote("two words"), "'two words'");
  EXPECT_EQ(fc::shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(fc::shell_quote("it's"), "'it'\\''s'");
}

TEST(Progress, TheEtaIsTheRateOfThisRun) {
  fc::Progress p{100, 20, 10, 1, 2, 50.0};  // 10 done in 50 s, 70 left
  EXPECT_DOUBLE_EQ(fc::eta_s(p), 350.0);
  p.done = 0;
  EXPECT_LT(fc::eta_s(p), 0.0);
  EXPECT_EQ(fc::format_duration(12.4), "12s");
  EXPECT_EQ(fc::format_duration(245), "4m05s");
  EXPECT_EQ(fc::format_duration(3725), "1h02m");
  EXPECT_EQ(fc::format_duration(-1), "--");
}

TEST(Progress, TheLineShowsTheBarCountsAndEta) {
  const fc::Progress p{10, 2, 3, 1, 2, 30.0};
  EXPECT_EQ(fc::progress_line(p, 10), "[#####.....] 5/10 (2 done before)  2 running  1 DNF/error  elapsed 30s  ETA 50s");
}

}  // namespace
