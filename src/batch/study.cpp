// Studies: the study file's reader (the [study] table, seeds, measures, [[case]] tables,
// axes) and its expansion into points and cases. [docs/batch.md]
#include "batch/study.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "batch/study_settings.hpp"
#include "io/input_error.hpp"
#include "io/paths.hpp"
#include "io/provenance.hpp"
#include "scenario/measures.hpp"

namespace pmbc::batch {
namespace {

using detail::Apply;
using detail::Expand;
using detail::Flatten;
using detail::LabelText;
using detail::OrderSettings;
using detail::Setting;
using detail::TomlText;
using detail::Where;

constexpr std::size_t kMaxPoints = 100000;
constexpr std::size_t kMaxCases = 1000000;
constexpr std::int64_t kMaxSeed = 9007199254740992LL;  // 2^53, the scenario's seed range

void CheckLabel(const std::string& label, const std::string& where, const std::string& what) {
  if (label.empty()) throw io::InputError(where + ": " + what + " is empty; give it a name");
  if (label.find_first_of(",\n\r") != std::string::npos) {
    throw io::InputError(where + ": " + what + " '" + label +
                         "' holds a comma or a line break, which a CSV cell cannot; rename it");
  }
  if (label.front() == ' ' || label.front() == '\t' || label.back() == ' ' ||
      label.back() == '\t') {
    throw io::InputError(where + ": " + what + " '" + label +
                         "' begins or ends with a space; remove it");
  }
}

// Names a coordinate or axis may not take: the results' own columns.
bool ReservedName(const std::string& name) {
  static const std::set<std::string> reserved = {"case",
                                                 "case_id",
                                                 "case_index",
                                                 "seed",
                                                 "seed_index",
                                                 "rng",
                                                 "status",
                                                 "error",
                                                 "pmbc_version",
                                                 "settings",
                                                 "summary",
                                                 "coordinates",
                                                 "scenario_base"};
  return reserved.count(name) > 0 || io::IsProvenanceKey(name) ||
         scenario::FindMeasure(name) != nullptr;
}

void CheckKeys(const toml::table& t,
               const std::string& source,
               const std::string& table_name,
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
      throw io::InputError(at + ": unknown key '" + name + "' in " + table_name +
                           "; its keys are: " + list + " (docs/batch.md)");
    }
  }
}

std::string RequireString(const toml::table& t,
                          const std::string& key,
                          const std::string& source,
                          const std::string& where_table) {
  const toml::node* n = t.get(key);
  if (!n) throw io::InputError(where_table + ": missing key '" + key + "'");
  auto s = n->as_string();
  if (!s) throw io::InputError(Where(source, *n) + ": key '" + key + "': expected a string");
  return s->get();
}

// Loads a base scenario (built-in name or file relative to `folder`), cached.
class BaseLoader {
 public:
  explicit BaseLoader(std::string folder) : folder_(std::move(folder)) {}
  const scenario::Scenario& Get(const std::string& base, const std::string& where) {
    auto it = cache_.find(base);
    if (it != cache_.end()) return it->second;
    scenario::Scenario s;
    if (scenario::IsBuiltinScenario(base)) {
      s = scenario::BuiltinScenario(base);
    } else {
      std::filesystem::path p(base);
      if (p.is_relative() && !folder_.empty()) p = std::filesystem::path(folder_) / p;
      if (!std::filesystem::is_regular_file(p)) {
        throw io::InputError(
            where + ": scenario '" + base +
            "' is neither a built-in (regulatory, step, ramp) nor a file (looked for '" +
            p.string() + "'; paths are relative to the study file's folder)");
      }
      s = scenario::LoadScenarioFile(p.string());
    }
    return cache_.emplace(base, std::move(s)).first->second;
  }

 private:
  std::string folder_;
  std::map<std::string, scenario::Scenario> cache_;
};

std::string SettingsKey(const scenario::Scenario& s) {
  nlohmann::ordered_json j = scenario::ScenarioSettings(s);
  j["run"].erase("seed");
  j["run"].erase("rng");
  return j.dump();
}

}  // namespace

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
         ",\"seed\":" + std::to_string(seeds[static_cast<std::size_t>(c.seed_index)]) +
         ",\"rng\":\"" + model::ToString(rng) + "\",\"settings\":" + p.settings_key + "}";
}

