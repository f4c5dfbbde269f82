// The subcommands of `pmbc`. Each Add*Command registers its subcommand, flags and help on
// `app`; when the subcommand is chosen, its parse callback stores the work to do in `action`.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace pmbc::app {

//! The work a parsed subcommand does; returns the process exit code.
using CommandAction = std::function<int()>;

void AddSpeciateCommand(CLI::App& app, CommandAction& action);
void AddTitrateCommand(CLI::App& app, CommandAction& action);
void AddRunCommand(CLI::App& app, CommandAction& action);
void AddScenarioKeysCommand(CLI::App& app, CommandAction& action);
void AddPlotCommand(CLI::App& app, CommandAction& action);
void AddReplayCommand(CLI::App& app, CommandAction& action);
void AddBatchCommand(CLI::App& app, CommandAction& action);
void AddReportCommand(CLI::App& app, CommandAction& action);
void AddEstimateCommand(CLI::App& app, CommandAction& action);
void AddEstimatorStudyCommand(CLI::App& app, CommandAction& action);
void AddReproduceCommand(CLI::App& app, CommandAction& action);

}  // namespace pmbc::app
