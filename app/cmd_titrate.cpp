#include "commands.hpp"

namespace pmbc::app {

void AddTitrateCommand(CLI::App& app, CommandAction& action) {
  auto* sub = app.add_subcommand("titrate", "TODO");
  sub->callback([&action] { action = [] { return 1; }; });
}

}  // namespace pmbc::app
