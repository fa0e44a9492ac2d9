// SPDX-License-Identifier: MIT
#pragma once
// The apps' command-line convention (docs/architecture.md, "Command-line conventions"),
// parsed with CLI11 (configure, parse):
//   --help / -h     usage on stdout, exit 0
//   --version       "<app> <fsd version>" on stdout, exit 0
//   exit 2          a usage error (unknown flag, missing or bad value), bad input, or an
//                   output path that cannot be written; the message is on stderr
// Every output path is checked before the work starts (check_output_file,
// prepare_output_dir), and "wrote X" is printed only after X was closed without error
// (write_text_file, close_checked).
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/version.hpp"

namespace fsd::app {

inline constexpr int kExitUsage = 2;   ///< usage error or bad input
inline constexpr int kExitOutput = 2;  ///< an output that cannot be written: the same code

/// Repeating an option keeps its last value (as a shell alias with an override expects);
/// the help flag is -h,--help and --version prints "<app> <fsd version>". Call on every
/// app before its options are added; `notes` follow the generated option list.
inline void configure(CLI::App& app, const std::string& notes = {}) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_version_flag("--version", app.get_name() + " " + fsd::version_string);
  if (!notes.empty()) app.footer(notes);
}

/// The one-line message for a CLI11 parse error, naming the flag and what was wrong.
/// CLI11's texts are reworded where they are unclear to a user: an unknown argument, a
/// missing value, a validator's "<flag>: must ..." or "<flag>: needs ..." (the apps'
/// validators say what the flag takes), a required argument without its command.
inline std::string usage_message(const CLI::ParseError& e, const CLI::App& app, int argc, char** argv) {
  const std::string what = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // CLI11 lists every argument it could not place, not in command-line order: name the
    // first one on the command line.
    const auto colon = what.find(": ");
    const std::string list = " " + (colon == std::string::npos ? what : what.substr(colon + 2)) + " ";
    std::string arg;
    for (int i = 1; i < argc && arg.empty(); ++i)
      if (list.find(" " + std::string(argv[i]) + " ") != std::string::npos) arg = argv[i];
    if (arg.empty() || arg[0] == '-') return "unknown argument '" + arg + "'";
    return app.get_subcommands({}).empty() ? "unexpected argument '" + arg + "'" : "unknown command '" + arg + "'";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    const auto colon = what.find(": ");
    if (colon != std::string::npos && what.find(" required ") != std::string::npos &&
        what.size() >= 8 && what.compare(what.size() - 8, 8, " missing") == 0)
      return what.substr(0, colon) + " needs a value";
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {  // "X is required": say which command needs it
    const auto cmds = app.get_subcommands();
    const auto at = what.rfind(" is required");
    if (!cmds.empty() && at != std::string::npos && at + 12 == what.size())
      return cmds.back()->get_name() + " needs " + what.substr(0, at);
  }
  if (dynamic_cast<const CLI::ValidationError*>(&e))
    for (const char* verb : {": must ", ": needs "})
      if (const auto at = what.find(verb); at != std::string::npos) return what.substr(0, at) + what.substr(at + 1);
  return what;
}

/// Parses the command line. Empty when the app should run; otherwise its exit code:
/// --help/-h (the usage on stdout) and --version: 0; a usage error (unknown flag,
/// missing or bad value, incompatible flags, missing command): kExitUsage, one line
/// "<app>: <why>" on stderr. An app with subcommands needs one of them.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << app.version() << '\n';
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return 0;
    std::cerr << app.get_name() << ": " << usage_message(e, app, argc, argv) << '\n';
    return kExitUsage;
  }
  const auto subs = app.get_subcommands({});
  if (!subs.empty() && app.get_subcommands().empty()) {
    std::string names;
    for (const CLI::App* s : subs) names += (names.empty() ? "" : ", ") + s->get_name();
    std::cerr << app.get_name() << ": missing command (one of: " << names << ")\n";
    return kExitUsage;
  }
  return std::nullopt;
}

/// A whole-string integer in [lo, hi]: "must be an integer in [lo, hi], got 'X'" otherwise
/// (garbage, a fraction or trailing characters are refused, not truncated).
inline CLI::Validator integer_in(long long lo, long long hi, const std::string& range_text = {}) {
  const std::string range = range_text.empty() ? "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]" : range_text;
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(s.c_str(), &end, 10);
        if (s.empty() || errno != 0 || *end != '\0' || v < lo || v > hi)
          return "must be an integer in " + range + ", got '" + s + "'";
        return {};
      },
      "INT in " + range);
}

