// SPDX-License-Identifier: MIT
#include "fsd/campaign/case_result.hpp"

#include <csignal>
#include <cstring>
#include <nlohmann/json.hpp>

#include "atomic_file.hpp"

namespace fsd::campaign {
namespace {

using Json = nlohmann::ordered_json;

std::string last_component(std::string_view key) {
  const auto dot = key.rfind('.');
  return std::string(dot == std::string_view::npos ? key : key.substr(dot + 1));
}

std::string value_text(const Json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_null()) return "";
  return j.dump();  // numbers: shortest text that reads back to the same double
}

void flatten(const Json& j, const std::string& prefix, CaseResult& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "." + std::to_string(i + 1), out);
  } else {
    (is_wall_clock_figure(prefix) ? out.timings : out.figures).push_back({prefix, value_text(j)});
  }
}

Expected<RunRecord> read_record(const std::filesystem::path& dir) {
  auto text = detail::read_text(dir / "result.json");
  if (!text) return text.error();
  return parse_run_record(*text, (dir / "result.json").string());
}

}  // namespace

bool is_wall_clock_figure(std::string_view key) {
  const std::string last = last_component(key);
  return last == "realtime_factor" || last == "wall_s" || last.ends_with("_ms") || last.find("_ms_") != std::string::npos;
}

std::string run_record_json(const RunRecord& r) {
  Json j;
  j["id"] = r.id;
  j["hash"] = r.hash;
  j["exit_code"] = r.exit_code;
  j["signal"] = r.signal;
  j["wall_s"] = r.wall_s;
  return j.dump(1) + "\n";
}

Expected<RunRecord> parse_run_record(const std::string& json, const std::string& source) {
  try {
    const Json j = Json::parse(json);
    return RunRecord{j.at("id").get<std::string>(), j.at("hash").get<std::string>(), j.at("exit_code").get<int>(),
                     j.at("signal").get<int>(), j.at("wall_s").get<double>()};
  } catch (const Json::exception& e) {
    return Status(StatusCode::parse_error, source + ": " + e.what());
  }
}

Expected<CaseResult> parse_summary(const std::string& json, const std::string& source) {
  try {
    const Json j = Json::parse(json);
    CaseResult r;
    CaseOutcome& o = r.outcome;
    o.run = CaseOutcome::Run::ran;
    o.finished = j.at("finished").get<bool>();
    if (j.contains("dnf_reason")) o.dnf_reason = j["dnf_reason"].get<std::string>();
    o.doo = j.at("doo_total").get<int>();
    o.off_course = j.at("off_course_total").get<int>();
    for (const auto& lap : j.at("laps")) o.lap_ratios.push_back(lap.at("ratio").get<double>());
    if (j.contains("stack")) o.mpc_restarts = j["stack"].at("mpc_restarts").get<int>();
    if (j.contains("slam") && j["slam"].contains("map_rmse_m") && j["slam"]["map_rmse_m"].is_number())
      o.map_rmse_m = j["slam"]["map_rmse_m"].get<double>();
    flatten(j, "", r);
    return r;
  } catch (const Json::exception& e) {
    return Status(StatusCode::parse_error, source + ": " + e.what());
  }
}

CaseResult load_case_result(const std::filesystem::path& dir, const std::string& hash) {
  CaseResult r;
  auto rec = read_record(dir);
  if (!rec || rec->hash != hash) return r;  // not run (or run with other inputs)
  auto fail = [&](std::string why) {
    r.outcome.run = CaseOutcome::Run::error;
    r.outcome.error = std::move(why);
  };
  const std::string said = detail::last_line_of(dir / "stderr.txt");
  if (rec->signal != 0) {
    fail("fsd-sim ended by signal " + std::to_string(rec->signal) + " (" + strsignal(rec->signal) + ")" +
         (said.empty() ? "" : ": " + said));
  } else if (rec->exit_code != 0 && rec->exit_code != 1) {
    fail("fsd-sim exit " + std::to_string(rec->exit_code) + (said.empty() ? "" : ": " + said));
  } else if (auto text = detail::read_text(dir / "summary.json"); !text) {
    fail("fsd-sim exit " + std::to_string(rec->exit_code) + " without summary.json");
  } else if (auto s = parse_summary(*text, (dir / "summary.json").string()); !s) {
    fail(s.error().message());
  } else {
    r = std::move(*s);
  }
  r.timings.insert(r.timings.begin(), Figure{"wall_s", Json(rec->wall_s).dump()});
  return r;
}

bool has_result(const std::filesystem::path& dir, const std::string& hash) {
  auto rec = read_record(dir);
  if (!rec || rec->hash != hash) return false;
  if (rec->signal == 0 && (rec->exit_code == 0 || rec->exit_code == 1))
    return std::filesystem::is_regular_file(dir / "summary.json");
  return true;
}

}  // namespace fsd::campaign
