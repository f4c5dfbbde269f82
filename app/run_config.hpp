// The settings of one closed-loop run as the command line gives them, and their checked
// translation into a Scenario. Shared by `pmbc run` and later batch commands.
#pragma once

#include <map>
#include <set>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "control/closed_loop.hpp"
#include "scenario.hpp"

namespace pmbc::app {

//! A flag of `pmbc run` that overrides one scenario key (docs/cli.md).
struct RunFlag {
  const char* flag;  //!< e.g. "--k2"
  const char* key;   //!< the scenario key it sets, e.g. "controller.k2_base"
  const char* help;
  bool is_switch;    //!< a flag without a value (sets the key to true)
};

//! Every flag of `pmbc run` that sets a scenario key, in the order they are applied.
const std::vector<RunFlag>& RunFlags();

//! Settings of a run as given on the command line. A scenario (built-in or file) sets
//! everything first; the flags given then override its keys, with the file's checks.
struct RunConfig {
  std::string scenario = "step";            //!< regulatory | step | ramp | FILE.toml
  std::map<std::string, std::string> values;  //!< flag -> text as given
  std::map<std::string, bool> switches;       //!< switch flag -> given
  std::set<std::string> given;                //!< value flags that were given (even empty)
  std::string csv_path;
  std::string summary_path;
  std::string inputs_path;  //!< --record-inputs: the mixers' inputs of every pass
  bool timing = false;
};

//! The parsed run.
struct RunSetup {
  Scenario scenario;
  const control::ClosedLoopOptions& options() const { return scenario.options; }
};

//! Registers --scenario and every RunFlags() flag on `sub`.
void AddRunConfigOptions(CLI::App& sub, RunConfig& cfg);

//! Checks every setting and builds the run; throws InputError naming the flag and key.
RunSetup MakeRunSetup(const RunConfig& cfg);

//! The JSON summary: measures, counters and every setting (no wall-clock time).
nlohmann::ordered_json SummaryJson(const RunConfig& cfg,
                                   const RunSetup& setup,
                                   const control::ClosedLoopSummary& s);

}  // namespace pmbc::app
