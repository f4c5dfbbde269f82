// The builders of the scenario key registry (internal to src/scenario): a number, boolean,
// string or influent-level key with its setter and getter, and the two halves of the table
// (scenario_keys_plant.cpp, scenario_keys_controller.cpp). [docs/scenarios.md]
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "model/influent.hpp"
#include "scenario/scenario_keys.hpp"

namespace pmbc::scenario::detail {

using DoubleRef = std::function<double&(Scenario&)>;
using BoolRef = std::function<bool&(Scenario&)>;
//! The nominal level field `f` of the influent schedule, as an array over its levels.
using LevelField = double model::InfluentLevel::*;

//! A number key in [min, max] (unit, source, doc) that `ref` reads and writes. Both bounds
//! are finite (ScenarioKeys.EveryNumericRangeIsFiniteAndHoldsItsDefault): give each a reason
//! in `source` (a physical limit, a multiple of the thesis's value, what the engines handle).
Key Num(std::string section,
        std::string name,
        std::string unit,
        std::string source,
        std::string doc,
        double min,
        double max,
        DoubleRef ref);
//! A boolean key that `ref` reads and writes.
Key Bool(std::string section, std::string name, std::string source, std::string doc, BoolRef ref);
//! A string key among `choices`, set and read through `set` and `get`.
Key Str(std::string section,
        std::string name,
        std::string source,
        std::string doc,
        std::vector<std::string> choices,
        std::function<void(Scenario&, const std::string&)> set,
        std::function<std::string(const Scenario&)> get);
//! The levels a profile has: constant 1, ramp 2, step 3.
std::size_t LevelCount(model::InfluentProfile p);
//! An [influent] array key: field `f` of each level of the profile, in [0, max].
Key Levels(std::string name, std::string unit, std::string doc, double max, LevelField f);

//! The keys of [run], [influent], [disturbances], [plant], [thesis], [ida], [instruments] and
//! [valve], in the order of docs/scenarios.md.
void AddPlantKeys(std::vector<Key>& k);
//! The keys of [controller], [split], [trigger], [estimator] and [pi], in that order.
void AddControllerKeys(std::vector<Key>& k);

}  // namespace pmbc::scenario::detail
