#include "cli_error.hpp"

#include <exception>
#include <iostream>

namespace pmbc::app {

int RunReportingErrors(const char* program, const std::function<int()>& action) {
  try {
    return action();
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
