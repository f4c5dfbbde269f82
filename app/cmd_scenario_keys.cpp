// `pmbc scenario-keys`: the reference of every scenario-file key (docs/scenarios.md's table).
#include <iostream>

#include "cli_error.hpp"
#include "commands.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::app {

void AddScenarioKeysCommand(CLI::App& app, CommandAction& action) {
  auto out = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "scenario-keys",
      "Print every key a scenario file (scenarios/*.toml) takes, with its type, default, unit,\n"
      "allowed range and source, as the Markdown tables of docs/scenarios.md.");
  sub->add_option("--out", *out, "write to FILE instead of standard output")
      ->type_name("FILE")
      ->default_str("(stdout)");
  sub->callback([out, &action] {
    action = [out] {
      io::CheckPaths({}, {{"--out", *out}});
      const std::string text = scenario::ScenarioKeysMarkdown();
      if (out->empty()) {
        std::cout << text;
      } else {
        io::WriteOutput({"--out", *out}, [&text](std::ostream& os) { os << text; });
      }
      return kExitOk;
    };
  });
}

}  // namespace pmbc::app
