// SPDX-License-Identifier: MIT
#include "fsd/campaign/report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>

#include "fsd/campaign/runner.hpp"

namespace fsd::campaign {
namespace {

std::string status_of(const ReportRow& r) {
  switch (r.result.outcome.run) {
    case CaseOutcome::Run::not_run: return "not run";
    case CaseOutcome::Run::error: return "error";
    case CaseOutcome::Run::ran: return r.verdict.passed ? "pass" : "fail";
  }
  return "";
}

std::string failures_text(const Verdict& v) {
  std::string s;
  for (const auto& f : v.failures) s += (s.empty() ? "" : "; ") + f.reason + (f.detail.empty() ? "" : " (" + f.detail + ")");
  return s;
}

/// Keys of every row in one order: a key new to the list goes right after the key that
/// precedes it in its row, so lap 10's figures follow lap 9's even when row 1 had 2 laps.
std::vector<std::string> merged_keys(const std::vector<std::vector<Figure>>& rows) {
  std::vector<std::string> keys;
  for (const auto& figures : rows) {
    auto at = keys.begin();
    for (const auto& f : figures) {
      auto found = std::find(keys.begin(), keys.end(), f.key);
      if (found == keys.end()) found = keys.insert(at, f.key);
      at = found + 1;
    }
  }
  return keys;
}

std::string table_csv(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& cells) {
  std::string out;
  for (std::size_t i = 0; i < head.size(); ++i) out += (i ? "," : "") + csv_field(head[i]);
  out += "\n";
  for (const auto& row : cells) {
    for (std::size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + csv_field(row[i]);
    out += "\n";
  }
  return out;
}

std::string value_of(const std::vector<Figure>& figures, const std::string& key) {
  for (const auto& f : figures)
    if (f.key == key) return f.value;
  return "";
}

std::string pct(int n, int of) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", of ? 100.0 * n / of : 0.0);
  return buf;
}

std::string num(double v, const char* f = "%.3f") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string criteria_text(const Criteria& c) {
  std::string s = c.finished ? "finished" : "";
  auto add = [&](const std::string& t) { s += (s.empty() ? "" : ", ") + t; };
  if (c.max_doo) add("DOO <= " + std::to_string(*c.max_doo));
  if (c.max_off_course) add("off-course <= " + std::to_string(*c.max_off_course));
  if (c.max_lap1_ratio) add("lap 1 <= " + num(*c.max_lap1_ratio) + " x QSS");
  if (c.max_lap_ratio) add("laps 2-n <= " + num(*c.max_lap_ratio) + " x QSS");
  if (c.max_mpc_restarts) add("MPC restarts <= " + std::to_string(*c.max_mpc_restarts));
  if (c.max_map_rmse_m) add("map RMSE <= " + num(*c.max_map_rmse_m) + " m");
  return s.empty() ? "none" : s;
}

std::string group_tables(const Aggregate& a) {
  std::string md;
  std::string dim;
  for (const auto& g : a.groups) {
    if (g.dimension != dim) {
      dim = g.dimension;
      md += "\n## Pass rate per " + dim + "\n\n| " + dim + " | cases | passed | rate |\n|---|---|---|---|\n";
    }
    md += "| " + g.value + " | " + std::to_string(g.cases) + " | " + std::to_string(g.passed) + " | " + pct(g.passed, g.cases) + " |\n";
  }
  return md;
}

std::string worst_table(const std::vector<ReportRow>& rows, const Aggregate& a) {
  if (a.worst.empty()) return "";
  std::string md = "\n## Worst cases\n\n| # | case | status | failures | DOO | lap 1 | laps 2-n max | report |\n"
                   "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < a.worst.size(); ++k) {
    const ReportRow& r = rows[a.worst[k]];
    const CaseOutcome& o = r.result.outcome;
    const std::string dir = "cases/" + r.params.id;
    const bool ran = o.run == CaseOutcome::Run::ran;
    md += "| " + std::to_string(k + 1) + " | [" + r.params.id + "](" + dir + "/summary.json) | " + status_of(r) + " | " +
          failures_text(r.verdict) + " | " + (ran ? std::to_string(o.doo) : "") + " | " +
          (ran && !o.lap_ratios.empty() ? num(o.lap_ratios[0]) : "") + " | " +
          (ran && o.lap_ratios.size() > 1 ? num(max_racing_ratio(o)) : "") + " | " +
          (ran ? "[report.png](" + dir + "/report.png)" : "[stderr](" + dir + "/stderr.txt)") + " |\n";
  }
  return md;
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<ReportRow> load_rows(const Manifest& m, const std::filesystem::path& out_dir) {
  std::vector<ReportRow> rows;
  for (const auto& c : m.cases) {
    ReportRow r{c, load_case_result(case_dir(out_dir, c.id), c.hash), {}};
    r.verdict = evaluate(m.criteria, r.result.outcome);
    rows.push_back(std::move(r));
  }
  return rows;
}

double badness(const ReportRow& row) {
  const CaseOutcome& o = row.result.outcome;
  if (o.run == CaseOutcome::Run::not_run) return -1.0;
  // Ranks: an error, then a DNF, then each broken criterion, then each cone or excursion;
  // the slowest lap (ratio / 10 < 1 for ratios below 10) breaks ties.
  double b = 1e3 * static_cast<double>(row.verdict.failures.size());
  if (o.run == CaseOutcome::Run::error) b += 1e6;
  else if (!o.finished) b += 1e5;
  b += o.doo + o.off_course;
  if (!o.lap_ratios.empty()) b += std::min(*std::max_element(o.lap_ratios.begin(), o.lap_ratios.end()), 9.99) / 10.0;
  return b;
}

Aggregate aggregate(const Manifest& m, const std::vector<ReportRow>& rows, std::size_t worst_count) {
  Aggregate a;
  std::map<std::string, int> reasons;
  for (const auto& r : rows) {
    ++a.cases;
    a.passed += r.verdict.passed ? 1 : 0;
    a.not_run += r.result.outcome.run == CaseOutcome::Run::not_run ? 1 : 0;
    a.errors += r.result.outcome.run == CaseOutcome::Run::error ? 1 : 0;
    std::vector<std::string> seen;
    for (const auto& f : r.verdict.failures)
      if (std::find(seen.begin(), seen.end(), f.reason) == seen.end()) {
        seen.push_back(f.reason);
        ++reasons[f.reason];
      }
  }
  auto group = [&](const std::string& dim, auto value_of_row) {
    const std::size_t first = a.groups.size();
    for (const auto& r : rows) {
      const std::string v = value_of_row(r);
      auto it = std::find_if(a.groups.begin() + static_cast<long>(first), a.groups.end(),
                             [&](const GroupRate& g) { return g.value == v; });
      if (it == a.groups.end()) it = a.groups.insert(a.groups.end(), GroupRate{dim, v, 0, 0});
      ++it->cases;
      it->passed += r.verdict.passed ? 1 : 0;
    }
  };
  group("layout", [](const ReportRow& r) { return r.params.layout; });
  group("mission", [](const ReportRow& r) { return r.params.mission; });
  if (std::any_of(rows.begin(), rows.end(), [](const ReportRow& r) { return !r.params.profile.empty(); }))
    group("profile", [](const ReportRow& r) { return r.params.profile; });
  for (std::size_t k = 0; k < m.sweep_keys.size(); ++k)
    group(m.sweep_keys[k], [k](const ReportRow& r) { return k < r.params.sweep_values.size() ? r.params.sweep_values[k].value : ""; });
  for (const auto& [reason, n] : reasons) a.reasons.push_back({reason, n});
  std::stable_sort(a.reasons.begin(), a.reasons.end(), [](const ReasonCount& x, const ReasonCount& y) { return x.cases > y.cases; });
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::erase_if(order, [&](std::size_t i) { return rows[i].result.outcome.run == CaseOutcome::Run::not_run; });
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return badness(rows[x]) > badness(rows[y]); });
  order.resize(std::min(order.size(), worst_count));
  a.worst = order;
  return a;
}

