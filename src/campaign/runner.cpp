// SPDX-License-Identifier: MIT
#include "fsd/campaign/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <thread>

#include "atomic_file.hpp"
#include "fsd/campaign/case_result.hpp"
#include "fsd/campaign/slurm.hpp"
#include "process.hpp"

namespace fsd::campaign {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kKillAfterS = 10.0;  // SIGTERM first; SIGKILL for a case that outlives this

struct Running {
  const PreparedCase* pc = nullptr;
  fs::path tmp;
  Clock::time_point start;
};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Ended by an interruption (Ctrl-C, scancel, kill, OOM killer): not a result of the case.
bool interrupted_by(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGKILL || sig == SIGHUP; }

/// Removes the temporary folders that processes of this machine left behind when they died.
void remove_stale_temps(const fs::path& cases_dir) {
  const std::string tag = detail::process_tag();
  const std::string host = tag.substr(0, tag.rfind('-'));
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(cases_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] != '.') continue;
    for (const char* kind : {".tmp-", ".old-"}) {
      const std::string marker = kind + host + "-";
      const auto at = name.rfind(marker);
      if (at == std::string::npos) continue;
      const long pid = std::strtol(name.c_str() + at + marker.size(), nullptr, 10);
      if (pid > 0 && !detail::process_alive(static_cast<pid_t>(pid))) fs::remove_all(e.path(), ec);
    }
  }
}

Expected<pid_t> start_case(const PreparedCase& pc, const RunnerOptions& o, const fs::path& tmp) {
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Status(StatusCode::unavailable, "cannot create " + tmp.string() + ": " + ec.message());
  if (pc.derived_profile)
    if (Status st = detail::write_atomically(tmp / "profile.yaml", *pc.derived_profile); !st.ok()) return st;
  std::string command = shell_quote(o.fsd_sim.string());
  for (const auto& a : fsd_sim_args(pc, case_dir(o.out_dir, pc.c.id))) command += " " + shell_quote(a);
  if (Status st = detail::write_atomically(tmp / "command.txt", command + "\n"); !st.ok()) return st;
  return detail::spawn(o.fsd_sim, fsd_sim_args(pc, tmp), tmp / "stdout.txt", tmp / "stderr.txt");
}

/// Records the run and moves its folder into place (a previous result of the case aside first).
Status commit_case(const Running& r, const detail::Ended& e, const fs::path& out_dir) {
  const RunRecord rec{r.pc->c.id, r.pc->hash, e.exit_code, e.signal, seconds_since(r.start)};
  if (Status st = detail::write_atomically(r.tmp / "result.json", run_record_json(rec)); !st.ok()) return st;
  const fs::path final_dir = case_dir(out_dir, r.pc->c.id);
  const fs::path old = out_dir / "cases" / ("." + r.pc->c.id + ".old-" + detail::process_tag());
  std::error_code ec;
  if (fs::exists(final_dir, ec)) {
    fs::remove_all(old, ec);
    fs::rename(final_dir, old, ec);
    if (ec) return Status(StatusCode::unavailable, "cannot move the old " + final_dir.string() + " aside: " + ec.message());
  }
  fs::rename(r.tmp, final_dir, ec);
  if (ec) return Status(StatusCode::unavailable, "cannot move " + r.tmp.string() + " into place: " + ec.message());
  fs::remove_all(old, ec);
  return {};
}

}  // namespace

Expected<IndexRange> parse_index_range(const std::string& text) {
  const auto dots = text.find("..");
  auto number = [](const std::string& s, std::size_t& out) {
    char* end = nullptr;
    if (s.empty() || s[0] == '-') return false;
    out = std::strtoull(s.c_str(), &end, 10);
    return *end == '\0';
  };
  IndexRange r;
  const bool ok = dots == std::string::npos ? number(text, r.first) && (r.last = r.first, true)
                                            : number(text.substr(0, dots), r.first) && number(text.substr(dots + 2), r.last);
  if (!ok || r.first > r.last)
    return Status(StatusCode::invalid_argument, "--only: expected I..J (case indices, I <= J) or I, got '" + text + "'");
  return r;
}

bool RunnerOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (jobs < 0 || jobs > 4096) return fail("jobs must be in [0, 4096] (0: all cores)");
  if (fsd_sim.empty() || ::access(fsd_sim.c_str(), X_OK) != 0) return fail("fsd-sim '" + fsd_sim.string() + "' is not an executable");
  if (out_dir.empty()) return fail("no output folder");
  if (!(progress_interval_s > 0.0)) return fail("progress_interval_s must be > 0 s");
  return true;
}

fs::path case_dir(const fs::path& out_dir, const std::string& id) { return out_dir / "cases" / id; }

