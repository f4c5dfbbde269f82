#include "cli_error.hpp"

#include <exception>
#include <iostream>

#include "io/interrupt.hpp"

namespace pmbc::app {

namespace {

//! Exit code `code`, unless standard output could not be written (a closed pipe, a full
//! disk, /dev/full): then the work's output is lost and the command failed, exit code 1.
int CheckedStdout(const char* program, int code) {
  std::cout.flush();
  if (std::cout) return code;
  std::cerr << program << ": failed: writing to standard output failed (disk full, a closed pipe"
            << " or an I/O error)\n";
  return code == kExitOk ? kExitFailed : code;
}

}  // namespace

std::string FormatParseError(const std::string& message) {
  std::string one_line = message;
  for (char& c : one_line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!one_line.empty() && one_line.back() == ' ') one_line.pop_back();
  return "pmbc: error: " + one_line + "\nRun with --help for more information.\n";
}

std::optional<std::string> SubcommandError(const CLI::App& app, int argc, const char* const* argv) {
  std::string names;
  bool known = false;
  const std::string first = argc > 1 ? argv[1] : "";
  // Option groups are nameless subcommands: not listed.
  for (const CLI::App* sub :
       app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->get_name() == first;
  }
  if (argc < 2) return "no subcommand given; the subcommands are: " + names + " (pmbc --help)";
  if (known || first.empty() || first.front() == '-') return std::nullopt;
  return "unknown subcommand '" + first + "'; the subcommands are: " + names + " (pmbc --help)";
}

int RunReportingErrors(const char* program, const std::function<int()>& action) {
  try {
    return CheckedStdout(program, action());
  } catch (const io::Interrupted& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const io::InputError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": failed: " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace pmbc::app
