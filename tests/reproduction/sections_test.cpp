// The page's section results (src/reproduction/sections.hpp) from results made up by hand:
// Section 6.9's level and trend verdicts per column, the summaries built from them, an ida
// column when the engines have it, and the line that says why it is missing when they do not.
#include "reproduction/sections.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "scenario/measures.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::reproduction::detail {
namespace {

using test::Contains;

const std::string kEqual = "0.333333/0.333333/0.333333", kWeights = "0.25/0.25/0.5";

//! section-6-9's results: per engine ("" for the thesis's seeds), per seed, the IAE of
//! (equal weights, 0.25/0.25/0.5); every run keeps control.
StudyData Study69(
    const std::map<std::string, std::map<std::int64_t, std::pair<double, double>>>& iae_by_engine) {
  StudyData d;
  const bool engines = iae_by_engine.begin()->first != "";
  d.design.name = "section-6-9";
  d.design.coordinates = {"weights"};
  if (engines) d.design.coordinates.push_back("engine");
  const std::size_t iae = MeasureColumn("iae"),
                    outside = MeasureColumn("time_outside_setpoint_1_s");
  for (const auto& [engine, seeds] : iae_by_engine) {
    for (const auto& [seed, values] : seeds) {
      for (const auto& [w, v] :
           {std::pair{kEqual, values.first}, std::pair{kWeights, values.second}}) {
        batch::ResultRow row;
        row.seed = seed;
        row.measures.assign(scenario::Measures().size(), std::nullopt);
        row.measures[iae] = v;
        row.measures[outside] = 0.0;
        d.rows.push_back(row);
        d.coords.push_back(engines ? std::vector<std::string>{w, engine}
                                   : std::vector<std::string>{w});
      }
    }
  }
  return d;
}

// The thesis's seeds: equal weights {100, 110, 120}, 0.25/0.25/0.5 {101, 111, 119}:
//   level: mean 110, sd 10; the prediction interval of one run is
//     110 +- t(0.975, 2) 10 sqrt(4/3) = 110 +- 4.302653 * 11.547005 = 110 +- 49.68 -> [60.3,
//     159.7]: the thesis's 889.3 lies above it -> pmbc lower, 100 (110 / 889.3 - 1) = -87.6 %;
//   trend: paired differences {1, 1, -1}: mean 1/3, sd sqrt(4/3) = 1.154701,
//     half = 4.302653 * 1.154701 / sqrt(3) = 2.868435 -> [-2.535, 3.202], inside the 5 % band
//     of 110 (+-5.5) -> agrees.
// PCG64, thesis engine: the same numbers (agrees). PCG64, ida engine: equal {100, 110, 120},
//   0.25/0.25/0.5 {110, 122, 134}: differences {10, 12, 14}: 12 +- 4.302653 * 2 / sqrt(3) =
//   12 +- 4.968275 -> [7.03, 16.97], wholly above +5.5 -> disagrees.
Results MadeUpResults() {
  const std::map<std::int64_t, std::pair<double, double>> same = {
      {1, {100, 101}}, {2, {110, 111}}, {3, {120, 119}}};
  const std::map<std::int64_t, std::pair<double, double>> ida = {
      {1, {100, 110}}, {2, {110, 122}}, {3, {120, 134}}};
  Results r;
  r.Add("section-6-9", Variant::kThesisSeeds, Study69({{"", same}}));
  r.Add("section-6-9", Variant::kPcg64, Study69({{"thesis", same}, {"ida", ida}}));
  return r;
}

TEST(Section69, VerdictsPerColumnFromTheResults) {
  const Results r = MadeUpResults();
  ReproduceOptions o;
  o.seeds = 3;
  o.engines = {"thesis", "ida"};
  const Context ctx(r, o);
  const SectionResult s = Section69(ctx);
  EXPECT_EQ(s.Name(), "Section 6.9");
  ASSERT_EQ(s.levels.size(), 2u);
  ASSERT_EQ(s.levels[0].verdicts.size(), 3u);  // QB seeds, PCG64 thesis, PCG64 ida
  EXPECT_EQ(s.levels[0].pmbc[0].n, 3);
  EXPECT_DOUBLE_EQ(s.levels[0].pmbc[0].mean, 110.0);
  EXPECT_EQ(s.levels[0].verdicts[0].verdict, LevelVerdict::kPmbcLower);
  EXPECT_NEAR(s.levels[0].verdicts[0].relative_percent, -87.630721, 1e-5);
  ASSERT_EQ(s.trends.size(), 1u);
  EXPECT_EQ(s.trends[0].cells[0].verdict, TrendVerdict::kAgrees);
  EXPECT_EQ(s.trends[0].cells[1].verdict, TrendVerdict::kAgrees);
  EXPECT_EQ(s.trends[0].cells[2].verdict, TrendVerdict::kDisagrees);
  EXPECT_NEAR(s.trends[0].cells[0].diff.half_width, 2.868435, 1e-5);
  EXPECT_NEAR(s.trends[0].cells[2].diff.low(), 12.0 - 4.968275, 1e-5);
  // The page: an ida column, and the main column's (PCG64, thesis) verdict in words.
  EXPECT_TRUE(Contains(s.markdown, "| PCG64, ida engine |"));
  EXPECT_TRUE(Contains(s.markdown, "<br>**disagrees** |"));
  EXPECT_TRUE(Contains(s.verdict, "over 3 PCG64 seeds (thesis engine): practically no difference"));
}

TEST(Summaries, CountTheSectionsRowsPerColumn) {
  const Results r = MadeUpResults();
  ReproduceOptions o;
  o.seeds = 3;
  o.engines = {"thesis", "ida"};
  const Context ctx(r, o);
  const std::string sum = Summaries(ctx, {Section69(ctx)});
  // Two levels, both above pmbc's runs in every column (889.3 and 882.6 against ~110).
  EXPECT_TRUE(Contains(sum, "| 6.9 | 2 | 0 / 0 / 2 | 0 / 0 / 2 | 0 / 0 / 2 |"));
  EXPECT_TRUE(Contains(sum,
                       "In all: QB seeds 1 agree, 0 disagree, 0 unresolved; PCG64, thesis engine 1 "
                       "agree, 0 disagree, 0 unresolved; PCG64, ida engine 0 agree, 1 disagree, 0 "
                       "unresolved."));
  EXPECT_TRUE(Contains(InShort({Section69(ctx)}), "- **Section 6.9**: The weights change the IAE"));
}

TEST(LeftOut, SaysWhyTheIdaColumnIsMissing) {
  const Results r = MadeUpResults();
  ReproduceOptions o;
  o.engines = {"thesis"};
  EXPECT_TRUE(Contains(LeftOut(Context(r, o)),
                       "- The ida engine's column: not among this run's engines (`--engines "
                       "thesis`); `--engines thesis,ida` adds it.\n"));
  o.engines = {"thesis", "ida"};
  EXPECT_FALSE(Contains(LeftOut(Context(r, o)), "ida"));
}

}  // namespace
}  // namespace pmbc::reproduction::detail
