// ## Table 6.5: the fixed base split on the ramp, seed by seed, levels and trends against 60/40.
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Table65(const Context& ctx) {
  const std::string st = "table-6-5";
  const std::vector<std::string> splits = {"0.6", "0.7", "0.75", "0.8", "0.85"};
  const std::vector<std::string> names = {"60/40", "70/30", "75/25", "80/20", "85/15"};
  const std::vector<std::int64_t> seeds = {137, 747, 274, 3117};
  auto tv = [&](std::int64_t seed, const std::string& s) {
    return TV1("t6.5/" + std::to_string(seed) + "/" + s);
  };
  auto column = [&](const std::string& s) {
    std::vector<double> v;
    for (std::int64_t seed : seeds) v.push_back(tv(seed, s));
    return v;
  };
  SectionResult out;
  out.title = "Table 6.5: the base split (ramp upset)";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis** (6.6): the base-case controller on the ramp of 6.3 with fixed splits of "
        "the base between the mixers, over seeds 137 (\"the nonstationary process compositions "
        "varied strongly\") and 747, 274, 3117 (\"varied weakly\"); from \"the lowest response "
        "IAE's\" it bounds the split between 60/40 and 80/20, and 6.7 recommends 75/25. In its "
        "table the IAE rises with the split for the three weakly varying seeds (60/40 lowest), "
        "while seed 137 is lowest at 75/25.\n\n"
     << "**pmbc**: `studies/table-6-5.toml`, `iae` (the listing's window; the thesis does not "
        "state one for this table). The ramp is Table 6.3's with the weak acid's end read as 0.041 "
        "(docs/thesis-decisions.md 10).\n\n";
  const Column qb{Variant::kThesisSeeds, "thesis"};
  os << "### Seed by seed: thesis / pmbc (thesis's seeds, QuickBASIC stream)\n\n| seed |";
  for (const std::string& n : names) os << " " << n << " |";
  os << "\n|---|";
  for (std::size_t k = 0; k < names.size(); ++k) os << "---:|";
  os << "\n";
  std::map<std::int64_t, double> pmbc_6040;
  for (std::int64_t seed : seeds) {
    os << "| " << seed << " |";
    for (const std::string& s : splits) {
      const SeedValues v = ctx.results().Values(qb, S(st, {{"split.fixed", s}}, "iae"), seed);
      const std::string pm = v.empty() ? "-" : Fixed(v.begin()->second, 1);
      if (s == "0.6" && !v.empty()) pmbc_6040[seed] = v.begin()->second;
      os << " " << Fixed(tv(seed, s), 1) << " / " << pm << " |";
    }
    os << "\n";
  }
  os << "\n";
  if (pmbc_6040.size() > 1) {
    const auto hardest =
        std::max_element(pmbc_6040.begin(), pmbc_6040.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        });
    os << "The thesis's hardest seed is 137 (its 60/40 IAE 827.9 against 556.7-578.2); pmbc's, "
          "with the same seeds through QuickBASIC's RANDOMIZE and RND, is "
       << hardest->first << " (" << Fixed(hardest->second, 1) << ")"
       << (hardest->first == 137
               ? ", the same."
               : ": the seeds do not give the thesis's disturbances, so the thesis's "
                 "random stream (or its use) was not the one SPEC 1.6 describes.")
       << " Per-seed numbers cannot be compared digit for digit; the means and the paired trends "
          "can.\n\n";
  }
  os << "### Level (mean over seeds)\n\n";
  std::vector<LevelSpec> levels;
  for (std::size_t k = 0; k < splits.size(); ++k) {
    levels.push_back(
        {names[k], column(splits[k]), S(st, {{"split.fixed", splits[k]}}, "iae"), -1, ""});
  }
  os << Record(CompareLevels(ctx, "Table 6.5", levels), ctx, out) << "\n";
  os << "### Trends (each split against 60/40, paired by seed)\n\n";
  std::vector<TrendSpec> trends;
  for (std::size_t k = 1; k < splits.size(); ++k) {
    trends.push_back(ThesisTrend(names[k] + " - 60/40",
                                 S(st, {{"split.fixed", "0.6"}}, "iae"),
                                 S(st, {{"split.fixed", splits[k]}}, "iae"),
                                 column("0.6"),
                                 column(splits[k]),
                                 "(4 seeds)"));
  }
  {
    const std::vector<std::int64_t> weak = {747, 274, 3117};
    std::vector<double> a, b;
    for (std::int64_t s : weak) {
      a.push_back(tv(s, "0.6"));
      b.push_back(tv(s, "0.85"));
    }
    TrendSpec w =
        ThesisTrend("85/15 - 60/40, weakly varying seeds (QB column: 747, 274, 3117; PCG64: all)",
                    S(st, {{"split.fixed", "0.6"}}, "iae"),
                    S(st, {{"split.fixed", "0.85"}}, "iae"),
                    a,
                    b,
                    "(3 seeds)");
    w.qb_seeds = weak;
    trends.push_back(w);
  }
  const std::vector<TrendRow> trend_rows = CompareTrends(ctx, "Table 6.5", trends);
  os << Record(trend_rows, ctx, out) << "\n";
  os << "Best split by mean IAE: thesis (4 seeds) ";
  {
    double best = 1e300;
    std::string which;
    for (std::size_t k = 0; k < splits.size(); ++k) {
      const double mean = MeanOfFinite(column(splits[k]));
      if (mean < best) {
        best = mean;
        which = names[k];
      }
    }
    os << which;
  }
  for (const Column& c : ctx.columns()) {
    double best = 1e300;
    std::string which;
    for (std::size_t k = 0; k < splits.size(); ++k) {
      const double mean = ctx.Stats(c, S(st, {{"split.fixed", splits[k]}}, "iae")).mean;
      if (mean < best) {
        best = mean;
        which = names[k];
      }
    }
    os << "; " << ctx.ShortName(c) << " " << which;
  }
  const Column& mc = ctx.columns()[ctx.MainColumn()];
  const batch::SampleStats d85 = ctx.PairedStats(
      mc, S(st, {{"split.fixed", "0.6"}}, "iae"), S(st, {{"split.fixed", "0.85"}}, "iae"));
  const double m60 = ctx.Stats(mc, S(st, {{"split.fixed", "0.6"}}, "iae")).mean;
  const std::string how = d85.n < 2        ? "cannot be told"
                          : d85.high() < 0 ? "falls slightly as more base goes to mixer 1"
                          : d85.low() > 0  ? "rises with the split"
                                           : "does not change measurably";
  os << ".\n\n";
  std::ostringstream verdict;
  verdict << "The thesis's split trend (IAE rising with the split on the weakly varying "
             "seeds) is "
          << (trend_rows.back().cells[ctx.MainColumn()].verdict == TrendVerdict::kAgrees
                  ? "reproduced"
                  : "**not reproduced**")
          << ": over " << ctx.Phrase(mc) << " the IAE " << how
          << " (85/15 - 60/40: " << DiffCi(d85, 1) << ", " << DiffCi(d85, 1, 100.0 / m60, " %")
          << " of 60/40's mean). pmbc's level at 60/40 is "
          << Signed(100.0 * (m60 / MeanOfFinite(column("0.6")) - 1.0), 0)
          << " % against the thesis's mean (its seed 137 alone is 827.9).";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict
     << " What in the thesis could "
        "explain it: the ramp's end values (Table 6.3's OCR reads the weak acid's end as 0.01, "
        "pmbc reads 0.041; `ramp_reading`), the split in the controller's own model (pmbc uses the "
        "plant's split in CalBase and AdaptPar, SPEC 1.5; a controller that kept 0.6 while the "
        "plant's split changed would see a model error growing with the split), and the random "
        "stream, whose seeds do not give the thesis's hardest seed.\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
