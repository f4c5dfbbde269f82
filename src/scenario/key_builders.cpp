// The builders of the scenario key registry. [docs/scenarios.md]
#include "scenario/key_builders.hpp"

#include <utility>

#include "io/input_error.hpp"

// Keys are declared with designated initializers that leave the other members at their
// defaults, which is what -Wmissing-field-initializers warns about.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace pmbc::scenario::detail {

Key Num(std::string section,
        std::string name,
        std::string unit,
        std::string source,
        std::string doc,
        double min,
        double max,
        DoubleRef ref) {
  Key k{.section = std::move(section),
        .name = std::move(name),
        .type = ValueType::kNumber,
        .unit = std::move(unit),
        .source = std::move(source),
        .doc = std::move(doc),
        .min = min,
        .max = max};
  k.set = [ref](Scenario& s, const Value& v) { ref(s) = v.number; };
  k.get = [ref](const Scenario& s) {
    Scenario copy = s;
    return nlohmann::ordered_json(ref(copy));
  };
  return k;
}

Key Bool(std::string section, std::string name, std::string source, std::string doc, BoolRef ref) {
  Key k{.section = std::move(section),
        .name = std::move(name),
        .type = ValueType::kBool,
        .source = std::move(source),
        .doc = std::move(doc)};
  k.set = [ref](Scenario& s, const Value& v) { ref(s) = v.boolean; };
  k.get = [ref](const Scenario& s) {
    Scenario copy = s;
    return nlohmann::ordered_json(ref(copy));
  };
  return k;
}

Key Str(std::string section,
        std::string name,
        std::string source,
        std::string doc,
        std::vector<std::string> choices,
        std::function<void(Scenario&, const std::string&)> set,
        std::function<std::string(const Scenario&)> get) {
  Key k{.section = std::move(section),
        .name = std::move(name),
        .type = ValueType::kString,
        .source = std::move(source),
        .doc = std::move(doc),
        .choices = std::move(choices)};
  k.set = [set](Scenario& s, const Value& v) { set(s, v.text); };
  k.get = [get](const Scenario& s) { return nlohmann::ordered_json(get(s)); };
  return k;
}

std::size_t LevelCount(model::InfluentProfile p) {
  switch (p) {
    case model::InfluentProfile::kConstant:
      return 1;
    case model::InfluentProfile::kRamp:
      return 2;
    case model::InfluentProfile::kStep:
      return 3;
  }
  return 1;
}

Key Levels(std::string name, std::string unit, std::string doc, double max, LevelField f) {
  Key k{.section = "influent",
        .name = std::move(name),
        .type = ValueType::kNumbers,
        .unit = std::move(unit),
        .source = "W89 Tables 6.1-6.3; PMBC.BAS main program (step)",
        .doc = std::move(doc),
        .min = 0.0,
        .max = max};
  k.set = [f](Scenario& s, const Value& v) {
    const std::size_t n = LevelCount(s.options.influent.profile);
    if (v.numbers.size() != n) {
      throw io::InputError("needs " + std::to_string(n) +
                           " values for this profile (constant 1, ramp 2: start and end, step 3: "
                           "before, between and after the step times)");
    }
    for (std::size_t i = 0; i < n; ++i) s.options.influent.levels[i].*f = v.numbers[i];
    if (s.options.influent.profile == model::InfluentProfile::kRamp) {
      s.options.influent.levels[2] = s.options.influent.levels[1];
    }
  };
  k.get = [f](const Scenario& s) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    const std::size_t n = LevelCount(s.options.influent.profile);
    for (std::size_t i = 0; i < n; ++i) a.push_back(s.options.influent.levels[i].*f);
    return a;
  };
  return k;
}

}  // namespace pmbc::scenario::detail