std::string results_csv(const Manifest& m, const std::vector<ReportRow>& rows) {
  std::vector<std::vector<Figure>> figures;
  for (const auto& r : rows) figures.push_back(r.result.figures);
  const std::vector<std::string> keys = merged_keys(figures);
  std::vector<std::string> head{"index", "id", "layout", "mission", "seed", "seed_offset", "profile"};
  head.insert(head.end(), m.sweep_keys.begin(), m.sweep_keys.end());
  head.insert(head.end(), {"status", "failures"});
  const std::size_t params = head.size();
  // A figure named like a parameter (summary.json's mission, seed) keeps its own column.
  for (const auto& k : keys)
    head.push_back(std::find(head.begin(), head.begin() + static_cast<long>(params), k) != head.begin() + static_cast<long>(params)
                       ? "summary." + k
                       : k);
  std::vector<std::vector<std::string>> cells;
  for (const auto& r : rows) {
    const CaseParams& p = r.params;
    std::vector<std::string> row{std::to_string(p.index), p.id, p.layout, p.mission, std::to_string(p.seed),
                                 p.seed_offset ? std::to_string(*p.seed_offset) : "", p.profile};
    for (const auto& s : p.sweep_values) row.push_back(s.value);
    row.insert(row.end(), {status_of(r), failures_text(r.verdict)});
    for (const auto& k : keys) row.push_back(value_of(r.result.figures, k));
    cells.push_back(std::move(row));
  }
  return table_csv(head, cells);
}

