#include "commands.hpp"

namespace pmbc::app {

void AddRunCommand(CLI::App& app, CommandAction& action) {
  auto* sub = app.add_subcommand("run", "TODO");
  sub->callback([&action] { action = [] { return 1; }; });
}

}  // namespace pmbc::app
