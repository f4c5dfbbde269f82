// Flag values read as the CSV cells are (std::from_chars): numbers, whole numbers and weight
// sets, each error naming the flag. Shared by the subcommands. [docs/cli.md]
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/csv.hpp"

namespace pmbc::app {

//! The flag's text as a finite number; InputError "--flag: \"x\" is not a number" otherwise.
double FlagNumber(std::string_view flag, const std::string& text);

//! The flag's text as a whole number in [min, max]; InputError otherwise.
long long FlagInteger(std::string_view flag, const std::string& text, long long min, long long max);

//! Three weights "a<sep>b<sep>c" (finite, >= 0, not all 0); InputError naming the flag.
std::array<double, 3> ParseWeightSet(std::string_view flag, std::string_view text, char sep);

}  // namespace pmbc::app