std::string timings_csv(const std::vector<ReportRow>& rows) {
  std::vector<std::vector<Figure>> timings;
  for (const auto& r : rows) timings.push_back(r.result.timings);
  const std::vector<std::string> keys = merged_keys(timings);
  std::vector<std::string> head{"index", "id"};
  head.insert(head.end(), keys.begin(), keys.end());
  std::vector<std::vector<std::string>> cells;
  for (const auto& r : rows) {
    std::vector<std::string> row{std::to_string(r.params.index), r.params.id};
    for (const auto& k : keys) row.push_back(value_of(r.result.timings, k));
    cells.push_back(std::move(row));
  }
  return table_csv(head, cells);
}

std::string results_md(const Manifest& m, const std::vector<ReportRow>& rows, const Aggregate& a) {
  std::string md = "# Campaign " + m.name + "\n\n";
  md += "Campaign file: `" + m.campaign_file.string() + "`. Criteria: " + criteria_text(m.criteria) + ".\n\n";
  md += "**" + std::to_string(a.passed) + " of " + std::to_string(a.cases) + " cases passed (" + pct(a.passed, a.cases) +
        ")**; " + std::to_string(a.cases - a.passed - a.not_run - a.errors) + " failed, " + std::to_string(a.errors) +
        " fsd-sim errors, " + std::to_string(a.not_run) + " not run.\n\n![campaign](campaign.png)\n";
  std::vector<double> lap1, racing;
  for (const auto& r : rows) {
    const auto& o = r.result.outcome;
    if (o.run != CaseOutcome::Run::ran || o.lap_ratios.empty()) continue;
    lap1.push_back(o.lap_ratios[0]);
    if (o.lap_ratios.size() > 1) racing.push_back(max_racing_ratio(o));
  }
  auto range = [](std::vector<double> v, const char* what) -> std::string {
    if (v.empty()) return "";
    std::sort(v.begin(), v.end());
    return std::string("- ") + what + ": " + num(v.front()) + " - " + num(v.back()) + " x (median " + num(v[v.size() / 2]) +
           ", " + std::to_string(v.size()) + " cases)\n";
  };
  if (!lap1.empty()) md += "\n## Lap times / QSS bound\n\n" + range(lap1, "lap 1") + range(racing, "laps 2-n, max per case");
  md += group_tables(a);
  if (!a.reasons.empty()) {
    md += "\n## Failure reasons\n\n| reason | cases |\n|---|---|\n";
    for (const auto& r : a.reasons) md += "| " + r.reason + " | " + std::to_string(r.cases) + " |\n";
  }
  return md + worst_table(rows, a);
}

}  // namespace fsd::campaign
