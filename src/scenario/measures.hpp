// The measures of one closed-loop run as batch studies store and compare them: each is a
// column of the results table, named as its key in the run's summary JSON (SummaryJson),
// and read from that JSON, so a batch row and `pmbc run --summary` cannot disagree.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace pmbc::scenario {

//! One measure: its column name and where it is in the summary JSON.
struct Measure {
  std::string name;      //!< column name (the summary key; nested keys joined with '_')
  std::string pointer;   //!< JSON pointer into the summary, e.g. "/engine_counters/steps"
  bool integer = false;  //!< a count (stored as INTEGER), else a REAL
  std::string unit;      //!< for the documentation
  std::string doc;       //!< one line
};

//! Every measure, in column order. [docs/batch.md]
const std::vector<Measure>& Measures();

//! The measure named `name`, or nullptr.
const Measure* FindMeasure(const std::string& name);

//! The names of every measure, comma-separated (for messages).
std::string MeasureNames();

//! The value of measure `m` in a summary, or nullopt when the summary has no such key (a
//! blender measure without a blender) or the value is not a finite number.
std::optional<double> MeasureValue(const nlohmann::ordered_json& summary, const Measure& m);

}  // namespace pmbc::scenario
