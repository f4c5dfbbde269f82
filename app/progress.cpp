#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <utility>

#include "cli_error.hpp"

namespace pmbc::app {
namespace {

std::string Clock(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long total = std::llround(s);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", total / 3600, total / 60 % 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", total / 60, total % 60);
  }
  return buf;
}

}  // namespace

ProgressMode ParseProgressMode(const std::string& text) {
  if (const auto mode = kProgressModeNames.Find(text)) return *mode;
  throw io::InputError("--progress '" + text + "': choose " + kProgressModeNames.Choices());
}

ProgressStyle QuietOffTerminal(std::string label, std::string unit) {
  return {.label = std::move(label), .unit = std::move(unit), .off_terminal = ProgressMode::kNone};
}

CLI::Option* AddProgressOption(CLI::App& sub, std::string& value, ProgressMode off_terminal) {
  std::string help = off_terminal == ProgressMode::kLines
                         ? "auto (a bar when stderr is a terminal, else a line per 10 %), bar, "
                           "lines or none"
                         : "auto (a bar when stderr is a terminal, else nothing), bar, lines "
                           "(one per 10 %) or none";
  help.append("; count, rate and time left, on standard error");
  return sub.add_option("--progress", value, help)->type_name("MODE")->capture_default_str();
}

Progress::Progress(int total, ProgressMode mode, ProgressStyle style)
    : total_(total), mode_(mode), style_(std::move(style)) {
  if (mode_ == ProgressMode::kAuto)
    mode_ = ::isatty(STDERR_FILENO) ? ProgressMode::kBar : style_.off_terminal;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { Finish(); }

std::string Progress::Text(
    int done, int total, int failed, double elapsed_s, const std::string& unit) {
  char buf[160];
  const double rate = elapsed_s > 0 ? done / elapsed_s : 0.0;
  const double left = rate > 0 ? (total - done) / rate : NAN;
  std::snprintf(buf,
                sizeof buf,
                "%d/%d %s  %.3g %s/s  about %s left",
                done,
                total,
                unit.c_str(),
                rate,
                unit.c_str(),
                done == total ? "0:00" : Clock(left).c_str());
  std::string s = buf;
  if (failed > 0) s += "  (" + std::to_string(failed) + " failed)";
  return s;
}

void Progress::Update(int done, int failed) {
  if (mode_ == ProgressMode::kNone || total_ <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (mode_ == ProgressMode::kBar) {
    if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(static_cast<long long>(kWidth) * done / total_);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar += std::string(static_cast<std::size_t>(kWidth - filled), '-');
    std::cerr << "\r" << style_.label << ": [" << bar << "] "
              << Text(done, total_, failed, elapsed, style_.unit) << "\x1b[K" << std::flush;
    drawn_ = true;
    return;
  }
  // Lines: one at every tenth of the cases.
  bool print = false;
  while (next_line_decile_ <= 10 &&
         static_cast<long long>(done) * 10 >= static_cast<long long>(next_line_decile_) * total_) {
    ++next_line_decile_;
    print = true;
  }
  if (print)
    std::cerr << style_.label << ": " << Text(done, total_, failed, elapsed, style_.unit) << "\n"
              << std::flush;
}

void Progress::Finish() {
  if (drawn_) std::cerr << "\n" << std::flush;
  drawn_ = false;
}

batch::ProgressCallback ProgressCallbackFor(int total, ProgressMode mode, ProgressStyle style) {
  auto progress = std::make_shared<Progress>(total, mode, std::move(style));
  return [progress, total](int stored, int failed) {
    progress->Update(stored, failed);
    if (stored == total) progress->Finish();
  };
}

}  // namespace pmbc::app
