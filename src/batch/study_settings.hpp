// A study's settings (internal to src/batch, but for StudyShortcuts): a TOML value as TOML
// text and as a label, the shortcut names of scenario keys, and a table of settings
// flattened into scenario keys in the scenario reader's order. [docs/batch.md]
#pragma once

#include <toml++/toml.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "scenario/scenario.hpp"

namespace pmbc::batch {

//! Shortcut names for axes and case settings, with the keys they set (for docs and errors).
std::vector<std::pair<std::string, std::string>> StudyShortcuts();

//! Each shortcut with the scenario key ("section.key") whose unit labels an axis of it (the
//! key it sets; split: split.fixed).
std::vector<std::pair<std::string, std::string>> StudyShortcutUnitKeys();

namespace detail {

//! "source:line:column" of a node.
std::string Where(const std::string& source, const toml::node& n);

//! A TOML value as TOML text that reads back as the same value (doubles in shortest
//! round-trip form, kept floating point). Throws InputError for a table, date or time.
std::string TomlText(const toml::node& n, const std::string& where);

//! A value's label in results and reports: numbers in shortest form, strings as they are,
//! arrays joined with '/' (the thesis writes weights 0.1/0.4/0.5).
std::string LabelText(const toml::node& n, const std::string& where);

// One scenario setting: a dotted key (or shortcut) and its TOML value text.
struct Setting {
  std::string key;
  std::string value;
  std::string where;
};

//! Checks that `name` (a dotted key or a shortcut) is settable and expands a shortcut.
std::vector<Setting> Expand(const std::string& name, const toml::node& n, const std::string& where);

// Flattens a table of settings into (dotted key, node) pairs; `reserved` top-level keys
// are left out.
void Flatten(const toml::table& t,
             const std::string& prefix,
             const std::string& source,
             const std::set<std::string>& reserved,
             std::vector<Setting>& out);

// The scenario reader's order within one group: the ramp reading, then the profile (which
// loads the thesis's levels), then the rest.
void OrderSettings(std::vector<Setting>& v);

//! Sets every setting on `s` (scenario::SetScenarioKey; call FinishScenario afterwards).
void Apply(scenario::Scenario& s, const std::vector<Setting>& settings);

}  // namespace detail
}  // namespace pmbc::batch
