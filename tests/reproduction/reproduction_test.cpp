// The reproduction and the transcription of the thesis's numbers: every value of
// src/reproduction/thesis_values.cpp against SPEC 3's numbers (typed in here again,
// independently), every value's study and cases against the shipped studies, and the PCG64
// variant of a study against the study. The reduced reproduction that writes the page is
// tests/app/reproduce_cli_test.cpp.
#include "reproduction/reproduction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "batch/study.hpp"
#include "io/input_error.hpp"
#include "io/version.hpp"
#include "reproduction/thesis_values.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::reproduction {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::ReadText;

const std::string kSource = PMBC_SOURCE_DIR;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// SPEC 3, "Numbers from the thesis to reproduce", as printed there. NaN: the OCR's "50?.1".
const std::map<std::string, std::vector<double>>& Spec3() {
  static const std::map<std::string, std::vector<double>> v = {
      {"s6.2/peak", {12.3}},
      {"s6.2/trough", {4.5}},
      {"t6.4/none/+", {666.3, 625.3, 563.2}},
      {"t6.4/none/-", {587.8, 594.8, 479.4}},
      {"t6.4/base/+", {655.1, 620.9, 572.9}},
      {"t6.4/base/-", {597.7, 590.4, 475.7}},
      {"t6.4/volume/+", {675.1, 634.6, 573.3}},
      {"t6.4/volume/-", {606.2, 587.3, 480.3}},
      {"t6.4/ph-bias/+", {631.0, 577.9, kNaN}},
      {"t6.4/ph-bias/-", {721.9, 660.5, 589.2}},
      {"t6.4/flow-bias/+", {585.3, 570.7, 520.1}},
      {"t6.4/flow-bias/-", {708.5, 669.1, 603.8}},
      {"s6.5/mean-none", {586.1}},
      {"s6.5/mean-errors", {609.6}},
      {"s6.5/percent", {4.0}},
      {"t6.5/137/0.6", {827.9}},
      {"t6.5/137/0.7", {822.0}},
      {"t6.5/137/0.75", {728.6}},
      {"t6.5/137/0.8", {762.6}},
      {"t6.5/137/0.85", {758.0}},
      {"t6.5/747/0.6", {556.7}},
      {"t6.5/747/0.7", {565.9}},
      {"t6.5/747/0.75", {563.2}},
      {"t6.5/747/0.8", {584.8}},
      {"t6.5/747/0.85", {604.8}},
      {"t6.5/274/0.6", {578.2}},
      {"t6.5/274/0.7", {591.8}},
      {"t6.5/274/0.75", {598.4}},
      {"t6.5/274/0.8", {617.8}},
      {"t6.5/274/0.85", {637.9}},
      {"t6.5/3117/0.6", {560.2}},
      {"t6.5/3117/0.7", {564.8}},
      {"t6.5/3117/0.75", {573.5}},
      {"t6.5/3117/0.8", {587.4}},
      {"t6.5/3117/0.85", {620.0}},
      {"s6.7/fixed", {594.8}},
      {"s6.7/computed", {612.3}},
      {"t6.6/row1", {603.1}},
      {"t6.6/row2", {1744.1}},
      {"t6.6/row3", {830.1}},
      {"t6.6/row4", {846.9}},
      {"t6.6/row5", {439.5}},
      {"t6.6/row6", {1688.2}},
      {"t6.6/row7", {671.4}},
      {"t6.6/row8", {342.3}},
      {"t6.6/row9", {267.9}},
      {"s6.9/equal", {889.3}},
      {"s6.9/weights", {882.6}},
  };
  return v;
}

TEST(ThesisValues, EqualSpec3) {
  std::set<std::string> ids;
  for (const ThesisValue& v : ThesisValues()) {
    SCOPED_TRACE(v.id);
    EXPECT_TRUE(ids.insert(v.id).second) << "duplicate id";
    const auto it = Spec3().find(v.id);
    ASSERT_NE(it, Spec3().end()) << "not in SPEC 3";
    ASSERT_EQ(v.values.size(), it->second.size());
    for (std::size_t k = 0; k < v.values.size(); ++k) {
      if (std::isnan(it->second[k])) {
        EXPECT_TRUE(std::isnan(v.values[k]));
      } else {
        EXPECT_EQ(v.values[k], it->second[k]);  // typed from the same printed digits
      }
    }
    EXPECT_FALSE(v.source.empty());
    EXPECT_FALSE(v.printed.empty());
  }
  EXPECT_EQ(ids.size(), Spec3().size());  // every SPEC 3 number is transcribed
  EXPECT_TRUE(Contains(FindThesisValue("t6.4/ph-bias/+").printed, "50^"));
  EXPECT_EQ(FindThesisValue("t6.5/137/0.75").seed, 137);
  EXPECT_EQ(FindThesisValue("t6.4/none/+").measure, "iae_0_1700");  // 6.5: 0 through 1700 s
  EXPECT_EQ(FindThesisValue("t6.6/row1").measure, "iae");
  EXPECT_THROW(FindThesisValue("no such id"), std::out_of_range);
}

