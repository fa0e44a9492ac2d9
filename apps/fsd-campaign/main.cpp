// SPDX-License-Identifier: MIT
// fsd-campaign: many closed-loop fsd-sim runs from one campaign file, on all local cores
// or as a Slurm job array, merged into one results table (docs/campaigns.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "campaign_plot.hpp"
#include "cli.hpp"
#include "fsd/campaign/campaign_file.hpp"
#include "fsd/campaign/case_hash.hpp"
#include "fsd/campaign/report.hpp"
#include "fsd/campaign/runner.hpp"
#include "fsd/campaign/slurm.hpp"

namespace {

namespace fs = std::filesystem;
namespace fc = fsd::campaign;

constexpr int kExitOk = 0, kExitFailed = 1, kExitBadInput = 2,
              kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

int bad_input(const std::string& why) {
  std::cerr << "fsd-campaign: " << why << "\n";
  return kExitBadInput;
}

fs::path self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : p;
}

/// The simulator: --fsd-sim, $FSD_SIM, beside this program (installed), the build tree's
/// apps/fsd-sim/, then PATH.
fsd::Expected<fs::path> find_fsd_sim(const std::string& given) {
  auto executable = [](const fs::path& p) { return !p.empty() && ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); };
  if (!given.empty()) {
    if (executable(given)) return fs::absolute(given);
    return fsd::Status(fsd::StatusCode::not_found, "--fsd-sim: '" + given + "' is not an executable");
  }
  if (const char* env = std::getenv("FSD_SIM"); env && *env) {
    if (executable(env)) return fs::absolute(env);
    return fsd::Status(fsd::StatusCode::not_found, std::string("$FSD_SIM: '") + env + "' is not an executable");
  }
  const fs::path here = self_exe().parent_path();
  for (const fs::path& p : {here / "fsd-sim", here / ".." / "fsd-sim" / "fsd-sim"})
    if (executable(p)) return p.lexically_normal();
  if (const char* path = std::getenv("PATH"))
    for (std::string_view rest = path; !rest.empty();) {
      const auto colon = rest.find(':');
      const fs::path p = fs::path(std::string(rest.substr(0, colon))) / "fsd-sim";
      if (executable(p)) return fs::absolute(p);
      rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    }
  return fsd::Status(fsd::StatusCode::not_found, "cannot find fsd-sim (give --fsd-sim PATH or set $FSD_SIM)");
}

struct Loaded {
  fc::CampaignSpec spec;
  std::vector<fc::PreparedCase> cases;
  fs::path fsd_sim;
};

/// The campaign file read, its cases expanded and hashed: every check before any case runs.
fsd::Expected<Loaded> load(const std::string& file, const std::string& fsd_sim) {
  auto spec = fc::load_campaign(file);
  if (!spec) return spec.error();
  auto cases = fc::expand_cases(*spec);
  if (!cases) return cases.error();
  auto sim = find_fsd_sim(fsd_sim);
  if (!sim) return sim.error();
  auto sim_hash = fc::file_hash(*sim);
  if (!sim_hash) return sim_hash.error();
  auto prepared = fc::prepare_cases(*cases, *sim_hash);
  if (!prepared) return prepared.error();
  return Loaded{std::move(*spec), std::move(*prepared), *sim};
}

void install_signal_handlers() {
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
}

struct RunArgs {
  std::string file, out, only, fsd_sim;
  int jobs = 0;
};

