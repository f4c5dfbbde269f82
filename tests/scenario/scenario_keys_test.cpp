// The key registry's ranges: every numeric key (number, integer, array of numbers) has a
// finite range that holds its default, so a new key declared with an infinite range, or
// with a default outside it, fails the suite (issue 19: no infinity accepted anywhere).
#include "scenario/scenario_keys.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "scenario/scenario.hpp"

namespace pmbc::scenario {
namespace {

using detail::Key;
using detail::Keys;
using detail::ValueType;

bool IsNumeric(const Key& k) {
  return k.type == ValueType::kNumber || k.type == ValueType::kInteger ||
         k.type == ValueType::kNumbers;
}

// The defaults of every built-in scenario and a ramp, as the summaries print them. A
// default that is unset (pi.kc, pi.ti_s, pi.tauc_s: NaN, tuned; ida.max_step_s: inf, no
// cap) prints as null and is not a value a file can give.
void ExpectDefaultInside(const Key& k, const Scenario& s, const std::string& scenario) {
  const nlohmann::ordered_json v = k.get(s);
  auto check = [&](const nlohmann::ordered_json& x) {
    ASSERT_TRUE(x.is_number()) << k.section << "." << k.name << " in " << scenario;
    const double d = x.get<double>();
    if (!std::isfinite(d)) return;  // unset: null in the summary
    EXPECT_TRUE(d >= k.min && d <= k.max)
        << k.section << "." << k.name << ": the default " << d << " of " << scenario
        << " is outside " << k.min << " to " << k.max;
  };
  if (v.is_array()) {
    for (const auto& x : v) check(x);
  } else {
    check(v);
  }
}

TEST(ScenarioKeys, EveryNumericRangeIsFiniteAndHoldsItsDefault) {
  int numeric = 0;
  for (const Key& k : Keys()) {
    if (!IsNumeric(k)) continue;
    ++numeric;
    EXPECT_TRUE(std::isfinite(k.min) && std::isfinite(k.max))
        << k.section << "." << k.name << ": range " << k.min << " to " << k.max
        << " is not finite; give it a physical bound and its reason in the key's source";
    EXPECT_LE(k.min, k.max) << k.section << "." << k.name;
    for (const char* name : {"regulatory", "step", "ramp"}) {
      ExpectDefaultInside(k, BuiltinScenario(name), name);
    }
  }
  EXPECT_GT(numeric, 50) << "the registry lost its numeric keys";
}

TEST(ScenarioKeys, InfinityAndNanAreOutsideEveryNumericRange) {
  for (const Key& k : Keys()) {
    if (k.type != ValueType::kNumber && k.type != ValueType::kNumbers) continue;
    const std::string dotted = k.section + "." + k.name;
    for (const char* text : {"inf", "-inf", "nan"}) {
      Scenario s = BuiltinScenario("step");
      // Through a stream: GCC 12's -Wrestrict misreads std::string's operator+ here.
      std::ostringstream os;
      if (k.type == ValueType::kNumbers) {
        os << '[' << text << ", " << text << ", " << text << ']';
      } else {
        os << text;
      }
      const std::string value = os.str();
      try {
        SetScenarioKey(s, dotted, value, "--flag");
        ADD_FAILURE() << dotted << " = " << value << " was accepted";
      } catch (const io::InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("--flag: key '" + dotted + "': ", 0), 0u) << msg;
      }
    }
  }
}

// ScenarioKeyUnits (pmbc plot's axis labels): one entry per key, as section.key, with the
// registry's unit ("-" for none), in the registry's order.
TEST(ScenarioKeyUnits, EveryKeyDottedWithItsUnit) {
  const auto units = ScenarioKeyUnits();
  ASSERT_EQ(units.size(), Keys().size());
  for (std::size_t i = 0; i < units.size(); ++i) {
    const Key& k = Keys()[i];
    EXPECT_EQ(units[i].first, k.section + "." + k.name);
    EXPECT_EQ(units[i].second, k.unit.empty() ? "-" : k.unit);
  }
  auto unit_of = [&units](const std::string& key) {
    for (const auto& [name, unit] : units) {
      if (name == key) return unit;
    }
    return std::string("(missing)");
  };
  EXPECT_EQ(unit_of("controller.setpoint_ph"), "pH");
  EXPECT_EQ(unit_of("controller.base_flow_max_lpm"), "L/min");
}

}  // namespace
}  // namespace pmbc::scenario
