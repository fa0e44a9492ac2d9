// SPDX-License-Identifier: MIT
#pragma once
// The campaign's results: the table of every case (results.csv), the wall-clock figures
// (timings.csv), pass rates per layout / mission / profile / swept value, the failure
// reasons by count and the worst cases (results.md).
#include <cstddef>
#include <string>
#include <vector>

#include "fsd/campaign/case_result.hpp"
#include "fsd/campaign/criteria.hpp"
#include "fsd/campaign/manifest.hpp"

namespace fsd::campaign {

struct ReportRow {
  CaseParams params;
  CaseResult result;
  Verdict verdict;
};

/// Pass rate of the cases that share one value of one dimension.
struct GroupRate {
  std::string dimension;  ///< "layout", "mission", "profile" or a sweep key
  std::string value;
  int cases = 0;
  int passed = 0;
};

struct ReasonCount {
  std::string reason;
  int cases = 0;  ///< cases that fail for this reason (a case may count under several)
};

struct Aggregate {
  int cases = 0;
  int passed = 0;
  int not_run = 0;
  int errors = 0;                     ///< fsd-sim refused or crashed
  std::vector<GroupRate> groups;      ///< dimension order, then first appearance
  std::vector<ReasonCount> reasons;   ///< most frequent first, then by name
  std::vector<std::size_t> worst;     ///< row indices, worst first
};

/// Rows of every manifest case, judged by the manifest's criteria.
std::vector<ReportRow> load_rows(const Manifest& m, const std::filesystem::path& out_dir);

/// The aggregate; `worst_count` limits the worst-case list.
Aggregate aggregate(const Manifest& m, const std::vector<ReportRow>& rows, std::size_t worst_count = 10);

/// How bad a row is, for the worst-case order: larger is worse (an fsd-sim error, then a
/// DNF, then more broken criteria, then more cones and excursions, then the slowest lap);
/// -1 for a case that has not run.
double badness(const ReportRow& row);

std::string results_csv(const Manifest& m, const std::vector<ReportRow>& rows);
std::string timings_csv(const std::vector<ReportRow>& rows);
std::string results_md(const Manifest& m, const std::vector<ReportRow>& rows, const Aggregate& a);

/// A CSV field, quoted when it holds a comma, quote or line break.
std::string csv_field(const std::string& s);

}  // namespace fsd::campaign
