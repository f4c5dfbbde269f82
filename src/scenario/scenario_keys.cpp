// The scenario key registry: the table of every key of a scenario file (section, name, type,
// unit, range, choices, source, doc) with its setter and getter, made of the plant's keys
// (scenario_keys_plant.cpp) and the controller's (scenario_keys_controller.cpp).
// [docs/scenarios.md]
#include "scenario/scenario_keys.hpp"

#include <charconv>
#include <cmath>

#include "scenario/key_builders.hpp"

namespace pmbc::scenario::detail {
namespace {

std::vector<Key> MakeKeys() {
  std::vector<Key> k;
  AddPlantKeys(k);
  AddControllerKeys(k);
  return k;
}

}  // namespace

const char* TypeName(ValueType t) {
  switch (t) {
    case ValueType::kNumber:
      return "number";
    case ValueType::kInteger:
      return "integer";
    case ValueType::kBool:
      return "boolean";
    case ValueType::kString:
      return "string";
    case ValueType::kNumbers:
      return "array of numbers";
  }
  return "?";
}

const std::vector<Key>& Keys() {
  static const std::vector<Key> keys = MakeKeys();
  return keys;
}

const Key* FindKey(const std::string& section, const std::string& name) {
  for (const Key& k : Keys()) {
    if (k.section == section && k.name == name) return &k;
  }
  return nullptr;
}

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace pmbc::scenario::detail
