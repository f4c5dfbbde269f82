// pmbc: process-model-based control of wastewater pH (Williams 1989), the command line.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "io/interrupt.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"

int main(int argc, char** argv) {
  using namespace pmbc::app;
  CLI::App app{"pmbc " PMBC_VERSION
               ": process-model-based control of wastewater pH, after G. L. Williams (1989)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", pmbc::io::VersionText("pmbc"));
  CommandAction action;
  AddCommands(app, action);
  // After the subcommands, which would inherit it.
  std::string footer =
      "Every subcommand has --help. Flags that take a value show TYPE=DEFAULT (a default in\n"
      "parentheses, e.g. (none), says what happens without the flag), units in [brackets];\n"
      "the one input file of a command is its argument or --in FILE; a list is comma-separated,\n"
      "a list of lists repeats the flag (docs/cli.md).\n";
  footer.append(ExitCodesHelp(/*compare=*/true));
  app.footer(footer);
  // CLI11's own parse errors (an unknown flag, a missing or extra value, a value its checks
  // refuse) get pmbc's prefix, on one line, and exit code 2. [docs/errors.md]
  app.failure_message(
      [](const CLI::App*, const CLI::Error& e) { return FormatParseError(e.what()); });
  if (auto err = SubcommandError(app, argc, argv)) {
    std::cerr << FormatParseError(*err);
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && dynamic_cast<const CLI::RequiredError*>(&e)) {
      // Only flags, no subcommand ("pmbc --bogus"): say so and list the subcommands.
      const char* const bare[] = {argv[0]};
      std::cerr << FormatParseError(SubcommandError(app, 1, bare).value_or(e.what()));
      return kExitUsage;
    }
    app.exit(e);        // prints the message (FormatParseError) and the usage hint
    return kExitUsage;  // CLI11 would return 100+; every parse error is a usage error
  } catch (const pmbc::io::InputError& e) {
    std::cerr << "pmbc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!action) return kExitUsage;
  // A closed pipe is a failed write (exit 1, temporaries removed), not a silent death. The
  // commands whose work checks the signal flag install its handler themselves.
  pmbc::io::IgnoreSigpipe();
  return RunReportingErrors("pmbc", action);
}
