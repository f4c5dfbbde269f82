// Study files: the expansion (cases x axes x seeds), the pairing of seeds across settings
// (common random numbers), the derived seeds of SPEC 1.6, the case ids, and errors that
// name the file, line, column and key. Every shipped study parses.
#include "batch/study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <set>
#include <vector>

#include "batch/study_settings.hpp"
#include "control/closed_loop.hpp"
#include "io/input_error.hpp"
#include "model/random.hpp"
#include "scenario/measures.hpp"
#include "scenario/scenario.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::batch {
namespace {

namespace fs = std::filesystem;
using test::Contains;

Study Parse(const std::string& text) { return ParseStudy(text, "s.toml", ""); }

std::string ErrorOf(const std::string& text) {
  try {
    (void)Parse(text);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Every draw of the influent's drifts, pass by pass: the true influent of each pass
// depends only on the schedule and the random stream, never on the controller.
std::vector<std::uint64_t> InfluentBits(const Study& st, const StudyCase& c) {
  const scenario::Scenario s = st.CaseScenario(c);
  auto rng = model::MakeRandomStream(s.rng, s.seed);
  std::vector<std::uint64_t> bits;
  control::RunClosedLoop(s.options, *rng, [&bits](const control::PassRecord& r) {
    for (double v : {r.influent.composition.weak_acid,
                     r.influent.composition.strong_acid,
                     r.influent.composition.salt,
                     r.influent.dg_cal_per_mol,
                     r.influent.flow_lpm,
                     r.influent.temperature_k}) {
      bits.push_back(std::bit_cast<std::uint64_t>(v));
    }
  });
  return bits;
}

constexpr const char* kTwoAxes = R"(
[study]
name = "two"
base = "step"
seeds = [747, 137, 274]
measures = ["iae", "iae_true"]
[set]
run.duration_s = 300.0
[[axis]]
key = "k2"
values = [0.014, 0.04]
[[axis]]
key = "split.fixed"
values = [0.6, 0.75]
)";

TEST(Study, ExpandsAxesAsAFullGridWithTheSeedsFastest) {
  const Study st = Parse(kTwoAxes);
  ASSERT_EQ(st.points.size(), 4u);
  ASSERT_EQ(st.cases.size(), 12u);
  EXPECT_EQ(st.rng, model::RandomKind::kQBasic);  // 3 seeds: auto takes the thesis stream
  EXPECT_EQ(st.CoordinateNames(), (std::vector<std::string>{"k2", "split.fixed"}));
  EXPECT_EQ(st.points[1].coordinates[0].second, "0.014");
  EXPECT_EQ(st.points[1].coordinates[1].second, "0.75");
  EXPECT_EQ(st.points[2].coordinates[0].second, "0.04");
  EXPECT_EQ(st.cases[4].point, 1);
  EXPECT_EQ(st.cases[4].seed_index, 1);
  const scenario::Scenario s = st.CaseScenario(st.cases[11]);
  EXPECT_EQ(s.options.controller.gmc.k2_base, 0.04);
  EXPECT_EQ(s.options.controller.split.fixed, 0.75);
  EXPECT_EQ(s.options.duration_s, 300.0);
  EXPECT_EQ(s.seed, 274);
  std::set<std::string> ids;
  for (const StudyCase& c : st.cases) ids.insert(c.id);
  EXPECT_EQ(ids.size(), st.cases.size());
}

TEST(Study, CaseIdsAndHashAreStableAcrossParsesAndChangeWithASetting) {
  const Study a = Parse(kTwoAxes);
  const Study b = Parse(std::string(kTwoAxes) + "\n# a comment changes nothing\n");
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.cases[5].id, b.cases[5].id);
  std::string changed = kTwoAxes;
  changed.replace(changed.find("300.0"), 5, "301.0");
  const Study c = Parse(changed);
  EXPECT_NE(a.hash, c.hash);
  EXPECT_NE(a.cases[5].id, c.cases[5].id);
}

TEST(Study, TheSameSeedGivesTheSameDrawsInEverySetting) {
  // Common random numbers: with the same seed index, cases that differ in K2 and in the
  // split see the very same influent (drifts) at every pass; other seeds see other ones.
  const Study st = Parse(kTwoAxes);
  const std::vector<std::uint64_t> first =
      InfluentBits(st, st.cases[0]);  // k2 0.014, 0.6, seed 747
  ASSERT_FALSE(first.empty());
  for (const StudyCase& c : st.cases) {
    const std::vector<std::uint64_t> bits = InfluentBits(st, c);
    if (c.seed_index == 0) {
      EXPECT_EQ(bits, first) << "case " << c.index;
    } else {
      EXPECT_NE(bits, first) << "case " << c.index;
    }
  }
}

TEST(Study, PairsSeedsOfThePcg64StreamByMasterAndSeedIndex) {
  constexpr const char* kPcg = R"(
[study]
base = "regulatory"
seeds = {count = 25, master = 1}
[set]
run.duration_s = 60.0
[[axis]]
key = "setpoint"
values = [7.0, 6.5]
)";
  const Study st = Parse(kPcg);
  EXPECT_EQ(st.rng, model::RandomKind::kPcg64);  // 25 seeds: auto takes pcg64
  ASSERT_EQ(st.seeds.size(), 25u);
  EXPECT_EQ(st.seeds, DerivedSeeds(model::RandomKind::kPcg64, 1, 25));
  EXPECT_EQ(st.seeds[0], static_cast<std::int64_t>(SplitMix64(1, 0) >> 11));
  const StudyCase& a = st.cases[3];       // setpoint 7, seed index 3
  const StudyCase& b = st.cases[25 + 3];  // setpoint 6.5, seed index 3
  ASSERT_EQ(a.seed_index, 3);
  ASSERT_EQ(b.seed_index, 3);
  EXPECT_EQ(InfluentBits(st, a), InfluentBits(st, b));
  EXPECT_NE(InfluentBits(st, a), InfluentBits(st, st.cases[4]));
  // The same master in another study gives the same seeds (a study can be extended).
  EXPECT_EQ(DerivedSeeds(model::RandomKind::kPcg64, 1, 30)[24], st.seeds[24]);
}