int run_command(const RunArgs& a) {
  auto loaded = load(a.file, a.fsd_sim);
  if (!loaded) return bad_input(loaded.error().message());
  if (const std::string why = fsd::app::prepare_output_dir(a.out); !why.empty()) return bad_input(why);
  if (auto st = fc::write_manifest(fc::make_manifest(loaded->spec, loaded->cases), a.out); !st.ok()) return bad_input(st.message());
  fc::RunnerOptions o;
  o.jobs = a.jobs;
  o.fsd_sim = loaded->fsd_sim;
  o.out_dir = fs::absolute(a.out).lexically_normal();  // command.txt holds paths that work from anywhere
  o.stop = &g_stop;
  if (!a.only.empty()) {
    auto r = fc::parse_index_range(a.only);
    if (!r) return bad_input(r.error().message());
    o.only = *r;
  }
  const bool tty = isatty(fileno(stderr));
  std::size_t last_done = static_cast<std::size_t>(-1);
  auto progress = [&](const fc::Progress& p) {
    if (tty) std::fprintf(stderr, "\r%s\033[K", fc::progress_line(p).c_str());
    else if (p.done != last_done) std::fprintf(stderr, "fsd-campaign: %s\n", fc::progress_line(p, 20).c_str());
    last_done = p.done;
  };
  install_signal_handlers();
  auto sum = fc::run_cases(loaded->cases, o, progress);
  if (tty) std::fprintf(stderr, "\n");
  if (!sum) return bad_input(sum.error().message());
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("fsd-campaign: %zu of %zu cases run in %s (%.0f cases/hour at -j %d), %zu done before\n", sum->ran,
              sum->selected, fc::format_duration(sum->wall_s).c_str(), sum->wall_s > 0 ? 3600.0 * sum->ran / sum->wall_s : 0.0,
              jobs, sum->skipped);
  if (sum->refused > 0)
    return bad_input("fsd-sim refused " + std::to_string(sum->refused) + " case(s), no more started: " + sum->first_refusal);
  if (sum->stopped) {
    std::fprintf(stderr, "fsd-campaign: interrupted; run the same command again to resume\n");
    return kExitInterrupted;
  }
  std::printf("next: fsd-campaign report %s\n", a.out.c_str());
  return kExitOk;
}

int report_command(const std::string& dir) {
  auto m = fc::read_manifest(dir);
  if (!m) return bad_input(m.error().message());
  const auto rows = fc::load_rows(*m, dir);
  const auto agg = fc::aggregate(*m, rows);
  const fs::path out(dir);
  if (const std::string why = fsd::app::prepare_output_dir(out); !why.empty()) return bad_input(why);
  const std::pair<const char*, std::string> files[] = {{"results.csv", fc::results_csv(*m, rows)},
                                                       {"timings.csv", fc::timings_csv(rows)},
                                                       {"results.md", fc::results_md(*m, rows, agg)}};
  for (const auto& [name, text] : files)
    if (const std::string why = fsd::app::write_text_file(out / name, text); !why.empty()) return bad_input(why);
  if (!fsd::app::write_campaign_png(*m, rows, agg, out / "campaign.png"))
    return bad_input("cannot write " + (out / "campaign.png").string());
  std::printf("%s: %d of %d cases passed (%.1f %%), %d failed, %d fsd-sim errors, %d not run\n", m->name.c_str(), agg.passed,
              agg.cases, agg.cases ? 100.0 * agg.passed / agg.cases : 0.0, agg.cases - agg.passed - agg.errors - agg.not_run,
              agg.errors, agg.not_run);
  for (const auto& r : agg.reasons) std::printf("  %4d  %s\n", r.cases, r.reason.c_str());
  std::printf("report: %s, %s, %s, %s\n", (out / "results.md").c_str(), (out / "results.csv").c_str(),
              (out / "timings.csv").c_str(), (out / "campaign.png").c_str());
  return agg.passed == agg.cases ? kExitOk : kExitFailed;
}

struct SlurmArgs {
  std::string file, out, fsd_sim, sbatch = "sbatch";
  fc::SlurmOptions options;
  bool wait = false, dry_run = false;
};

