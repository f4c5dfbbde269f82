// Errors of the command line and their exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "io/input_error.hpp"

namespace pmbc::app {

//! Exit codes of `pmbc`. [docs/cli.md]
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,         //!< the work failed: numerically, or writing its output
  kExitUsage = 2,          //!< usage and input errors (bad flag, bad file, bad value)
  kExitRegression = 3,     //!< pmbc batch --compare: a number moved against the golden file
  kExitInterrupted = 128,  //!< plus the signal: 130 for SIGINT, 143 for SIGTERM (io/interrupt.hpp)
};

using io::InputError;

//! A command-line parse error as pmbc prints it: "pmbc: error: MESSAGE" on one line (line
//! breaks in CLI11's text become spaces), then "Run with --help for more information.".
[[nodiscard]] std::string FormatParseError(const std::string& message);

//! What is wrong with the subcommand of `argv`, before CLI11 parses it: none given ("no
//! subcommand given; the subcommands are: speciate, ...") or an unknown one ("unknown
//! subcommand 'x'; the subcommands are: ..."), listed from `app`; nullopt when the first
//! argument is a subcommand or a flag (--help, --version).
[[nodiscard]] std::optional<std::string> SubcommandError(const CLI::App& app,
                                                         int argc,
                                                         const char* const* argv);

//! Runs `action` and returns its exit code. An exception it throws is reported on standard
//! error as "PROGRAM: error: ..." (InputError, std::invalid_argument: exit code 2) or
//! "PROGRAM: failed: ..." (any other std::exception, io::WriteError among them: exit code 1);
//! io::Interrupted gives 128 + the signal. A failed write to standard output turns exit
//! code 0 into 1.
[[nodiscard]] int RunReportingErrors(const char* program, const std::function<int()>& action);

}  // namespace pmbc::app
