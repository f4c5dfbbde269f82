// pmbc: process-model-based control of wastewater pH (Williams 1989), the command line.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_error.hpp"
#include "commands.hpp"
#include "io/interrupt.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"

int main(int argc, char** argv) {
  using namespace pmbc::app;
  CLI::App app{
      "pmbc " PMBC_VERSION
      ": process-model-based control of wastewater pH, after G. L. Williams (1989).\n"
      "Exit codes: 0 ok, 1 a run failed numerically, 2 usage or input error, 3 batch --compare\n"
      "found a moved number (docs/errors.md)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", pmbc::io::VersionText("pmbc"));
  CommandAction action;
  AddSpeciateCommand(app, action);
  AddTitrateCommand(app, action);
  AddRunCommand(app, action);
  AddScenarioKeysCommand(app, action);
  AddPlotCommand(app, action);
  AddReplayCommand(app, action);
  AddBatchCommand(app, action);
  AddReportCommand(app, action);
  AddEstimateCommand(app, action);
  AddEstimatorStudyCommand(app, action);
  AddReproduceCommand(app, action);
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