int slurm_command(const SlurmArgs& a) {
  if (std::string why; !a.options.valid(&why)) return bad_input(why);
  auto loaded = load(a.file, a.fsd_sim);
  if (!loaded) return bad_input(loaded.error().message());
  const fs::path out = fs::absolute(a.out).lexically_normal();
  if (const std::string why = fsd::app::prepare_output_dir(out / "slurm"); !why.empty()) return bad_input(why);
  if (auto st = fc::write_manifest(fc::make_manifest(loaded->spec, loaded->cases), out); !st.ok()) return bad_input(st.message());
  const fc::SlurmPaths paths{self_exe(), loaded->spec.file, out, loaded->fsd_sim};
  const fs::path script = out / "slurm" / "campaign.sbatch";
  const std::string text = fc::slurm_script(a.options, loaded->cases.size(), paths);
  if (const std::string why = fsd::app::write_text_file(script, text); !why.empty()) return bad_input(why);
  std::printf("fsd-campaign: %zu cases in %zu array tasks: %s\n", loaded->cases.size(),
              fc::chunk_count(loaded->cases.size(), a.options.chunk), script.c_str());
  if (a.dry_run) return kExitOk;
  const std::string cmd = fc::shell_quote(a.sbatch) + " --parsable" + (a.wait ? " --wait " : " ") + fc::shell_quote(script.string());
  std::printf("fsd-campaign: %s (sbatch prints the job id)\n", cmd.c_str());
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return bad_input("sbatch failed (" + cmd + ", status " + std::to_string(rc) + ")");
  std::printf("%s; then: fsd-campaign report %s\n", a.wait ? "job done" : "submitted (job id above)", out.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-campaign: closed-loop fsd-sim campaigns on all local cores or on a Slurm cluster", "fsd-campaign"};
  fsd::app::configure(app);
  RunArgs run;
  auto* r = app.add_subcommand("run", "run every case (resumable: cases with a result are skipped)");
  r->add_option("file", run.file, "campaign file (YAML)")->required();
  r->add_option("--out", run.out, "output folder")->required();
  r->add_option("-j,--jobs", run.jobs, "parallel fsd-sim processes (default: all cores)")->check(fsd::app::integer_in(1, 4096));
  r->add_option("--only", run.only, "only cases I..J (indices, as in DIR/campaign.json)");
  r->add_option("--fsd-sim", run.fsd_sim, "the fsd-sim executable (default: beside fsd-campaign, $FSD_SIM, PATH)");
  std::string report_dir;
  auto* rep = app.add_subcommand("report", "results.csv, timings.csv, results.md, campaign.png; exit 1 if a case fails");
  rep->add_option("dir", report_dir, "the campaign's output folder")->required();
  SlurmArgs sl;
  auto* s = app.add_subcommand("slurm", "write a Slurm job array for the campaign and submit it with sbatch");
  s->add_option("file", sl.file, "campaign file (YAML)")->required();
  s->add_option("--out", sl.out, "output folder, shared by every node")->required();
  s->add_option("--partition", sl.options.partition, "Slurm partition (default: the cluster's)");
  s->add_option("--chunk", sl.options.chunk, "cases per array task (default 10)")->check(fsd::app::integer_in(1, 1000000));
  s->add_option("--cpus", sl.options.cpus_per_task, "CPUs per array task, its -j (default 1)")->check(fsd::app::integer_in(1, 1024));
  s->add_option("--time", sl.options.time_limit_min, "time limit per array task [min] (default: the partition's)");
  s->add_option("--job-name", sl.options.job_name, "Slurm job name");
  s->add_option("--fsd-sim", sl.fsd_sim, "the fsd-sim executable, as the nodes see it");
  s->add_option("--sbatch", sl.sbatch, "the sbatch program (default: sbatch on PATH)");
  s->add_flag("--wait", sl.wait, "wait until every array task has ended (sbatch --wait)");
  s->add_flag("--dry-run", sl.dry_run, "write the script, do not submit it");
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  if (r->parsed()) return run_command(run);
  if (rep->parsed()) return report_command(report_dir);
  return slurm_command(sl);
}
