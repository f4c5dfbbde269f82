#include "study.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <functional>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "cli_error.hpp"
#include "measures.hpp"

namespace pmbc::app {
namespace {

constexpr std::size_t kMaxPoints = 100000;
constexpr std::size_t kMaxCases = 1000000;
constexpr std::int64_t kMaxSeed = 9007199254740992LL;  // 2^53, the scenario's seed range

std::string Where(const std::string& source, const toml::node& n) {
  const auto& r = n.source();
  return source + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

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

// A TOML value as TOML text that reads back as the same value (doubles in shortest
// round-trip form, kept floating point).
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
  throw InputError(where + ": a table, date or time cannot be a setting's value");
}

// A value's label in results and reports: numbers in shortest form, strings as they are,
// arrays joined with '/' (the thesis writes weights 0.1/0.4/0.5).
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

void CheckLabel(const std::string& label, const std::string& where, const std::string& what) {
  if (label.empty()) throw InputError(where + ": " + what + " is empty; give it a name");
  if (label.find_first_of(",\n\r") != std::string::npos) {
    throw InputError(where + ": " + what + " '" + label +
                     "' holds a comma or a line break, which a CSV cell cannot; rename it");
  }
  if (label.front() == ' ' || label.front() == '\t' || label.back() == ' ' || label.back() == '\t') {
    throw InputError(where + ": " + what + " '" + label + "' begins or ends with a space; remove it");
  }
}

// Names a coordinate or axis may not take: the results' own columns.
bool ReservedName(const std::string& name) {
  static const std::set<std::string> reserved = {
      "case", "case_id", "case_index", "seed", "seed_index", "rng", "status", "error",
      "pmbc_version", "settings", "summary", "coordinates", "scenario_base"};
  return reserved.count(name) > 0 || FindMeasure(name) != nullptr;
}

struct Shortcut {
  std::string name;
  std::string keys;  // for docs
  std::function<std::vector<std::pair<std::string, std::string>>(const toml::node&, const std::string&)> expand;
};

std::vector<std::pair<std::string, std::string>> One(const std::string& key, const toml::node& n,
                                                     const std::string& where) {
  return {{key, TomlText(n, where)}};
}

const std::vector<Shortcut>& Shortcuts() {
  auto simple = [](std::string name, std::string key) {
    return Shortcut{name, key, [key](const toml::node& n, const std::string& w) { return One(key, n, w); }};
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
      Shortcut{"split", "split.mode and split.fixed: a number is a fixed split, \"computed\" the split calculator",
               [](const toml::node& n, const std::string& w) -> std::vector<std::pair<std::string, std::string>> {
                 if (n.is_string()) return {{"split.mode", TomlText(n, w)}};
                 if (n.is_number()) return {{"split.mode", "\"fixed\""}, {"split.fixed", TomlText(n, w)}};
                 throw InputError(w + ": key 'split': expected a fixed split (a number) or \"computed\"");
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

// One scenario setting: a dotted key (or shortcut) and its TOML value text.
struct Setting {
  std::string key;
  std::string value;
  std::string where;
};

// Checks that `name` is settable and expands a shortcut.
std::vector<Setting> Expand(const std::string& name, const toml::node& n, const std::string& where) {
  if (name == "run.seed" || name == "run.rng") {
    throw InputError(where + ": key '" + name +
                     "': a study sets seeds and streams itself ([study] seeds and rng), not per case");
  }
  if (name.find('.') != std::string::npos) return {{name, TomlText(n, where), where}};
  const Shortcut* s = FindShortcut(name);
  if (!s) {
    throw InputError(where + ": unknown key '" + name +
                     "'; give a scenario key as section.key (docs/scenarios.md) or a shortcut: " +
                     ShortcutNames());
  }
  std::vector<Setting> out;
  for (auto& [k, v] : s->expand(n, where)) out.push_back({k, v, where});
  return out;
}

// Flattens a table of settings into (dotted key, node) pairs; `reserved` top-level keys
// are left out.
void Flatten(const toml::table& t, const std::string& prefix, const std::string& source,
             const std::set<std::string>& reserved, std::vector<Setting>& out) {
  for (const auto& [k, node] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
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
  std::stable_sort(v.begin(), v.end(), [&](const Setting& a, const Setting& b) { return rank(a) < rank(b); });
}

void Apply(Scenario& s, const std::vector<Setting>& settings) {
  for (const Setting& x : settings) SetScenarioKey(s, x.key, x.value, x.where);
}

void CheckKeys(const toml::table& t, const std::string& source, const std::string& table_name,
               const std::set<std::string>& known) {
  for (const auto& [k, node] : t) {
    const std::string name(k.str());
    if (!known.count(name)) {
      std::string list;
      for (const std::string& n : known) list += (list.empty() ? "" : ", ") + n;
      const auto& r = k.source();
      const std::string at = r.begin.line > 0 ? source + ":" + std::to_string(r.begin.line) + ":" +
                                                    std::to_string(r.begin.column)
                                              : Where(source, node);
      throw InputError(at + ": unknown key '" + name + "' in " + table_name +
                       "; its keys are: " + list + " (docs/batch.md)");
    }
  }
}

std::string RequireString(const toml::table& t, const std::string& key, const std::string& source,
                          const std::string& where_table) {
  const toml::node* n = t.get(key);
  if (!n) throw InputError(where_table + ": missing key '" + key + "'");
  auto s = n->as_string();
  if (!s) throw InputError(Where(source, *n) + ": key '" + key + "': expected a string");
  return s->get();
}

std::uint32_t QBasicState(std::int64_t seed) {
  return model::QBasicRandom(static_cast<double>(seed)).state();
}

// Loads a base scenario (built-in name or file relative to `folder`), cached.
class BaseLoader {
 public:
  explicit BaseLoader(std::string folder) : folder_(std::move(folder)) {}
  const Scenario& Get(const std::string& base, const std::string& where) {
    auto it = cache_.find(base);
    if (it != cache_.end()) return it->second;
    Scenario s;
    if (IsBuiltinScenario(base)) {
      s = BuiltinScenario(base);
    } else {
      std::filesystem::path p(base);
      if (p.is_relative() && !folder_.empty()) p = std::filesystem::path(folder_) / p;
      if (!std::filesystem::is_regular_file(p)) {
        throw InputError(where + ": scenario '" + base + "' is neither a built-in (regulatory, step, ramp) nor a file (looked for '" +
                         p.string() + "'; paths are relative to the study file's folder)");
      }
      s = LoadScenarioFile(p.string());
    }
    return cache_.emplace(base, std::move(s)).first->second;
  }

 private:
  std::string folder_;
  std::map<std::string, Scenario> cache_;
};

std::string SettingsKey(const Scenario& s) {
  nlohmann::ordered_json j = ScenarioSettings(s);
  j["run"].erase("seed");
  j["run"].erase("rng");
  return j.dump();
}

}  // namespace

std::uint64_t SplitMix64(std::uint64_t master, std::uint64_t i) {
  std::uint64_t z = master + (i + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string Fnv1a64Hex(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::int64_t> DerivedSeeds(model::RandomKind kind, std::uint64_t master, int count) {
  std::vector<std::int64_t> seeds;
  std::set<std::uint64_t> seen;  // pcg64: seeds; qbasic: RANDOMIZE states
  for (std::uint64_t j = 0; static_cast<int>(seeds.size()) < count; ++j) {
    const std::int64_t s53 = static_cast<std::int64_t>(SplitMix64(master, j) >> 11);
    if (kind == model::RandomKind::kPcg64) {
      if (seen.insert(static_cast<std::uint64_t>(s53)).second) seeds.push_back(s53);
    } else {
      if (seen.size() >= 65536) {
        throw std::invalid_argument("RANDOMIZE reaches only 65,536 states; ask for fewer qbasic seeds");
      }
      const std::int64_t s = s53 % 1000000;
      if (seen.insert(QBasicState(s)).second) seeds.push_back(s);
    }
  }
  return seeds;
}

std::vector<std::pair<std::string, std::string>> StudyShortcuts() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Shortcut& s : Shortcuts()) out.emplace_back(s.name, s.keys);
  return out;
}

std::vector<std::string> Study::CoordinateNames() const {
  std::vector<std::string> names;
  if (!case_labels.empty()) names.push_back("case");
  for (const StudyAxis& a : axes) names.push_back(a.name);
  return names;
}

std::string Study::CaseKey(const StudyCase& c) const {
  const StudyPoint& p = points[static_cast<std::size_t>(c.point)];
  nlohmann::ordered_json coord = nlohmann::ordered_json::object();
  for (const auto& [name, label] : p.coordinates) coord[name] = label;
  return "{\"coordinates\":" + coord.dump() + ",\"seed_index\":" + std::to_string(c.seed_index) +
         ",\"seed\":" + std::to_string(seeds[static_cast<std::size_t>(c.seed_index)]) + ",\"rng\":\"" +
         model::ToString(rng) + "\",\"settings\":" + p.settings_key + "}";
}

Scenario Study::CaseScenario(const StudyCase& c) const {
  Scenario s = points[static_cast<std::size_t>(c.point)].scenario;
  s.seed = seeds[static_cast<std::size_t>(c.seed_index)];
  s.rng = rng;
  FinishScenario(s);
  return s;
}

nlohmann::ordered_json Study::Design() const {
  nlohmann::ordered_json j;
  j["name"] = name;
  j["base"] = base;
  j["cases"] = case_labels;
  nlohmann::ordered_json axes_json = nlohmann::ordered_json::array();
  for (const StudyAxis& a : axes) {
    axes_json.push_back({{"name", a.name}, {"key", a.key}, {"values", a.labels}});
  }
  j["axes"] = axes_json;
  j["seeds"] = seeds;
  j["seeds_rule"] = seeds_rule;
  j["rng"] = model::ToString(rng);
  j["measures"] = measures;
  j["case_count"] = cases.size();
  return j;
}

Study LoadStudyFile(const std::string& path) {
  if (std::filesystem::is_directory(path)) {
    throw InputError(path + ": is a folder, not a file; give the path of a study .toml file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read study file '" + path + "'; give the path of a study .toml file");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return ParseStudy(text.str(), path, folder);
}

Study ParseStudy(const std::string& text, const std::string& source, const std::string& folder) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& r = e.source();
    throw InputError(source + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column) +
                     ": malformed TOML: " + std::string(e.description()));
  }
  CheckKeys(root, source, "the study file", {"study", "set", "axis", "case"});
  Study st;
  st.file = source;
  st.text = text;

  // [study]
  const toml::table* head = root["study"].as_table();
  if (!head) {
    throw InputError(source + ": missing [study] table (name, base, seeds, rng, measures; docs/batch.md)");
  }
  const std::string head_where = Where(source, *head);
  CheckKeys(*head, source, "[study]", {"name", "description", "base", "seeds", "rng", "measures"});
  st.name = head->get("name") ? RequireString(*head, "name", source, head_where)
                              : std::filesystem::path(source).stem().string();
  if (head->get("description")) (void)RequireString(*head, "description", source, head_where);
  st.base = head->get("base") ? RequireString(*head, "base", source, head_where) : "step";
  const std::string base_where = head->get("base") ? Where(source, *head->get("base")) : head_where;

  // Seeds and the stream.
  StudyRng rng_rule = StudyRng::kAuto;
  if (const toml::node* r = head->get("rng")) {
    const auto s = r->as_string();
    const std::string v = s ? s->get() : "";
    if (v == "auto") rng_rule = StudyRng::kAuto;
    else if (v == "qbasic") rng_rule = StudyRng::kQBasic;
    else if (v == "pcg64") rng_rule = StudyRng::kPcg64;
    else throw InputError(Where(source, *r) + ": key 'study.rng': expected \"auto\", \"qbasic\" or \"pcg64\"");
  }
  const toml::node* seeds_node = head->get("seeds");
  if (!seeds_node) {
    throw InputError(head_where + ": missing key 'seeds': a list ([137, 747, 274, 3117]) or {count = 30, master = 1}");
  }
  const std::string seeds_where = Where(source, *seeds_node);
  auto pick = [&](std::size_t n) {
    if (rng_rule == StudyRng::kQBasic) return model::RandomKind::kQBasic;
    if (rng_rule == StudyRng::kPcg64) return model::RandomKind::kPcg64;
    return n <= static_cast<std::size_t>(kMaxQBasicSeeds) ? model::RandomKind::kQBasic : model::RandomKind::kPcg64;
  };
  if (const toml::array* list = seeds_node->as_array()) {
    if (list->empty()) throw InputError(seeds_where + ": key 'study.seeds': the list is empty");
    st.seeds_rule = nlohmann::ordered_json::array();
    for (const toml::node& e : *list) {
      auto i = e.as_integer();
      if (!i || i->get() < 0 || i->get() > kMaxSeed) {
        throw InputError(Where(source, e) + ": key 'study.seeds': each seed must be a whole number from 0 to 2^53");
      }
      if (std::find(st.seeds.begin(), st.seeds.end(), i->get()) != st.seeds.end()) {
        throw InputError(Where(source, e) + ": key 'study.seeds': seed " + std::to_string(i->get()) + " appears twice");
      }
      st.seeds.push_back(i->get());
      st.seeds_rule.push_back(i->get());
    }
    st.rng = pick(st.seeds.size());
    if (st.rng == model::RandomKind::kQBasic) {
      std::map<std::uint32_t, std::int64_t> states;
      for (std::int64_t s : st.seeds) {
        auto [it, fresh] = states.emplace(QBasicState(s), s);
        if (!fresh) {
          throw InputError(seeds_where + ": key 'study.seeds': seeds " + std::to_string(it->second) + " and " +
                           std::to_string(s) + " give the same QuickBASIC RANDOMIZE state (SPEC 1.6); drop one");
        }
      }
    }
  } else if (const toml::table* rule = seeds_node->as_table()) {
    CheckKeys(*rule, source, "study.seeds", {"count", "master"});
    const toml::node* count = rule->get("count");
    const toml::node* master = rule->get("master");
    if (!count || !master) throw InputError(seeds_where + ": key 'study.seeds': give both count and master");
    auto c = count->as_integer();
    auto m = master->as_integer();
    if (!c || c->get() < 1 || c->get() > 1000000) {
      throw InputError(Where(source, *count) + ": key 'study.seeds.count': expected a whole number from 1 to 1000000");
    }
    if (!m || m->get() < 0) {
      throw InputError(Where(source, *master) + ": key 'study.seeds.master': expected a whole number >= 0");
    }
    st.rng = pick(static_cast<std::size_t>(c->get()));
    if (st.rng == model::RandomKind::kQBasic && c->get() > 65536) {
      throw InputError(Where(source, *count) + ": key 'study.seeds.count': RANDOMIZE reaches only 65,536 states; use rng = \"pcg64\"");
    }
    st.seeds = DerivedSeeds(st.rng, static_cast<std::uint64_t>(m->get()), static_cast<int>(c->get()));
    st.seeds_rule = {{"count", c->get()}, {"master", m->get()}};
  } else {
    throw InputError(seeds_where + ": key 'study.seeds': expected a list of seeds or {count = N, master = M}");
  }

  // Measures.
  if (const toml::node* mnode = head->get("measures")) {
    const toml::array* a = mnode->as_array();
    if (!a || a->empty()) {
      throw InputError(Where(source, *mnode) + ": key 'study.measures': expected a non-empty list of measure names");
    }
    for (const toml::node& e : *a) {
      auto s = e.as_string();
      if (!s || !FindMeasure(s->get())) {
        throw InputError(Where(source, e) + ": key 'study.measures': " + (s ? "'" + s->get() + "'" : std::string("a value")) +
                         " is not a measure; measures are: " + MeasureNames());
      }
      if (std::find(st.measures.begin(), st.measures.end(), s->get()) != st.measures.end()) {
        throw InputError(Where(source, e) + ": key 'study.measures': '" + s->get() + "' appears twice");
      }
      st.measures.push_back(s->get());
    }
  } else {
    for (const Measure& m : Measures()) st.measures.push_back(m.name);
  }

  // [set]: settings of every case.
  std::vector<Setting> common;
  if (const toml::node* set = root.get("set")) {
    const toml::table* t = set->as_table();
    if (!t) throw InputError(Where(source, *set) + ": 'set' must be a table of scenario keys");
    Flatten(*t, "", source, {}, common);
    OrderSettings(common);
  }

  // [[axis]]
  bool scenario_axis = false;
  if (const toml::node* axes = root.get("axis")) {
    const toml::array* a = axes->as_array();
    if (!a || !a->is_array_of_tables()) {
      throw InputError(Where(source, *axes) + ": 'axis' must be [[axis]] tables (key, values)");
    }
    for (const toml::node& an : *a) {
      const toml::table& t = *an.as_table();
      const std::string where = Where(source, an);
      CheckKeys(t, source, "[[axis]]", {"key", "values", "name", "labels"});
      StudyAxis axis;
      axis.key = RequireString(t, "key", source, where);
      axis.name = t.get("name") ? RequireString(t, "name", source, where) : axis.key;
      CheckLabel(axis.name, where, "axis name");
      if (ReservedName(axis.name)) {
        throw InputError(where + ": axis name '" + axis.name +
                         "' is a column of the results already; give the axis a name = \"...\"");
      }
      for (const StudyAxis& other : st.axes) {
        if (other.name == axis.name) throw InputError(where + ": a second axis named '" + axis.name + "'; give it another name");
      }
      const toml::node* values = t.get("values");
      if (!values || !values->as_array() || values->as_array()->empty()) {
        throw InputError(where + ": axis '" + axis.name + "': expected values = [...], a non-empty list");
      }
      const toml::array& vals = *values->as_array();
      const toml::array* labels = t.get("labels") ? t.get("labels")->as_array() : nullptr;
      if (t.get("labels") && (!labels || labels->size() != vals.size())) {
        throw InputError(Where(source, *t.get("labels")) + ": axis '" + axis.name +
                         "': labels must be a list of strings, one per value (" + std::to_string(vals.size()) + ")");
      }
      if (axis.key == "scenario") scenario_axis = true;
      for (std::size_t k = 0; k < vals.size(); ++k) {
        const toml::node& v = *vals.get(k);
        const std::string vwhere = Where(source, v);
        std::string label;
        if (labels) {
          auto ls = labels->get(k)->as_string();
          if (!ls) throw InputError(Where(source, *labels->get(k)) + ": axis '" + axis.name + "': a label must be a string");
          label = ls->get();
        } else {
          label = LabelText(v, vwhere);
        }
        CheckLabel(label, vwhere, "the label of value " + std::to_string(k + 1) + " of axis '" + axis.name + "'");
        if (std::find(axis.labels.begin(), axis.labels.end(), label) != axis.labels.end()) {
          throw InputError(vwhere + ": axis '" + axis.name + "': two values have the label '" + label +
                           "'; values of an axis must differ (or give labels = [...])");
        }
        if (axis.key == "scenario") {
          auto s = v.as_string();
          if (!s) throw InputError(vwhere + ": axis 'scenario': expected a built-in name or a scenario file path");
          axis.values.push_back(s->get());
        } else {
          axis.values.push_back(TomlText(v, vwhere));
        }
        axis.labels.push_back(label);
      }
      st.axes.push_back(std::move(axis));
    }
  }

  // [[case]]
  struct CaseSpec {
    std::string label;
    std::string scenario;  // "" = the study's base
    std::string scenario_where;
    std::vector<Setting> settings;
  };
  std::vector<CaseSpec> specs;
  if (const toml::node* cases = root.get("case")) {
    const toml::array* a = cases->as_array();
    if (!a || !a->is_array_of_tables()) {
      throw InputError(Where(source, *cases) + ": 'case' must be [[case]] tables (label, scenario, settings)");
    }
    for (const toml::node& cn : *a) {
      const toml::table& t = *cn.as_table();
      const std::string where = Where(source, cn);
      CaseSpec spec;
      spec.label = RequireString(t, "label", source, where);
      CheckLabel(spec.label, where, "case label");
      for (const CaseSpec& other : specs) {
        if (other.label == spec.label) throw InputError(where + ": a second case labelled '" + spec.label + "'");
      }
      if (const toml::node* sc = t.get("scenario")) {
        spec.scenario = RequireString(t, "scenario", source, where);
        spec.scenario_where = Where(source, *sc);
        if (scenario_axis) {
          throw InputError(spec.scenario_where + ": a case sets the scenario and an axis sweeps it; use one or the other");
        }
      }
      Flatten(t, "", source, {"label", "scenario"}, spec.settings);
      OrderSettings(spec.settings);
      st.case_labels.push_back(spec.label);
      specs.push_back(std::move(spec));
    }
  }
  if (specs.empty()) specs.push_back(CaseSpec{});

  // The axes' settings per value (parsed once).
  std::vector<std::vector<std::vector<Setting>>> axis_values;  // [axis][value] -> settings
  if (const toml::node* axes = root.get("axis")) {
    const toml::array& a = *axes->as_array();
    for (std::size_t ai = 0; ai < a.size(); ++ai) {
      const toml::table& t = *a.get(ai)->as_table();
      const toml::array& vals = *t.get("values")->as_array();
      std::vector<std::vector<Setting>> per_value;
      for (const toml::node& v : vals) {
        if (st.axes[ai].key == "scenario") {
          per_value.push_back({});
        } else {
          per_value.push_back(Expand(st.axes[ai].key, v, Where(source, v)));
        }
      }
      axis_values.push_back(std::move(per_value));
    }
  }

  // Expansion: cases x axis 1 x ... x axis n (the last axis fastest); seeds per point.
  std::size_t combos = 1;
  for (const StudyAxis& a : st.axes) {
    combos *= a.values.size();
    if (combos * specs.size() > kMaxPoints) {
      throw InputError(source + ": the study has more than " + std::to_string(kMaxPoints) +
                       " settings (cases x axis values); split it into smaller studies");
    }
  }
  if (combos * specs.size() * st.seeds.size() > kMaxCases) {
    throw InputError(source + ": the study has more than " + std::to_string(kMaxCases) +
                     " cases (settings x seeds); split it into smaller studies");
  }
  BaseLoader loader(folder);
  for (const CaseSpec& spec : specs) {
    for (std::size_t combo = 0; combo < combos; ++combo) {
      // Odometer: value index of each axis, the last axis fastest.
      std::vector<std::size_t> idx(st.axes.size());
      std::size_t rest = combo;
      for (std::size_t ai = st.axes.size(); ai-- > 0;) {
        idx[ai] = rest % st.axes[ai].values.size();
        rest /= st.axes[ai].values.size();
      }
      StudyPoint p;
      p.case_label = spec.label;
      if (!specs.front().label.empty()) p.coordinates.emplace_back("case", spec.label);
      p.base = spec.scenario.empty() ? st.base : spec.scenario;
      std::string base_at = spec.scenario.empty() ? base_where : spec.scenario_where;
      for (std::size_t ai = 0; ai < st.axes.size(); ++ai) {
        p.coordinates.emplace_back(st.axes[ai].name, st.axes[ai].labels[idx[ai]]);
        if (st.axes[ai].key == "scenario") {
          p.base = st.axes[ai].values[idx[ai]];
          base_at = source + ": axis 'scenario'";
        }
      }
      p.scenario = loader.Get(p.base, base_at);
      std::string label;
      for (const auto& [n, v] : p.coordinates) label += (label.empty() ? "" : ", ") + n + "=" + v;
      try {
        Apply(p.scenario, common);
        Apply(p.scenario, spec.settings);
        for (std::size_t ai = 0; ai < st.axes.size(); ++ai) Apply(p.scenario, axis_values[ai][idx[ai]]);
        p.scenario.seed = 0;
        p.scenario.rng = model::RandomKind::kQBasic;
        FinishScenario(p.scenario);
        if (auto err = control::Validate(p.scenario.options)) throw InputError(*err);
      } catch (const InputError& e) {
        const std::string msg = e.what();
        if (msg.rfind(source, 0) == 0) throw;
        throw InputError(source + ": case " + (label.empty() ? "(base)" : label) + ": " + msg);
      }
      p.settings_key = SettingsKey(p.scenario);
      st.points.push_back(std::move(p));
    }
  }
  for (std::size_t pi = 0; pi < st.points.size(); ++pi) {
    for (std::size_t si = 0; si < st.seeds.size(); ++si) {
      StudyCase c;
      c.index = static_cast<int>(st.cases.size());
      c.point = static_cast<int>(pi);
      c.seed_index = static_cast<int>(si);
      c.id = Fnv1a64Hex(st.CaseKey(c));
      st.cases.push_back(std::move(c));
    }
  }
  std::set<std::string> ids;
  for (const StudyCase& c : st.cases) {
    if (!ids.insert(c.id).second) {
      throw InputError(source + ": two cases have the same id " + c.id + " (a hash collision); rename a case");
    }
  }
  std::string h = "pmbc-study-v1\n" + st.name + "\n";
  for (const std::string& m : st.measures) h += m + ",";
  h += "\n";
  for (const StudyCase& c : st.cases) h += c.id + "\n";
  st.hash = Fnv1a64Hex(h);
  return st;
}

}  // namespace pmbc::app