TEST(Study, SplitMix64IsTheReferenceGenerator) {
  // The first outputs of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
  EXPECT_EQ(SplitMix64(0, 0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(SplitMix64(0, 1), 0x6E789E6AA1B965F4ull);
}

TEST(Study, DerivedQBasicSeedsHaveDistinctRandomizeStates) {
  const std::vector<std::int64_t> seeds = DerivedSeeds(model::RandomKind::kQBasic, 7, 20);
  std::set<std::uint32_t> states;
  for (std::int64_t s : seeds) {
    EXPECT_GE(s, 0);
    EXPECT_LT(s, 1000000);
    states.insert(model::QBasicRandom(static_cast<double>(s)).state());
  }
  EXPECT_EQ(states.size(), 20u);
}

TEST(Study, ListedCasesCrossTheAxesAndTakeShortcuts) {
  constexpr const char* kCases = R"(
[study]
seeds = [747]
[[case]]
label = "row8"
setpoint = 5.0
split = "computed"
mid_target = 3.5
k2 = 0.04
trigger = 2
weights = [0.1, 0.4, 0.5]
[[case]]
label = "fixed"
split = 0.75
controller.setpoint_ph = 6.0
[[axis]]
key = "run.duration_s"
name = "duration"
values = [100.0, 200.0]
)";
  const Study st = Parse(kCases);
  ASSERT_EQ(st.cases.size(), 4u);
  EXPECT_EQ(st.CoordinateNames(), (std::vector<std::string>{"case", "duration"}));
  const scenario::Scenario row8 = st.CaseScenario(st.cases[1]);
  EXPECT_EQ(row8.options.controller.setpoint_ph, 5.0);
  EXPECT_EQ(row8.options.controller.split.mode, control::SplitMode::kComputed);
  EXPECT_EQ(row8.options.controller.split.mid_target_ph, 3.5);
  EXPECT_EQ(row8.options.controller.gmc.k2_base, 0.04);
  EXPECT_EQ(row8.options.controller.trigger.kind, control::TriggerKind::kOncePerSteadyState);
  EXPECT_EQ(row8.options.controller.estimator.weights[1], 0.4);
  EXPECT_EQ(row8.options.duration_s, 200.0);
  const scenario::Scenario fixed = st.CaseScenario(st.cases[2]);
  EXPECT_EQ(fixed.options.controller.split.mode, control::SplitMode::kFixed);
  EXPECT_EQ(fixed.options.controller.split.fixed, 0.75);
  EXPECT_EQ(fixed.options.controller.setpoint_ph, 6.0);
  EXPECT_EQ(st.points[0].coordinates[0], (std::pair<std::string, std::string>{"case", "row8"}));
}

TEST(Study, ErrorsNameTheFileLineColumnAndKey) {
  EXPECT_TRUE(Contains(ErrorOf("[study]\nseeds = [1]\nbogus = 1\n"),
                       "s.toml:3:1: unknown key 'bogus' in [study]"));
  EXPECT_TRUE(Contains(ErrorOf("[study]\nbase = \"step\"\n"), "missing key 'seeds'"));
  EXPECT_TRUE(Contains(ErrorOf("[study]\nseeds = [1, 1]\n"),
                       "s.toml:2:13: key 'study.seeds': seed 1 appears twice"));
  EXPECT_TRUE(Contains(ErrorOf("[study]\nseeds = [1]\nmeasures = [\"iea\"]\n"),
                       "s.toml:3:13: key 'study.measures': 'iea' is not a measure"));
  EXPECT_TRUE(
      Contains(ErrorOf("[study]\nseeds = [1]\n[[axis]]\nkey = \"controller.k3\"\nvalues = [1.0]\n"),
               "s.toml:5:11: unknown scenario key 'controller.k3'"));
  EXPECT_TRUE(Contains(
      ErrorOf("[study]\nseeds = [1]\n[[axis]]\nkey = \"split.fixed\"\nvalues = [0.6, 1.5]\n"),
      "s.toml:5:16: key 'split.fixed': 1.5 is outside 1e-09 to 1"));
  EXPECT_TRUE(
      Contains(ErrorOf("[study]\nseeds = [1]\n[[axis]]\nkey = \"run.seed\"\nvalues = [1, 2]\n"),
               "a study sets seeds and streams itself"));
  EXPECT_TRUE(
      Contains(ErrorOf("[study]\nseeds = [1]\n[[axis]]\nkey = \"k2\"\nvalues = [0.01, 0.01]\n"),
               "two values have the label '0.01'"));
  EXPECT_TRUE(
      Contains(ErrorOf("[study]\nseeds = [1]\n[set]\nk9 = 1\n"), "s.toml:4:6: unknown key 'k9'"));
  EXPECT_TRUE(Contains(ErrorOf("[study]\nseeds = [1]\nbase = \"nope.toml\"\n"),
                       "s.toml:3:8: scenario 'nope.toml' is neither a built-in"));
  EXPECT_TRUE(
      Contains(ErrorOf("[study]\nseeds = [1]\n[[case]]\nlabel = \"a,b\"\n"), "holds a comma"));
  EXPECT_TRUE(Contains(ErrorOf("[study]\nseeds = [1]\n[[axis]]\nkey = \"iae\"\nvalues = [1]\n"),
                       "axis name 'iae' is a column of the results already"));
  EXPECT_TRUE(Contains(ErrorOf("[study\n"), "s.toml:1:7: malformed TOML"));
}

TEST(Study, EveryShippedStudyParses) {
  const fs::path dir = fs::path(PMBC_SOURCE_DIR) / "studies";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    const Study st = LoadStudyFile(e.path().string());
    EXPECT_FALSE(st.cases.empty());
    ++n;
  }
  EXPECT_GE(n, 5);
  const Study t65 = LoadStudyFile((dir / "table-6-5.toml").string());
  EXPECT_EQ(t65.cases.size(), 20u);
  EXPECT_EQ(t65.seeds, (std::vector<std::int64_t>{137, 747, 274, 3117}));
  EXPECT_EQ(t65.rng, model::RandomKind::kQBasic);
}

