// What the help of a command-line flag that sets a scenario key shows: the key's type, unit
// and value, from the key registry, so that `pmbc run --help` cannot drift from the keys
// (docs/scenarios.md). [docs/cli.md, Help and flag conventions]
#pragma once

#include <string>

#include "scenario/scenario.hpp"

namespace pmbc::scenario {

//! A key as a flag's help shows it.
struct KeyHelp {
  //! NUMBER, INTEGER, BOOL, NAME (one of the key's choices) or A,B,C (three numbers)
  std::string type;
  std::string unit;   //!< e.g. "1/s"; "" when the key has none
  std::string value;  //!< the key's value in the scenario, as a flag would give it
};

//! The key `dotted_key` (e.g. "controller.k2_base") of the registry and its value in `sc`:
//! numbers in shortest round-trip form, three numbers comma-separated. Throws
//! std::invalid_argument for an unknown key.
[[nodiscard]] KeyHelp DescribeKey(const Scenario& sc, const std::string& dotted_key);

}  // namespace pmbc::scenario
