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
