// A study's settings: TOML values as text and labels, the shortcut table, and the expansion
// of a table of settings into scenario keys. [docs/batch.md]
#include "batch/study_settings.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>

#include "io/input_error.hpp"

namespace pmbc::batch {
namespace detail {
namespace {

std::string Shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string TomlString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

}  // namespace

std::string Where(const std::string& source, const toml::node& n) {
  const auto& r = n.source();
  return source + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

std::string TomlText(const toml::node& n, const std::string& where) {
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (auto f = n.as_floating_point()) {
    const double v = f->get();
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string t = Shortest(v);
    if (t.find_first_of(".e") == std::string::npos) t += ".0";
    return t;
  }
  if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
  if (auto s = n.as_string()) return TomlString(s->get());
  if (auto a = n.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out += ", ";
      out += TomlText(*a->get(k), where);
    }
    return out + "]";
  }
  throw io::InputError(where + ": a table, date or time cannot be a setting's value");
}

std::string LabelText(const toml::node& n, const std::string& where) {
  if (auto s = n.as_string()) return s->get();
  if (auto f = n.as_floating_point()) {
    // Shortest round-trip text, without an exponent in the usual range (100000, not 1e+05).
    const double v = f->get();
    const double a = std::abs(v);
    if (v == 0.0 || (a >= 1e-5 && a < 1e15)) {
      char buf[64];
      const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
      return std::string(buf, r.ptr);
    }
    return Shortest(v);
  }
  if (auto a = n.as_array()) {
    std::string out;
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out += '/';
      out += LabelText(*a->get(k), where);
    }
    return out;
  }
  return TomlText(n, where);
}

namespace {

struct Shortcut {
  std::string name;
  std::string keys;      // for docs
  std::string unit_key;  // the key whose unit an axis of this shortcut carries
  std::function<std::vector<std::pair<std::string, std::string>>(const toml::node&,
                                                                 const std::string&)>
      expand;
};

std::vector<std::pair<std::string, std::string>> One(const std::string& key,
                                                     const toml::node& n,
                                                     const std::string& where) {
  return {{key, TomlText(n, where)}};
}

const std::vector<Shortcut>& Shortcuts() {
  auto simple = [](std::string name, std::string key) {
    return Shortcut{name, key, key, [key](const toml::node& n, const std::string& w) {
                      return One(key, n, w);
                    }};
  };
  static const std::vector<Shortcut> list = {
      simple("engine", "run.engine"),
      simple("duration", "run.duration_s"),
      simple("controller", "controller.kind"),
      simple("estimator", "estimator.kind"),
      simple("weights", "estimator.weights"),
      simple("k2", "controller.k2_base"),
      simple("setpoint", "controller.setpoint_ph"),
      simple("trigger", "trigger.kind"),
      simple("sv_threshold", "trigger.sv_threshold"),
      simple("mid_target", "split.mid_target_ph"),
      simple("split_filter", "split.filter"),
      Shortcut{"split",
               "split.mode and split.fixed: a number is a fixed split, \"computed\" the split "
               "calculator",
               "split.fixed",
               [](const toml::node& n,
                  const std::string& w) -> std::vector<std::pair<std::string, std::string>> {
                 if (n.is_string()) return {{"split.mode", TomlText(n, w)}};
                 if (n.is_number())
                   return {{"split.mode", "\"fixed\""}, {"split.fixed", TomlText(n, w)}};
                 throw io::InputError(
                     w + ": key 'split': expected a fixed split (a number) or \"computed\"");
               }},
      simple("mixer_volume", "plant.mixer_volume_l"),
      simple("base_concentration", "plant.base_concentration"),
      simple("ph_out_bias", "instruments.ph_out_bias"),
      simple("af_bias", "instruments.af_bias_lpm"),
      simple("bf_bias", "instruments.bf_bias_lpm"),
  };
  return list;
}

const Shortcut* FindShortcut(const std::string& name) {
  for (const Shortcut& s : Shortcuts()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string ShortcutNames() {
  std::string list;
  for (const Shortcut& s : Shortcuts()) list += (list.empty() ? "" : ", ") + s.name;
  return list;
}

}  // namespace

std::vector<Setting> Expand(const std::string& name,
                            const toml::node& n,
                            const std::string& where) {
  if (name == "run.seed" || name == "run.rng") {
    throw io::InputError(
        where + ": key '" + name +
        "': a study sets seeds and streams itself ([study] seeds and rng), not per case");
  }
  if (name.find('.') != std::string::npos) return {{name, TomlText(n, where), where}};
  const Shortcut* s = FindShortcut(name);
  if (!s) {
    throw io::InputError(
        where + ": unknown key '" + name +
        "'; give a scenario key as section.key (docs/scenarios.md) or a shortcut: " +
        ShortcutNames());
  }
  std::vector<Setting> out;
  for (auto& [k, v] : s->expand(n, where)) out.push_back({k, v, where});
  return out;
}

// Flattens a table of settings into (dotted key, node) pairs; `reserved` top-level keys
// are left out.
void Flatten(const toml::table& t,
             const std::string& prefix,
             const std::string& source,
             const std::set<std::string>& reserved,
             std::vector<Setting>& out) {
  for (const auto& [k, node] : t) {
    const std::string name =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (prefix.empty() && reserved.count(name)) continue;
    if (const toml::table* sub = node.as_table()) {
      Flatten(*sub, name, source, reserved, out);
    } else {
      for (Setting& s : Expand(name, node, Where(source, node))) out.push_back(std::move(s));
    }
  }
}

// The scenario reader's order within one group: the ramp reading, then the profile (which
// loads the thesis's levels), then the rest.
void OrderSettings(std::vector<Setting>& v) {
  auto rank = [](const Setting& s) {
    if (s.key == "influent.ramp_reading") return 0;
    if (s.key == "influent.profile") return 1;
    return 2;
  };
  std::stable_sort(
      v.begin(), v.end(), [&](const Setting& a, const Setting& b) { return rank(a) < rank(b); });
}

void Apply(scenario::Scenario& s, const std::vector<Setting>& settings) {
  for (const Setting& x : settings) scenario::SetScenarioKey(s, x.key, x.value, x.where);
}

}  // namespace detail

std::vector<std::pair<std::string, std::string>> StudyShortcuts() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const detail::Shortcut& s : detail::Shortcuts()) out.emplace_back(s.name, s.keys);
  return out;
}

std::vector<std::pair<std::string, std::string>> StudyShortcutUnitKeys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const detail::Shortcut& s : detail::Shortcuts()) out.emplace_back(s.name, s.unit_key);
  return out;
}

}  // namespace pmbc::batch