TEST(Study, DocsNameEveryMeasureAndShortcut) {
  const std::string doc = test::ReadText(fs::path(PMBC_SOURCE_DIR) / "docs" / "batch.md");
  ASSERT_FALSE(doc.empty());
  for (const scenario::Measure& m : scenario::Measures())
    EXPECT_TRUE(Contains(doc, "`" + m.name + "`")) << m.name;
  for (const auto& [name, keys] : StudyShortcuts())
    EXPECT_TRUE(Contains(doc, "| `" + name + "` |")) << name;
}

TEST(Study, EveryShortcutsUnitKeyIsAScenarioKeyItSets) {
  std::set<std::string> keys;
  for (const auto& [key, unit] : scenario::ScenarioKeyUnits()) keys.insert(key);
  const auto shortcuts = StudyShortcuts();
  const auto unit_keys = StudyShortcutUnitKeys();
  ASSERT_EQ(unit_keys.size(), shortcuts.size());
  for (std::size_t i = 0; i < unit_keys.size(); ++i) {
    EXPECT_EQ(unit_keys[i].first, shortcuts[i].first);
    EXPECT_TRUE(keys.contains(unit_keys[i].second)) << unit_keys[i].second;
    // The key is one the shortcut sets, as its docs name them.
    EXPECT_TRUE(Contains(shortcuts[i].second, unit_keys[i].second)) << unit_keys[i].first;
  }
}

}  // namespace
}  // namespace pmbc::batch