scenario::Scenario Study::CaseScenario(const StudyCase& c) const {
  scenario::Scenario s = points[static_cast<std::size_t>(c.point)].scenario;
  s.seed = seeds[static_cast<std::size_t>(c.seed_index)];
  s.rng = rng;
  scenario::FinishScenario(s);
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
    throw io::InputError(path + ": is a folder, not a file; give the path of a study .toml file");
  }
  // A FIFO or a device is refused before it is opened (a FIFO would block the batch).
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) io::CheckInputFile({"study file", path});
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw io::InputError("cannot read study file '" + path +
                         "'; give the path of a study .toml file");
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
    throw io::InputError(source + ":" + std::to_string(r.begin.line) + ":" +
                         std::to_string(r.begin.column) +
                         ": malformed TOML: " + std::string(e.description()));
  }
  CheckKeys(root, source, "the study file", {"study", "set", "axis", "case"});
  Study st;
  st.file = source;
  st.text = text;

  // [study]
  const toml::table* head = root["study"].as_table();
  if (!head) {
    throw io::InputError(
        source + ": missing [study] table (name, base, seeds, rng, measures; docs/batch.md)");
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
    if (v == "auto")
      rng_rule = StudyRng::kAuto;
    else if (v == "qbasic")
      rng_rule = StudyRng::kQBasic;
    else if (v == "pcg64")
      rng_rule = StudyRng::kPcg64;
    else
      throw io::InputError(Where(source, *r) +
                           ": key 'study.rng': expected \"auto\", \"qbasic\" or \"pcg64\"");
  }
  const toml::node* seeds_node = head->get("seeds");
  if (!seeds_node) {
    throw io::InputError(
        head_where +
        ": missing key 'seeds': a list ([137, 747, 274, 3117]) or {count = 30, master = 1}");
  }
  const std::string seeds_where = Where(source, *seeds_node);
  auto pick = [&](std::size_t n) {
    if (rng_rule == StudyRng::kQBasic) return model::RandomKind::kQBasic;
    if (rng_rule == StudyRng::kPcg64) return model::RandomKind::kPcg64;
    return n <= static_cast<std::size_t>(kMaxQBasicSeeds) ? model::RandomKind::kQBasic
                                                          : model::RandomKind::kPcg64;
  };
  if (const toml::array* list = seeds_node->as_array()) {
    if (list->empty()) throw io::InputError(seeds_where + ": key 'study.seeds': the list is empty");
    st.seeds_rule = nlohmann::ordered_json::array();
    for (const toml::node& e : *list) {
      auto i = e.as_integer();
      if (!i || i->get() < 0 || i->get() > kMaxSeed) {
        throw io::InputError(
            Where(source, e) +
            ": key 'study.seeds': each seed must be a whole number from 0 to 2^53");
      }
      if (std::find(st.seeds.begin(), st.seeds.end(), i->get()) != st.seeds.end()) {
        throw io::InputError(Where(source, e) + ": key 'study.seeds': seed " +
                             std::to_string(i->get()) + " appears twice");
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
          throw io::InputError(seeds_where + ": key 'study.seeds': seeds " +
                               std::to_string(it->second) + " and " + std::to_string(s) +
                               " give the same QuickBASIC RANDOMIZE state (SPEC 1.6); drop one");
        }
      }
    }
  } else if (const toml::table* rule = seeds_node->as_table()) {
    CheckKeys(*rule, source, "study.seeds", {"count", "master"});
    const toml::node* count = rule->get("count");
    const toml::node* master = rule->get("master");
    if (!count || !master)
      throw io::InputError(seeds_where + ": key 'study.seeds': give both count and master");
    auto c = count->as_integer();
    auto m = master->as_integer();
    if (!c || c->get() < 1 || c->get() > 1000000) {
      throw io::InputError(Where(source, *count) +
                           ": key 'study.seeds.count': expected a whole number from 1 to 1000000");
    }
    if (!m || m->get() < 0) {
      throw io::InputError(Where(source, *master) +
                           ": key 'study.seeds.master': expected a whole number >= 0");
    }
    st.rng = pick(static_cast<std::size_t>(c->get()));
    if (st.rng == model::RandomKind::kQBasic && c->get() > 65536) {
      throw io::InputError(
          Where(source, *count) +
          ": key 'study.seeds.count': RANDOMIZE reaches only 65,536 states; use rng = \"pcg64\"");
    }
    st.seeds =
        DerivedSeeds(st.rng, static_cast<std::uint64_t>(m->get()), static_cast<int>(c->get()));
    st.seeds_rule = {{"count", c->get()}, {"master", m->get()}};
  } else {
    throw io::InputError(
        seeds_where + ": key 'study.seeds': expected a list of seeds or {count = N, master = M}");
  }

  // Measures.
  if (const toml::node* mnode = head->get("measures")) {
    const toml::array* a = mnode->as_array();
    if (!a || a->empty()) {
      throw io::InputError(Where(source, *mnode) +
                           ": key 'study.measures': expected a non-empty list of measure names");
    }
    for (const toml::node& e : *a) {
      auto s = e.as_string();
      if (!s || !scenario::FindMeasure(s->get())) {
        throw io::InputError(Where(source, e) + ": key 'study.measures': " +
                             (s ? "'" + s->get() + "'" : std::string("a value")) +
                             " is not a measure; measures are: " + scenario::MeasureNames());
      }
      if (std::find(st.measures.begin(), st.measures.end(), s->get()) != st.measures.end()) {
        throw io::InputError(Where(source, e) + ": key 'study.measures': '" + s->get() +
                             "' appears twice");
      }
      st.measures.push_back(s->get());
    }
  } else {
    for (const scenario::Measure& m : scenario::Measures()) st.measures.push_back(m.name);
  }

  // [set]: settings of every case.
  std::vector<Setting> common;
  if (const toml::node* set = root.get("set")) {
    const toml::table* t = set->as_table();
    if (!t) throw io::InputError(Where(source, *set) + ": 'set' must be a table of scenario keys");
    Flatten(*t, "", source, {}, common);
    OrderSettings(common);
  }

  // [[axis]]
  bool scenario_axis = false;
  if (const toml::node* axes = root.get("axis")) {
    const toml::array* a = axes->as_array();
    if (!a || !a->is_array_of_tables()) {
      throw io::InputError(Where(source, *axes) + ": 'axis' must be [[axis]] tables (key, values)");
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
        throw io::InputError(
            where + ": axis name '" + axis.name +
            "' is a column of the results already; give the axis a name = \"...\"");
      }
      for (const StudyAxis& other : st.axes) {
        if (other.name == axis.name)
          throw io::InputError(where + ": a second axis named '" + axis.name +
                               "'; give it another name");
      }
      const toml::node* values = t.get("values");
      if (!values || !values->as_array() || values->as_array()->empty()) {
        throw io::InputError(where + ": axis '" + axis.name +
                             "': expected values = [...], a non-empty list");
      }
      const toml::array& vals = *values->as_array();
      const toml::array* labels = t.get("labels") ? t.get("labels")->as_array() : nullptr;
      if (t.get("labels") && (!labels || labels->size() != vals.size())) {
        throw io::InputError(Where(source, *t.get("labels")) + ": axis '" + axis.name +
                             "': labels must be a list of strings, one per value (" +
                             std::to_string(vals.size()) + ")");
      }
      if (axis.key == "scenario") scenario_axis = true;
      for (std::size_t k = 0; k < vals.size(); ++k) {
        const toml::node& v = *vals.get(k);
        const std::string vwhere = Where(source, v);
        std::string label;
        if (labels) {
          auto ls = labels->get(k)->as_string();
          if (!ls)
            throw io::InputError(Where(source, *labels->get(k)) + ": axis '" + axis.name +
                                 "': a label must be a string");
          label = ls->get();
        } else {
          label = LabelText(v, vwhere);
        }
        CheckLabel(label,
                   vwhere,
                   "the label of value " + std::to_string(k + 1) + " of axis '" + axis.name + "'");
        if (std::find(axis.labels.begin(), axis.labels.end(), label) != axis.labels.end()) {
          throw io::InputError(vwhere + ": axis '" + axis.name + "': two values have the label '" +
                               label + "'; values of an axis must differ (or give labels = [...])");
        }
        if (axis.key == "scenario") {
          auto s = v.as_string();
          if (!s)
            throw io::InputError(
                vwhere + ": axis 'scenario': expected a built-in name or a scenario file path");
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
      throw io::InputError(Where(source, *cases) +
                           ": 'case' must be [[case]] tables (label, scenario, settings)");
    }
    for (const toml::node& cn : *a) {
      const toml::table& t = *cn.as_table();
      const std::string where = Where(source, cn);
      CaseSpec spec;
      spec.label = RequireString(t, "label", source, where);
      CheckLabel(spec.label, where, "case label");
      for (const CaseSpec& other : specs) {
        if (other.label == spec.label)
          throw io::InputError(where + ": a second case labelled '" + spec.label + "'");
      }
      if (const toml::node* sc = t.get("scenario")) {
        spec.scenario = RequireString(t, "scenario", source, where);
        spec.scenario_where = Where(source, *sc);
        if (scenario_axis) {
          throw io::InputError(
              spec.scenario_where +
              ": a case sets the scenario and an axis sweeps it; use one or the other");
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
      throw io::InputError(source + ": the study has more than " + std::to_string(kMaxPoints) +
                           " settings (cases x axis values); split it into smaller studies");
    }
  }
  if (combos * specs.size() * st.seeds.size() > kMaxCases) {
    throw io::InputError(source + ": the study has more than " + std::to_string(kMaxCases) +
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
        for (std::size_t ai = 0; ai < st.axes.size(); ++ai)
          Apply(p.scenario, axis_values[ai][idx[ai]]);
        p.scenario.seed = 0;
        p.scenario.rng = model::RandomKind::kQBasic;
        scenario::FinishScenario(p.scenario);
        if (auto err = control::Validate(p.scenario.options)) throw io::InputError(*err);
      } catch (const io::InputError& e) {
        const std::string msg = e.what();
        if (msg.rfind(source, 0) == 0) throw;
        throw io::InputError(source + ": case " + (label.empty() ? "(base)" : label) + ": " + msg);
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
      throw io::InputError(source + ": two cases have the same id " + c.id +
                           " (a hash collision); rename a case");
    }
  }
  std::string h = "pmbc-study-v1\n" + st.name + "\n";
  for (const std::string& m : st.measures) h += m + ",";
  h += "\n";
  for (const StudyCase& c : st.cases) h += c.id + "\n";
  st.hash = Fnv1a64Hex(h);
  return st;
}

}  // namespace pmbc::batch