/// A whole-string finite number in [lo, hi] (NaN and inf are refused: a range check alone
/// lets NaN through): "must be <what>, got 'X'" otherwise; `what` defaults to
/// "a number in [lo, hi]".
inline CLI::Validator number_in(double lo, double hi, const std::string& what = {}) {
  auto text = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  const std::string w = what.empty() ? "a number in [" + text(lo) + ", " + text(hi) + "]" : what;
  return CLI::Validator(
      [lo, hi, w](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return "must be " + w + ", got '" + s + "'";
        return {};
      },
      "NUMBER");
}

/// One of `choices`: "must be a, b or c, got 'X'" otherwise.
inline CLI::Validator one_of(std::vector<std::string> choices) {
  std::string list, set;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
    set += (i == 0 ? "" : ",") + choices[i];
  }
  return CLI::Validator(
      [choices, list](std::string& s) -> std::string {
        for (const auto& c : choices)
          if (s == c) return {};
        return "must be " + list + ", got '" + s + "'";
      },
      "{" + set + "}");
}

/// "<what>: <strerror(errno)>".
inline std::string with_errno(const std::string& what) { return what + ": " + std::strerror(errno); }

/// Empty when `file` can be written: it is not a folder, its folder exists, and the file
/// can be opened for writing (an existing file is not changed, a new one is removed
/// again). Otherwise why not, naming the path.
inline std::string check_output_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return "cannot write " + file.string() + ": it is a folder";
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    return "cannot write " + file.string() + ": the folder " + dir.string() + " does not exist";
  const bool existed = std::filesystem::exists(file, ec);
  // O_NONBLOCK: a FIFO without a reader fails here instead of blocking.
  const int fd = ::open(file.c_str(), (existed ? O_WRONLY : O_WRONLY | O_CREAT | O_EXCL) | O_NONBLOCK, 0644);
  if (fd < 0) return with_errno("cannot write " + file.string());
  ::close(fd);
  if (!existed) ::unlink(file.c_str());
  return {};
}

/// Empty when a file can be made in `dir` (a probe file, removed again); else why not.
inline std::string probe_dir(const std::filesystem::path& dir) {
  const std::filesystem::path probe = dir / (".fsd-write-test-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return with_errno("cannot write to the folder " + dir.string());
  ::close(fd);
  ::unlink(probe.c_str());
  return {};
}

/// Empty when `dir` could be created and written, checked without creating anything:
/// its nearest existing ancestor (or itself) is a folder a file can be made in. For an
/// app that checks its input after parsing but must not create a folder for bad input.
inline std::string check_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec);
  if (ec) return "cannot create the folder " + dir.string() + ": " + ec.message();
  while (!std::filesystem::exists(p, ec) && p.has_relative_path()) p = p.parent_path();
  if (!std::filesystem::is_directory(p, ec))
    return "cannot create the folder " + dir.string() + ": " + p.string() + " is not a folder";
  if (std::string why = probe_dir(p); !why.empty()) return "cannot create the folder " + dir.string() + ": " + why;
  return {};
}

/// Empty when `dir` exists or was created and a file can be made in it (a probe file,
/// removed again). Otherwise why not, naming the path.
inline std::string prepare_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot create the folder " + dir.string() + ": " + ec.message();
  if (!std::filesystem::is_directory(dir, ec)) return "cannot write to " + dir.string() + ": not a folder";
  return probe_dir(dir);
}

/// Closes `f` (flushing it); empty when every write and the close succeeded, else why
/// not, naming `path`.
inline std::string close_checked(std::ofstream& f, const std::filesystem::path& path) {
  errno = 0;
  f.close();
  if (f.fail()) return errno ? with_errno("cannot write " + path.string()) : "cannot write " + path.string();
  return {};
}

/// Writes `content` to `path` (replacing it) and closes it; empty on success, else why
/// not (strerror), naming `path`.
inline std::string write_text_file(const std::filesystem::path& path, std::string_view content) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return with_errno("cannot write " + path.string());
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int saved = errno;
  if (std::fclose(f) != 0 || !written) {
    if (!written) errno = saved;
    return with_errno("cannot write " + path.string());
  }
  return {};
}

}  // namespace fsd::app
