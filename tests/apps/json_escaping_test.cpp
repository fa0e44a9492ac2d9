// SPDX-License-Identifier: MIT
// The apps' JSON escapes every string: fsd-track info --json on a track file whose name
// holds a quote, a backslash, a newline and a control character prints a document that
// nlohmann-json parses back to that very name.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "source_dir.hpp"

namespace {
namespace fs = std::filesystem;

// Runs `exe` with `args` (no shell: the arguments reach it byte for byte), returns its
// stdout and sets *rc to its exit code.
std::string run(const std::string& exe, const std::vector<std::string>& args, int* rc) {
  int out[2];
  if (pipe(out) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  close(out[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  close(out[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return text;
}

TEST(AppJson, TrackNameWithQuoteBackslashNewlineAndControlCharacterReadsBack) {
  const std::string stem = "odd \"name\" \\ with\nnewline\x01 and tab\t";
  const fs::path dir = fs::temp_directory_path() / ("fsd_json_escaping_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path track = dir / (stem + ".csv");
  fs::copy_file(fs::path(fsd::testing::source_dir()) / "data/tracks/eufs_sim/comp_2021.csv", track,
                fs::copy_options::overwrite_existing);
  int rc = -1;
  const std::string out = run(FSD_TRACK_EXE, {"info", track.string(), "--json"}, &rc);
  fs::remove_all(dir);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);  // throws on malformed JSON
  EXPECT_EQ(j.at("name").get<std::string>(), stem);
  EXPECT_EQ(j.at("blue").get<int>(), 156);
}

}  // namespace
