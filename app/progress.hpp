// The progress of long work on standard error (never standard output): a bar redrawn in
// place when standard error is a terminal, else (batch) a line at every tenth of the work or
// (estimate, estimator-study, reproduce) nothing. The same --progress flag on every command
// that shows progress (AddProgressOption). [docs/cli.md]
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <string>

#include "batch/runner.hpp"
#include "common/name_table.hpp"

namespace pmbc::app {

enum class ProgressMode { kAuto, kBar, kLines, kNone };
inline constexpr NameTable<ProgressMode> kProgressModeNames{{{ProgressMode::kAuto, "auto"},
                                                             {ProgressMode::kBar, "bar"},
                                                             {ProgressMode::kLines, "lines"},
                                                             {ProgressMode::kNone, "none"}}};

//! Parses "auto", "bar", "lines" or "none"; throws InputError naming --progress.
ProgressMode ParseProgressMode(const std::string& text);

//! How one command's progress reads and what `auto` does off a terminal.
struct ProgressStyle {
  std::string label = "pmbc batch";  //!< the line's prefix (before ": ")
  std::string unit = "cases";        //!< what is counted, plural
  //! What kAuto gives when standard error is not a terminal: kLines (pmbc batch, whose log
  //! records how far a long batch got) or kNone (the others: a log gets no progress).
  ProgressMode off_terminal = ProgressMode::kLines;
};

//! The style of estimate, estimator-study and reproduce: quiet when stderr is not a terminal.
ProgressStyle QuietOffTerminal(std::string label, std::string unit);

//! Registers `--progress MODE` (auto, bar, lines or none; default `value`'s) on `sub`.
//! `off_terminal` says what auto does when standard error is not a terminal (help text).
CLI::Option* AddProgressOption(CLI::App& sub, std::string& value, ProgressMode off_terminal);

class Progress {
 public:
  //! `total` units of work; kAuto picks kBar when stderr is a terminal, else
  //! style.off_terminal.
  Progress(int total, ProgressMode mode, ProgressStyle style = {});
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  //! Ends the bar's line if it was drawn.
  ~Progress();
  //! Call after each unit; redraws at most 10 times a second (and at the end).
  void Update(int done, int failed = 0);
  //! Ends the bar's line (before anything else is printed).
  void Finish();
  //! The mode in effect (kAuto resolved).
  [[nodiscard]] ProgressMode mode() const { return mode_; }

  //! "3/20 cases  1.5 cases/s  about 0:11 left" (no trailing newline).
  static std::string Text(
      int done, int total, int failed, double elapsed_s, const std::string& unit = "cases");

 private:
  int total_;
  ProgressMode mode_;
  ProgressStyle style_;
  int next_line_decile_ = 1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

//! A progress display of `total` results as a batch::ProgressCallback: it updates a
//! Progress and ends its line when the last result is stored.
batch::ProgressCallback ProgressCallbackFor(int total, ProgressMode mode, ProgressStyle style = {});

}  // namespace pmbc::app
