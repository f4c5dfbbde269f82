// The progress of a batch on standard error (never standard output): a bar redrawn in
// place when standard error is a terminal, else a line at every tenth of the cases.
#pragma once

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

class Progress {
 public:
  //! `total` cases to run now; kAuto picks kBar when stderr is a terminal, else kLines.
  Progress(int total, ProgressMode mode);
  //! Call after each case; redraws at most 10 times a second (and at the end).
  void Update(int done, int failed);
  //! Ends the bar's line.
  void Finish();

  //! "3/20 cases  1.5 cases/s  about 0:11 left" (no trailing newline).
  static std::string Text(int done, int total, int failed, double elapsed_s);

 private:
  int total_;
  ProgressMode mode_;
  int next_line_decile_ = 1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

//! A progress display of `total` results as a batch::ProgressCallback: it updates a
//! Progress and ends its line when the last result is stored.
batch::ProgressCallback ProgressCallbackFor(int total, ProgressMode mode);

}  // namespace pmbc::app
