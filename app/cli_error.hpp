// Errors of the command line and their exit codes.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include "io/input_error.hpp"

namespace pmbc::app {

//! Exit codes of `pmbc`. [docs/cli.md]
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,      //!< a run that failed numerically
  kExitUsage = 2,       //!< usage and input errors (bad flag, bad file, bad value)
  kExitRegression = 3,  //!< pmbc batch --compare: a number moved against the golden file
};

using io::InputError;

//! Runs `action` and returns its exit code. An exception it throws is reported on standard
//! error as "PROGRAM: error: ..." (InputError, std::invalid_argument: exit code 2) or
//! "PROGRAM: failed: ..." (any other std::exception: exit code 1).
[[nodiscard]] int RunReportingErrors(const char* program, const std::function<int()>& action);

}  // namespace pmbc::app