// The thesis's own averages (6.5's text) follow from its table.
TEST(ThesisValues, TextAveragesFollowFromTable64) {
  auto mean6 = [](const std::string& row) {
    double sum = 0.0;
    for (const char* sign : {"/+", "/-"}) {
      for (double x : FindThesisValue("t6.4/" + row + sign).values) sum += x;
    }
    return sum / 6.0;
  };
  constexpr double kPrinted = 0.05;  // the text prints one decimal
  EXPECT_NEAR(mean6("none"), FindThesisValue("s6.5/mean-none").values[0], kPrinted);
  EXPECT_NEAR(mean6("flow-bias"), FindThesisValue("s6.5/mean-errors").values[0], kPrinted);
  EXPECT_NEAR(100.0 * (609.6 / 586.1 - 1.0), FindThesisValue("s6.5/percent").values[0], 0.05);
}

// Every value names a shipped study in ReproductionStudies(), a measure, and case labels the
// study has.
TEST(ThesisValues, NameShippedStudiesAndTheirCases) {
  std::map<std::string, batch::Study> studies;
  for (const std::string& name : ReproductionStudies()) {
    studies.emplace(name, batch::LoadStudyFile(kSource + "/studies/" + name + ".toml"));
  }
  for (const ThesisValue& v : ThesisValues()) {
    SCOPED_TRACE(v.id);
    ASSERT_TRUE(studies.count(v.study)) << v.study;
    const batch::Study& st = studies.at(v.study);
    EXPECT_TRUE(std::find(st.measures.begin(), st.measures.end(), v.measure) != st.measures.end() ||
                v.measure == "iae" || v.measure == "iae_0_1700")
        << v.measure;
    for (const auto& [coord, labels] : v.select) {
      std::set<std::string> have;
      for (const batch::StudyPoint& p : st.points) {
        for (const auto& [c, l] : p.coordinates) {
          if (c == coord) have.insert(l);
        }
      }
      std::stringstream ss(labels);
      std::string label;
      while (std::getline(ss, label, '|'))
        EXPECT_TRUE(have.count(label)) << coord << " = " << label;
    }
    if (v.seed >= 0) {
      EXPECT_TRUE(std::find(st.seeds.begin(), st.seeds.end(), v.seed) != st.seeds.end()) << v.seed;
    }
  }
}

// The PCG64 variant keeps every setting of every point and adds the engines as the last axis.
TEST(Reproduce, Pcg64VariantKeepsEverySettingAndAddsTheEngines) {
  for (const std::string& name : ReproductionStudies()) {
    SCOPED_TRACE(name);
    const std::string path = kSource + "/studies/" + name + ".toml";
    const batch::Study original = batch::LoadStudyFile(path);
    const std::string text = ReadText(path);
    const batch::Study derived = batch::ParseStudy(
        Pcg64StudyText(text, path, 3, 7, {"thesis", "exact"}), path, kSource + "/studies");
    EXPECT_EQ(derived.name, original.name + "-pcg64");
    EXPECT_EQ(derived.rng, model::RandomKind::kPcg64);
    EXPECT_EQ(derived.seeds, batch::DerivedSeeds(model::RandomKind::kPcg64, 7, 3));
    ASSERT_EQ(derived.points.size(), 2 * original.points.size());
    ASSERT_EQ(derived.axes.back().name, "engine");
    for (std::size_t k = 0; k < original.points.size(); ++k) {
      for (std::size_t e = 0; e < 2; ++e) {
        const batch::StudyPoint& d = derived.points[2 * k + e];
        nlohmann::ordered_json dj = nlohmann::ordered_json::parse(d.settings_key);
        nlohmann::ordered_json oj = nlohmann::ordered_json::parse(original.points[k].settings_key);
        EXPECT_EQ(dj["run"]["engine"], e == 0 ? "thesis" : "exact");
        dj["run"].erase("engine");
        oj["run"].erase("engine");
        EXPECT_EQ(dj, oj) << "point " << k;
      }
    }
  }
  const std::string seeds =
      SeedsStudyText(ReadText(kSource + "/studies/table-6-5.toml"), "t", {747, 137});
  EXPECT_EQ(batch::ParseStudy(seeds, "t", kSource + "/studies").seeds,
            (std::vector<std::int64_t>{747, 137}));
}

TEST(Reproduce, RejectsAnUnknownEngineAndTooFewSeeds) {
  std::ostringstream log;
  ReproduceOptions o;
  o.studies_dir = kSource + "/studies";
  o.engines = {"thesis", "nope"};
  EXPECT_THROW(Reproduce(o, log), io::InputError);
  o.engines = {"thesis"};
  o.seeds = 1;
  EXPECT_THROW(Reproduce(o, log), io::InputError);
  o.seeds = 2;
  o.studies_dir = kSource + "/no-such-folder";
  EXPECT_THROW(Reproduce(o, log), io::InputError);
}

// A reduced reproduction: the shipped studies over two of the thesis's seeds and two PCG64
// seeds with the thesis engine only (about 180 closed loops, a few seconds).
}  // namespace
}  // namespace pmbc::reproduction
