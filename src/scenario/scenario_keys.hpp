// The scenario key registry (internal to src/scenario): every key of a scenario file with its
// section, type, unit, range, choices, source and doc, and how it sets and reads a Scenario.
// scenario.cpp reads files and values through it; ScenarioKeysMarkdown documents it.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/input_error.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::scenario::detail {

enum class ValueType { kNumber, kInteger, kBool, kString, kNumbers };

//! "number", "integer", "boolean", "string" or "array of numbers".
const char* TypeName(ValueType t);

//! A value read from TOML, in the member its key's type names.
struct Value {
  double number = 0.0;
  std::int64_t integer = 0;
  bool boolean = false;
  std::string text;
  std::vector<double> numbers;
};

// One key of a scenario file: where it goes, what it takes, and where its default comes from.
struct Key {
  std::string section;
  std::string name;
  ValueType type = ValueType::kNumber;
  std::string unit;
  std::string source;
  std::string doc;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;
  std::size_t length = 0;  // kNumbers: required length (0: checked by the setter)
  std::function<void(Scenario&, const Value&)> set;
  std::function<nlohmann::ordered_json(const Scenario&)> get;
};

//! Every key, in the order of docs/scenarios.md and of the summary's settings.
const std::vector<Key>& Keys();

//! The key [section] name, or nullptr.
const Key* FindKey(const std::string& section, const std::string& name);

//! A range bound as the errors and docs write it: shortest round-trip text, or inf / -inf.
std::string FormatNumber(double v);

//! Runs fn, turning a std::invalid_argument (a setter's Parse*) into an InputError.
template <typename Fn>
void Rethrowing(Fn fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    throw io::InputError(e.what());
  }
}

}  // namespace pmbc::scenario::detail
