// `pmbc plot`: figures in the thesis's manner, drawn by scripts/pmbc_plot.py with Debian's
// python3 and matplotlib. This subcommand only finds the interpreter and the script and hands
// them its arguments; the script checks them (exit 2 on bad input, nothing written).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"

namespace pmbc::app {
namespace {

// The plot script: $PMBC_PLOT_SCRIPT, else the source tree's scripts/pmbc_plot.py.
std::string PlotScript() {
  if (const char* env = std::getenv("PMBC_PLOT_SCRIPT")) return env;
  return PMBC_PLOT_SCRIPT;
}

// Debian's python3 (where python3-matplotlib installs), unless $PMBC_PYTHON names another.
std::string Python() {
  if (const char* env = std::getenv("PMBC_PYTHON")) return env;
  return "/usr/bin/python3";
}

}  // namespace

void AddPlotCommand(CLI::App& app, CommandAction& action) {
  auto* sub = app.add_subcommand(
      "plot",
      "Draw a PNG figure from a run CSV or a batch store: pmbc plot RUN.csv|RESULTS.sqlite\n"
      "[--kind effluent|titration|drifts|blender|split|overlay|box] --out FILE.png\n"
      "(pmbc plot --help lists every option).");
  sub->prefix_command();  // everything after `plot` goes to the script, --help included
  sub->set_help_flag();
  sub->callback([sub, &action] {
    std::vector<std::string> args = sub->remaining();
    action = [args] {
      const std::string script = PlotScript();
      const std::string python = Python();
      if (!std::filesystem::exists(script)) {
        throw io::InputError("the plot script '" + script + "' is missing; set PMBC_PLOT_SCRIPT");
      }
      if (::access(python.c_str(), X_OK) != 0) {
        throw io::InputError(
            "'" + python +
            "' is missing: run scripts/install-deps.sh (python3, python3-matplotlib) "
            "or set PMBC_PYTHON");
      }
      std::vector<std::string> argv_s = {python, script};
      argv_s.insert(argv_s.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      std::cout.flush();
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::execv(python.c_str(), argv.data());
        _exit(127);
      }
      int status = 0;
      if (pid < 0 || ::waitpid(pid, &status, 0) < 0)
        throw std::runtime_error("cannot start " + python);
      if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
      if (!WIFEXITED(status)) return static_cast<int>(kExitFailed);
      const int code = WEXITSTATUS(status);
      return code == 127 ? static_cast<int>(kExitFailed) : code;
    };
  });
}

}  // namespace pmbc::app
