// ## Table 6.6: tuning, triggers and weights at set points 7 and 5.
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"
#include "reproduction/thesis_values.hpp"

namespace pmbc::reproduction::detail {

SectionResult Table66(const Context& ctx) {
  const std::string st = "table-6-6";
  SectionResult out;
  out.title = "Table 6.6: tuning, triggers, weights; set points 7 and 5 (step upsets)";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis** (6.8-6.9): nine settings of the controller with the split calculator (a "
        "midpoint target), one IAE each (seed and window not stated). At set point 5 the second "
        "trigger (once per steady state) and a larger K2 \"made significant improvements\".\n\n"
     << "**pmbc**: `studies/table-6-6.toml` (`scenarios/table-6-6-row*.toml`), `iae`. A single "
        "thesis figure is compared with pmbc's 95 % prediction interval of one run.\n\n";
  std::vector<LevelSpec> levels;
  std::vector<std::pair<std::string, Side>> lost;
  for (int r = 1; r <= 9; ++r) {
    const std::string id = "t6.6/row" + std::to_string(r);
    const ThesisValue& v = FindThesisValue(id);
    const std::string label =
        "row " + std::to_string(r) + ": " + v.what.substr(v.what.find("set point"));
    levels.push_back(FromThesis(id, label));
    lost.push_back({label, levels.back().side});
  }
  const std::vector<LevelRow> level_rows = CompareLevels(ctx, "Table 6.6", levels);
  os << Record(level_rows, ctx, out) << "\nSeeds that lose control:\n\n"
     << LostTable(ctx, lost) << "\n";
  auto tr = [&](int a, int b, const std::string& what) {
    const std::string ia = "t6.6/row" + std::to_string(a), ib = "t6.6/row" + std::to_string(b);
    TrendSpec t =
        ThesisTrend("row " + std::to_string(b) + " - row " + std::to_string(a) + " (" + what + ")",
                    S(st, {{"case", "row" + std::to_string(a)}}, "iae"),
                    S(st, {{"case", "row" + std::to_string(b)}}, "iae"),
                    TV(ia),
                    TV(ib));
    return t;
  };
  std::vector<TrendSpec> trends = {tr(1, 2, "set point 7: target 4.0, weights .25/.25/.5"),
                                   tr(1, 3, "set point 7: K2 .04, trigger 2, weights .1/.4/.5"),
                                   tr(3, 4, "set point 7: K2 .07 against .04"),
                                   tr(5, 6, "set point 5: weights .1/.4/.5 against .33"),
                                   tr(6, 7, "set point 5: trigger 2 against 1"),
                                   tr(7, 8, "set point 5: K2 .04 against .014"),
                                   tr(8, 9, "set point 5: K2 .07 against .04")};
  const std::vector<TrendRow> trend_rows = CompareTrends(ctx, "Table 6.6", trends);
  os << Record(trend_rows, ctx, out) << "\n";
  const Column& mc = ctx.columns()[ctx.MainColumn()];
  const auto [lost1, n1] = ctx.LostControl(mc, levels[0].side);
  int sp5_agree = 0, sp5_consistent = 0;
  for (std::size_t k = 4; k < 7; ++k)
    sp5_agree += trend_rows[k].cells[ctx.MainColumn()].verdict == TrendVerdict::kAgrees;
  for (std::size_t k = 4; k < 9; ++k)
    sp5_consistent += level_rows[k].verdicts[ctx.MainColumn()].verdict == LevelVerdict::kConsistent;
  std::ostringstream verdict;
  verdict
      << "At set point 5, " << sp5_agree
      << " of the thesis's 3 steps (trigger 2 against 1, then K2 0.04 and 0.07) "
      << (sp5_agree == 1 ? "agrees" : "agree") << " in " << ctx.ShortName(mc) << ", and "
      << sp5_consistent
      << " of its 5 levels (rows 5-9) are consistent with pmbc's. At set point 7 row 1, the "
         "listing "
         "as printed (computed split, target 5.0), loses control in "
      << lost1 << " of " << n1 << " seeds (" << ctx.ShortName(mc) << ")"
      << (lost1 > 0 ? ", so pmbc's row 1 lies above the thesis's 603.1 and the set-point-7 steps "
                      "measured from it (rows 2 and 3 against row 1) do not show the thesis's rise"
                    : "")
      << ". The thesis's own rows 2-4 (830.1 to 1744.1) lie well above its row 1 and its "
         "fixed-split runs (about 600), as pmbc's do when a run loses control; pmbc's rows 3 and 4 "
         "lose control in "
      << ctx.LostControl(mc, levels[2].side).first << " and "
      << ctx.LostControl(mc, levels[3].side).first << " of " << n1
      << " seeds yet their means sit near the thesis's figures. A seed-dependent loss of control "
         "makes the runs' spread wide, so a single thesis figure is rarely outside pmbc's "
         "prediction interval in these rows.";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict
     << " What in the thesis could explain it: SPEC 1.5 notes "
        "that an independent reading of the listing also loses control after the 400 s upset with "
        "the computed split; the thesis's row 1 may not have run the printed calculator (603.1 is "
        "close to its fixed-split runs of Table 6.4). The text's filter 0.99 does not rescue it, "
        "and a fixed 80/20 split loses the step as the calculator does (6.7, on the step): in pmbc "
        "the loss belongs to the high split the calculator runs to.\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
