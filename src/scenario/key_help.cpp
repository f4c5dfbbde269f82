#include "scenario/key_help.hpp"

#include <stdexcept>

#include "scenario/scenario_keys.hpp"

namespace pmbc::scenario {
namespace {

std::string ValueText(const nlohmann::ordered_json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number()) return detail::FormatNumber(j.get<double>());
  if (j.is_array()) {
    std::string text;
    for (const auto& x : j) {
      if (!text.empty()) text.push_back(',');
      text.append(ValueText(x));
    }
    return text;
  }
  return j.dump();
}

}  // namespace

KeyHelp DescribeKey(const Scenario& sc, const std::string& dotted_key) {
  const std::size_t dot = dotted_key.find('.');
  const detail::Key* key = dot == std::string::npos ? nullptr
                                                    : detail::FindKey(dotted_key.substr(0, dot),
                                                                      dotted_key.substr(dot + 1));
  if (key == nullptr) throw std::invalid_argument("no scenario key '" + dotted_key + "'");
  KeyHelp h;
  switch (key->type) {
    case detail::ValueType::kNumber:
      h.type = "NUMBER";
      break;
    case detail::ValueType::kInteger:
      h.type = "INTEGER";
      break;
    case detail::ValueType::kBool:
      h.type = "BOOL";
      break;
    case detail::ValueType::kString:
      h.type = "NAME";
      break;
    case detail::ValueType::kNumbers:
      h.type = key->length == 3 ? "A,B,C" : "LIST";
      break;
  }
  h.unit = key->unit;
  h.value = ValueText(key->get(sc));
  return h;
}

}  // namespace pmbc::scenario
