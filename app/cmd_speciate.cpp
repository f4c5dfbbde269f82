#include "commands.hpp"

namespace pmbc::app {

void AddSpeciateCommand(CLI::App& app, CommandAction& action) {
  auto* sub = app.add_subcommand("speciate", "TODO");
  sub->callback([&action] { action = [] { return 1; }; });
}

}  // namespace pmbc::app
