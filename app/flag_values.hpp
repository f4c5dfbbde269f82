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

//! The physical ranges of the flags that are not scenario keys, the same as the keys'
//! (docs/scenarios.md): what the influent levels, the flows and the temperatures allow.
inline constexpr double kMaxConcentrationMolPerL = 10.0;  //!< influent.weak_acid etc.
inline constexpr double kMaxDgCalPerMol = 1e5;            //!< influent.dg_cal_per_mol (pKa 73)
inline constexpr double kMinTemperatureK = 200.0;         //!< influent.temperature_k
inline constexpr double kMaxTemperatureK = 400.0;
inline constexpr double kMaxFlowLpm = 100.0;                   //!< influent.flow_lpm
inline constexpr double kMaxBaseConcentrationMolPerL = 100.0;  //!< plant.base_concentration
inline constexpr double kMaxPhSd = 14.0;                       //!< the pH scale's width

//! The flag's text as a finite number; InputError "--flag: \"x\" is not a number" otherwise.
double FlagNumber(std::string_view flag, const std::string& text);

//! The flag's text as a finite number in [min, max] [unit]; InputError "--flag: 20 mol/L
//! is outside 0 to 10 mol/L (WHY)" otherwise, `why` saying where the bounds come from.
double FlagNumberIn(std::string_view flag,
                    const std::string& text,
                    double min,
                    double max,
                    std::string_view unit,
                    std::string_view why);

//! The flag's text as a finite number <= max [unit]; InputError "--flag: 1e+09 L/min is
//! above 100 L/min (WHY)" otherwise. For flags whose lower bound a validator checks.
double FlagNumberAtMost(std::string_view flag,
                        const std::string& text,
                        double max,
                        std::string_view unit,
                        std::string_view why);

//! The flag's text as a whole number in [min, max]; InputError otherwise.
long long FlagInteger(std::string_view flag, const std::string& text, long long min, long long max);

//! Three weights "a<sep>b<sep>c" (finite, >= 0, not all 0); InputError naming the flag.
std::array<double, 3> ParseWeightSet(std::string_view flag, std::string_view text, char sep);

}  // namespace pmbc::app
