// The whole command line as one CLI11 App: every subcommand with its flags, and the
// conventions every subcommand's help follows (docs/cli.md, "Help and flag conventions"):
// each flag that takes a value shows TYPE=DEFAULT (a default in parentheses, e.g. (none),
// is not a value one types but what happens without the flag), its unit in [brackets], and
// the footer lists the exit codes. main.cpp and tests/app/help_test.cpp build it alike.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "commands.hpp"
#include "io/paths.hpp"

namespace pmbc::app {

//! "Exit codes: 0 ok, 1 ..., 129/130/143 ..." as every --help ends; with `compare`, also
//! 3 (pmbc batch --compare found a moved number).
[[nodiscard]] std::string ExitCodesHelp(bool compare = false);

//! Registers every subcommand of `pmbc` on `app` (its action stored in `action`) and ends
//! each one's help with ExitCodesHelp.
void AddCommands(CLI::App& app, CommandAction& action);

//! The one input file of a command, given as its argument or with `--in FILE` (the same;
//! docs/cli.md). Register with AddInputFile; read `path` in the action.
struct InputFile {
  std::string path;        //!< the path given (after FinishInputFile)
  std::string name;        //!< how the messages name it: the argument's name or "--in"
  std::string positional;  //!< as the argument
  std::string flag;        //!< as --in
  CLI::Option* positional_option = nullptr;
  CLI::Option* flag_option = nullptr;

  //! The input as the path checks name it (after FinishInputFile).
  [[nodiscard]] io::NamedPath Named() const { return {name, path}; }
};

//! Registers the argument `name` and `--in FILE` (help `help`) on `sub`, both for `in`.
void AddInputFile(CLI::App& sub, InputFile& in, const std::string& name, const std::string& help);

//! From the subcommand's callback: sets in.path and in.name. Throws CLI::ValidationError
//! (exit code 2) "NAME is required (...)" when neither is given, or when both are.
void FinishInputFile(InputFile& in);

}  // namespace pmbc::app