namespace {

/// One run of the selected cases: starts them up to the job limit, commits each as it ends.
class CaseScheduler {
 public:
  CaseScheduler(const RunnerOptions& o, std::vector<const PreparedCase*> pending, RunnerSummary& sum,
                const std::function<void(const Progress&)>& on_progress)
      : o_(o), pending_(std::move(pending)), sum_(sum), on_progress_(on_progress) {
    jobs_ = o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : std::max(1u, std::thread::hardware_concurrency());
    progress_ = Progress{sum.selected, sum.skipped, 0, 0, 0, 0.0};
  }

  Status run() {
    changed_ = true;
    while (true) {
      check_stop();
      fill();
      if (changed_ || seconds_since(last_report_) >= o_.progress_interval_s) report();
      changed_ = false;
      if (running_.empty() && (stopping_ || sum_.refused > 0 || !failure_.ok() || next_ >= pending_.size())) break;
      if (auto e = detail::reap_one()) ended(*e);
      else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    sum_.wall_s = seconds_since(t0_);
    sum_.stopped = stopping_ && sum_.skipped + sum_.ran < sum_.selected;
    return failure_;
  }

 private:
  void report() {
    progress_.running = running_.size();
    progress_.elapsed_s = seconds_since(t0_);
    if (on_progress_) on_progress_(progress_);
    last_report_ = Clock::now();
  }

  void check_stop() {
    if (!stopping_ && o_.stop && o_.stop->load()) {
      stopping_ = true;
      stop_time_ = Clock::now();
      for (const auto& [pid, r] : running_) ::kill(pid, SIGTERM);
    }
    if (stopping_ && seconds_since(stop_time_) > kKillAfterS)
      for (const auto& [pid, r] : running_) ::kill(pid, SIGKILL);
  }

  void fill() {
    while (!stopping_ && sum_.refused == 0 && failure_.ok() && next_ < pending_.size() && running_.size() < jobs_) {
      const PreparedCase& pc = *pending_[next_++];
      const fs::path tmp = o_.out_dir / "cases" / ("." + pc.c.id + ".tmp-" + detail::process_tag());
      auto pid = start_case(pc, o_, tmp);
      if (!pid) failure_ = pid.error();
      else running_[*pid] = {&pc, tmp, Clock::now()};
    }
  }

  void ended(const detail::Ended& e) {
    auto it = running_.find(e.pid);
    if (it == running_.end()) return;
    const Running r = it->second;
    running_.erase(it);
    std::error_code ec;
    if (stopping_ || (e.signal != 0 && interrupted_by(e.signal))) {
      fs::remove_all(r.tmp, ec);  // not a result: the case runs again next time
      return;
    }
    if (Status st = commit_case(r, e, o_.out_dir); !st.ok()) {
      failure_ = st;
      return;
    }
    ++sum_.ran;
    ++progress_.done;
    if (e.exit_code != 0 || e.signal != 0) ++progress_.failed;
    if (e.signal == 0 && e.exit_code == 2 && sum_.refused++ == 0)
      sum_.first_refusal = r.pc->c.id + ": " + detail::last_line_of(case_dir(o_.out_dir, r.pc->c.id) / "stderr.txt");
    changed_ = true;  // reported once the freed job slot is filled again
  }

  const RunnerOptions& o_;
  std::vector<const PreparedCase*> pending_;
  RunnerSummary& sum_;
  const std::function<void(const Progress&)>& on_progress_;
  std::size_t jobs_ = 1, next_ = 0;
  Progress progress_;
  std::map<pid_t, Running> running_;
  bool stopping_ = false, changed_ = false;
  Clock::time_point t0_ = Clock::now(), stop_time_{}, last_report_{};
  Status failure_;
};

}  // namespace

Expected<RunnerSummary> run_cases(const std::vector<PreparedCase>& cases, const RunnerOptions& o,
                                  const std::function<void(const Progress&)>& on_progress) {
  if (std::string why; !o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  // A range may run past the last case (a scheduler's last chunk), not start beyond it.
  if (o.only && o.only->first >= cases.size())
    return Status(StatusCode::out_of_range, "--only " + std::to_string(o.only->first) + ".." + std::to_string(o.only->last) +
                                                ": the campaign has cases 0.." + std::to_string(cases.size() - 1));
  std::error_code ec;
  fs::create_directories(o.out_dir / "cases", ec);
  if (ec) return Status(StatusCode::unavailable, "cannot create " + (o.out_dir / "cases").string() + ": " + ec.message());
  remove_stale_temps(o.out_dir / "cases");
  RunnerSummary sum;
  std::vector<const PreparedCase*> pending;
  for (const auto& pc : cases) {
    if (o.only && (pc.c.index < o.only->first || pc.c.index > o.only->last)) continue;
    ++sum.selected;
    if (has_result(case_dir(o.out_dir, pc.c.id), pc.hash)) ++sum.skipped;
    else pending.push_back(&pc);
  }
  CaseScheduler scheduler(o, std::move(pending), sum, on_progress);
  if (Status st = scheduler.run(); !st.ok()) return st;
  return sum;
}

}  // namespace fsd::campaign
