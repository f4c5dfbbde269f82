// The settings of one closed-loop run as the command line gives them, and their checked
// translation into a Scenario. Shared by `pmbc run` and later batch commands.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "control/closed_loop.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::app {

//! A flag of `pmbc run` that overrides one scenario key (docs/cli.md).
struct RunFlag {
  const char* flag;  //!< e.g. "--k2"
  const char* key;   //!< the scenario key it sets, e.g. "controller.k2_base"
  const char* help;
  bool is_switch;  //!< a flag without a value (sets the key to true)
};

//! Every flag of `pmbc run` that sets a scenario key, in the order they are applied.
const std::vector<RunFlag>& RunFlags();

//! The ida engine's flags (keys of [ida]), shared by `pmbc run` and `pmbc replay`.
const std::vector<RunFlag>& IdaFlags();
//! The thesis engine's flags (keys of [thesis]); part of RunFlags, and pmbc replay's.
const std::vector<RunFlag>& ThesisFlags();

//! The text given to a set of RunFlags.
struct FlagValues {
  std::map<std::string, std::string> values;  //!< flag -> text as given
  std::map<std::string, bool> switches;       //!< switch flag -> given
  std::set<std::string> given;                //!< value flags that were given (even empty)
};

//! Registers `flags` on `sub`, storing what is given in `v`.
void AddFlagOptions(CLI::App& sub, const std::vector<RunFlag>& flags, FlagValues& v);

//! Sets the scenario key of every flag given, in order, with the file's checks; throws
//! InputError naming the flag and key. (--ida-ph-error-test takes on or off.)
void ApplyFlags(scenario::Scenario& sc, const std::vector<RunFlag>& flags, const FlagValues& v);

//! Settings of a run as given on the command line. A scenario (built-in or file) sets
//! everything first; the flags given then override its keys, with the file's checks.
struct RunConfig {
  std::string scenario = "step";  //!< regulatory | step | ramp | FILE.toml
  FlagValues flags;               //!< the RunFlags() given
  std::string csv_path;
  std::string summary_path;
  std::string inputs_path;  //!< --record-inputs: the mixers' inputs of every pass
  bool timing = false;
};

//! The parsed run.
struct RunSetup {
  scenario::Scenario scenario;
  const control::ClosedLoopOptions& options() const { return scenario.options; }
};

//! Registers --scenario and every RunFlags() flag on `sub`.
void AddRunConfigOptions(CLI::App& sub, RunConfig& cfg);

//! Checks every setting and builds the run; throws InputError naming the flag and key.
RunSetup MakeRunSetup(const RunConfig& cfg);

}  // namespace pmbc::app
