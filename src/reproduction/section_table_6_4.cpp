// ## Table 6.4: modelling and calibration errors on the step (W89 6.5): levels, each error's step,
// who keeps control, and other readings of the pH bias.
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Table64(const Context& ctx) {
  const std::string t = "table-6-4", rd = "table-6-4-readings", m = "iae_0_1700";
  auto row = [&](const std::string& key) {
    return Concat(TV("t6.4/" + key + "/+"), TV("t6.4/" + key + "/-"));
  };
  SectionResult out;
  out.title = "Table 6.4: modelling and calibration errors (step upsets)";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis** (6.5, Table 6.4): the base-case controller on the step upsets of 6.2 with "
        "errors added one after the other: the real titrant 0.1093 M and the real mixers 0.0221 L "
        "against the model's 0.1 M and 0.02 L, then a bias of +-0.67 on the effluent pH the "
        "controller reads, then a flow-meter bias of +-0.095 L/min (the table says the base flow "
        "meter, the text the wastewater flow meter). Three runs per column (\"3 different random "
        "number seeds\", not named). The average IAE \"for the time interval of 0 through 1700 "
        "seconds\" rises from 586.1 with no errors to 609.6 with every error, + and -: \"only a 4 "
        "% decrease in controller performance\"; \"reasonable calibration and modeling errors are "
        "inconsequential\", and \"there are no visual differences between the controller effluent "
        "pH responses with or without the errors\".\n\n"
     << "**pmbc**: `studies/table-6-4.toml` (each row a case) and "
        "`studies/table-6-4-readings.toml` (each error alone; other readings of the bias). The IAE "
        "is `iae_0_1700`, the text's window 0-1700 s; it counts the first 200 s, which the "
        "listing's own `iae` (200 s to the end) leaves out.\n\n"
     << "**The thesis's columns are six different runs.** Rows 1-3 carry no sign-dependent error, "
        "yet their \"+\" and \"-\" columns differ (no errors: 666.3, 625.3, 563.2 against 587.8, "
        "594.8, 479.4): the thesis ran different seeds (or different runs) for the two columns, so "
        "its \"+\" and \"-\" cannot be paired with each other. Down a column the numbers move "
        "together (666.3 -> 655.1 -> 675.1), as if each column kept its three seeds from row to "
        "row: the thesis's changes below pair them so, position by position. pmbc runs every row "
        "on the same seeds, so its rows 1-3 are one set of runs for both signs.\n\n";

  os << "### Level\n\n"
     << Record(CompareLevels(ctx,
                             "Table 6.4",
                             {
                                 {"no errors",
                                  row("none"),
                                  S(t, {{"case", "none"}}, m),
                                  -1,
                                  "666.3, 625.3, 563.2 / 587.8, 594.8, 479.4"},
                                 {"+ base concentration",
                                  row("base"),
                                  S(t, {{"case", "base"}}, m),
                                  -1,
                                  "655.1, 620.9, 572.9 / 597.7, 590.4, 475.7"},
                                 {"+ mixer volume",
                                  row("volume"),
                                  S(t, {{"case", "volume"}}, m),
                                  -1,
                                  "675.1, 634.6, 573.3 / 606.2, 587.3, 480.3"},
                                 {"+ pH bias +0.67 (\"+\")",
                                  TV("t6.4/ph-bias/+"),
                                  S(t, {{"case", "ph-bias-plus"}}, m),
                                  -1,
                                  "631.0, 577.9, 50?.1"},
                                 {"+ pH bias -0.67 (\"-\")",
                                  TV("t6.4/ph-bias/-"),
                                  S(t, {{"case", "ph-bias-minus"}}, m),
                                  -1,
                                  ""},
                                 {"+ base-meter bias +0.095 (\"+\"; the table's meter)",
                                  TV("t6.4/flow-bias/+"),
                                  S(t, {{"case", "flow-bias-plus"}}, m),
                                  -1,
                                  ""},
                                 {"+ base-meter bias -0.095 (\"-\")",
                                  TV("t6.4/flow-bias/-"),
                                  S(t, {{"case", "flow-bias-minus"}}, m),
                                  -1,
                                  ""},
                                 {"+ wastewater-meter bias +0.095 (\"+\"; the text's meter)",
                                  TV("t6.4/flow-bias/+"),
                                  S(t, {{"case", "af-bias-plus"}}, m),
                                  -1,
                                  "",
                                  false},
                                 {"+ wastewater-meter bias -0.095 (\"-\")",
                                  TV("t6.4/flow-bias/-"),
                                  S(t, {{"case", "af-bias-minus"}}, m),
                                  -1,
                                  "",
                                  false},
                                 {"every error, + and - (base meter): the text's 609.6",
                                  row("flow-bias"),
                                  S(t, {{"case", "flow-bias-plus|flow-bias-minus"}}, m),
                                  -1,
                                  "609.6 (mean of 6)"},
                                 {"every error, + and - (wastewater meter)",
                                  row("flow-bias"),
                                  S(t, {{"case", "af-bias-plus|af-bias-minus"}}, m),
                                  -1,
                                  "609.6 (mean of 6)",
                                  false},
                             }),
               ctx,
               out)
     << "\n";
  const LevelRow& none_row = out.levels.front();

  os << "### Trends\n\n"
     << "\"Every error\" is the mean of the \"+\" and \"-\" runs of the last row on each seed, "
        "against no errors (the text's 609.6 / 586.1 = +4.0 %), as a percentage of the no-error "
        "mean; the claim tested is the text's \"inconsequential\": within +-10 %. Each row's own "
        "step is tested against what the thesis's columns show for it (their paired change, both "
        "columns: a change within +-5 % is \"slight\", a larger one a direction). The second "
        "window, `iae` (200 s to the end), shows what the first 200 s contribute.\n\n";
  TrendSpec every;
  every.claim = "every error against none, % of none (base meter) [within +-10 %]";
  every.a = S(t, {{"case", "none"}}, m);
  every.b = S(t, {{"case", "flow-bias-plus|flow-bias-minus"}}, m);
  every.thesis = 100.0 * (TV1("s6.5/mean-errors") / TV1("s6.5/mean-none") - 1.0);
  every.direction = Claim::kSlight;
  every.band = kInconsequentialBand;
  every.percent = true;
  TrendSpec every_text = every;
  every_text.claim = "every error against none, % of none (wastewater meter) [within +-10 %]";
  every_text.b = S(t, {{"case", "af-bias-plus|af-bias-minus"}}, m);
  const std::string iae = "iae";
  std::vector<TrendSpec> rows = {
      every,
      every_text,
      ThesisTrend("+ base concentration - none",
                  S(t, {{"case", "none"}}, m),
                  S(t, {{"case", "base"}}, m),
                  row("none"),
                  row("base"),
                  "(6 pairs)"),
      ThesisTrend("+ base concentration - none, iae 200-1800 s",
                  S(t, {{"case", "none"}}, iae),
                  S(t, {{"case", "base"}}, iae),
                  row("none"),
                  row("base"),
                  "(0-1700 s)"),
      ThesisTrend("+ mixer volume - base concentration",
                  S(t, {{"case", "base"}}, m),
                  S(t, {{"case", "volume"}}, m),
                  row("base"),
                  row("volume"),
                  "(6 pairs)"),
      ThesisTrend("+ pH bias +0.67 - mixer volume",
                  S(t, {{"case", "volume"}}, m),
                  S(t, {{"case", "ph-bias-plus"}}, m),
                  TV("t6.4/volume/+"),
                  TV("t6.4/ph-bias/+"),
                  "(\"+\", 2 pairs)"),
      ThesisTrend("+ pH bias -0.67 - mixer volume",
                  S(t, {{"case", "volume"}}, m),
                  S(t, {{"case", "ph-bias-minus"}}, m),
                  TV("t6.4/volume/-"),
                  TV("t6.4/ph-bias/-"),
                  "(\"-\", 3 pairs)"),
      ThesisTrend("+ base-meter bias +0.095 - pH bias +0.67",
                  S(t, {{"case", "ph-bias-plus"}}, m),
                  S(t, {{"case", "flow-bias-plus"}}, m),
                  TV("t6.4/ph-bias/+"),
                  TV("t6.4/flow-bias/+"),
                  "(\"+\", 2 pairs)"),
      ThesisTrend("+ base-meter bias -0.095 - pH bias -0.67",
                  S(t, {{"case", "ph-bias-minus"}}, m),
                  S(t, {{"case", "flow-bias-minus"}}, m),
                  TV("t6.4/ph-bias/-"),
                  TV("t6.4/flow-bias/-"),
                  "(\"-\", 3 pairs)"),
      ThesisTrend("+ wastewater-meter bias +0.095 - pH bias +0.67",
                  S(t, {{"case", "ph-bias-plus"}}, m),
                  S(t, {{"case", "af-bias-plus"}}, m),
                  TV("t6.4/ph-bias/+"),
                  TV("t6.4/flow-bias/+"),
                  "(\"+\", 2 pairs)"),
      ThesisTrend("+ wastewater-meter bias -0.095 - pH bias -0.67",
                  S(t, {{"case", "ph-bias-minus"}}, m),
                  S(t, {{"case", "af-bias-minus"}}, m),
                  TV("t6.4/ph-bias/-"),
                  TV("t6.4/flow-bias/-"),
                  "(\"-\", 3 pairs)"),
  };
  rows[3].summarize = false;
  // Once pmbc has lost the step (rows 4 and 5, below), a row's step compares broken runs:
  // shown, not counted in the summary.
  const std::size_t main = ctx.MainColumn();
  const Column& mc = ctx.columns()[main];
  const bool lost_rows_4_5 = ctx.LostControl(mc, S(t, {{"case", "ph-bias-plus"}}, m)).first > 0 ||
                             ctx.LostControl(mc, S(t, {{"case", "ph-bias-minus"}}, m)).first > 0;
  if (lost_rows_4_5) {
    for (std::size_t k = 5; k < rows.size(); ++k) {
      rows[k].summarize = false;
      rows[k].claim += " (not in the summary: pmbc has lost control here)";
    }
  }
  const std::vector<TrendRow> trends = CompareTrends(ctx, "Table 6.4", rows);
  os << Record(trends, ctx, out) << "\n";
  const TrendVerdict every_verdict = trends[0].cells[main].verdict;

  const batch::SampleStats every_pct = ctx.PairedStats(mc, every.a, every.b);
  const double none_mean = ctx.Stats(mc, every.a).mean;
  os << "In pmbc's reading of the listing (" << ctx.ShortName(mc) << ") every error costs "
     << DiffCi(every_pct, 0, 100.0 / none_mean, " %")
     << " of the no-error IAE, against the thesis's +4 %: "
     << (every_verdict == TrendVerdict::kAgrees
             ? "the thesis's conclusion holds."
             : "**the thesis's \"inconsequential\" does not hold**.")
     << "\n\n";

  os << "### Does the controller keep control?\n\n"
     << "Seeds whose true effluent pH is outside set point +- 1 for more than "
     << Fixed(kLostControlOutsideS, 0)
     << " s of the 1800 s (\"loses control\"; the base case spends about 100-200 s outside after "
        "its two upsets):\n\n"
     << LostTable(
            ctx,
            {{"no errors", S(t, {{"case", "none"}}, m)},
             {"+ base concentration", S(t, {{"case", "base"}}, m)},
             {"+ mixer volume", S(t, {{"case", "volume"}}, m)},
             {"+ pH bias +0.67", S(t, {{"case", "ph-bias-plus"}}, m)},
             {"+ pH bias -0.67", S(t, {{"case", "ph-bias-minus"}}, m)},
             {"+ base-meter bias +0.095", S(t, {{"case", "flow-bias-plus"}}, m)},
             {"+ base-meter bias -0.095", S(t, {{"case", "flow-bias-minus"}}, m)},
             {"+ wastewater-meter bias +0.095", S(t, {{"case", "af-bias-plus"}}, m)},
             {"+ wastewater-meter bias -0.095", S(t, {{"case", "af-bias-minus"}}, m)},
             {"alone: base concentration", S(rd, {{"case", "alone-base"}}, m)},
             {"alone: mixer volume", S(rd, {{"case", "alone-volume"}}, m)},
             {"alone: pH bias +0.67", S(rd, {{"case", "alone-ph-bias-plus"}}, m)},
             {"alone: pH bias -0.67", S(rd, {{"case", "alone-ph-bias-minus"}}, m)},
             {"alone: base-meter bias +0.095", S(rd, {{"case", "alone-bf-bias-plus"}}, m)},
             {"alone: base-meter bias -0.095", S(rd, {{"case", "alone-bf-bias-minus"}}, m)},
             {"alone: wastewater-meter bias +0.095", S(rd, {{"case", "alone-af-bias-plus"}}, m)},
             {"alone: wastewater-meter bias -0.095", S(rd, {{"case", "alone-af-bias-minus"}}, m)}})
     << "\n";

  os << "**How pmbc's controller loses the step.** With +0.67 in the effluent reading, AdaptPar "
        "fits the fictitious acid to an effluent point that is 0.67 pH off the base CalBase says "
        "is there; at the 400 s upset it returns a negative Af (or ends on its bound dGf = 0), "
        "SSINV's base flow for it is negative and is clipped to 0 L/min, and since the listing's "
        "trigger compares SSINV's result *before* clipping with the set point in force (SPEC 1.7), "
        "the change of set point stays above 0.01 L/min at every instant and the model is not "
        "fitted again while the base stays off. Traced run by run on the thesis's four seeds: with "
        "-0.67 the 400 s upset is survived; after the 1200 s upset all three points lie low on the "
        "curve and the fits end on their bound dGf = 0 (a strong acid), which leaves the base near "
        "zero and the effluent near pH 2.5-3 to the end (as 6.8 describes for its bad weights). A "
        "bias on the base flow meter makes CalBase's base estimates 8.6 % wrong and loses control "
        "within the first seconds. The counts (seeds in which the model's Af went below zero; "
        "seeds with a fit on the bound dGf = 0; time with the base set point at 0 L/min):\n\n";
  {
    std::vector<std::pair<std::string, Side>> cases = {
        {"no errors", S(t, {{"case", "none"}}, "af_fict_min")},
        {"+ pH bias +0.67", S(t, {{"case", "ph-bias-plus"}}, "af_fict_min")},
        {"+ pH bias -0.67", S(t, {{"case", "ph-bias-minus"}}, "af_fict_min")},
        {"+ base-meter bias +0.095", S(t, {{"case", "flow-bias-plus"}}, "af_fict_min")},
        {"+ base-meter bias -0.095", S(t, {{"case", "flow-bias-minus"}}, "af_fict_min")},
        {"alone: pH bias +0.67", S(rd, {{"case", "alone-ph-bias-plus"}}, "af_fict_min")},
        {"alone: pH bias -0.67", S(rd, {{"case", "alone-ph-bias-minus"}}, "af_fict_min")},
        {"alone: base-meter bias +0.095", S(rd, {{"case", "alone-bf-bias-plus"}}, "af_fict_min")},
        {"alone: base-meter bias -0.095", S(rd, {{"case", "alone-bf-bias-minus"}}, "af_fict_min")}};
    os << "| | ";
    for (const Column& c : ctx.columns()) os << "Af < 0, " << ctx.ShortName(c) << " | ";
    for (const Column& c : ctx.columns()) os << "dGf = 0, " << ctx.ShortName(c) << " | ";
    for (const Column& c : ctx.columns()) os << "set point 0 [s], " << ctx.ShortName(c) << " | ";
    os << "\n|---|";
    for (std::size_t k = 0; k < 3 * ctx.columns().size(); ++k) os << "---:|";
    os << "\n";
    for (const auto& [label, side] : cases) {
      Side bound = side, zero = side;
      bound.measure = "fits_on_bound";
      zero.measure = "time_setpoint_zero_s";
      os << "| " << label << " |" << CountCells(ctx, side, 0.0)
         << CountCells(ctx, bound, 0.5, true);
      for (const Column& c : ctx.columns()) os << " " << MeanCi(ctx.Stats(c, zero), 0) << " |";
      os << "\n";
    }
  }
  os << "\n";

  os << "### Other readings of the bias\n\n"
     << "The thesis says only that \"the effluent pH value read by the controller had a continuous "
        "bias of 0.67 pH units added (or subtracted ...) to the measurable value\". pmbc adds it "
        "to the effluent reading wherever the listing uses it (the GMC law, the trigger, the IAE "
        "and, filtered, AdaptPar). Other readings (`studies/table-6-4-readings.toml`):\n\n"
     << "- *control law only* (`instruments.ph_bias_scope = \"control-law\"`): the bias is in the "
        "unfiltered reading of the GMC law, the trigger and the IAE, not in the filtered readings "
        "AdaptPar fits. The model stays right, but the GMC law has no integral left to remove the "
        "offset (trigger 1 zeroes it at every steady instant), so the reading can stay off the set "
        "point by up to bias / K1 = 0.54 and the IAE grows (below);\n"
     << "- *all three probes* biased alike (one calibration shared by the probes): the fit sees a "
        "consistent shift;\n"
     << "- *the IAE of the unbiased reading* (the bias only in what the controller reads, the "
        "thesis's IAE of the true reading): a controller that held the biased reading at 7 would "
        "leave the true pH 0.67 off, adding 0.67 x 1700 s = 1139 pH s to the 0-1700 s IAE, twice "
        "the thesis's whole figure; so the thesis's IAE must be of the biased reading, as pmbc's "
        "is;\n"
     << "- *the sign convention* (the thesis's \"+\" being pmbc's \"-\"): the level table shows "
        "both signs; pmbc's two signs are alike in kind (both lose control), so swapping them does "
        "not bring the thesis's numbers back.\n\n";
  bool any_reading_holds = false;
  {
    auto pct = [&](const std::string& label, const std::string& study, const std::string& cases) {
      TrendSpec tr;
      tr.claim = label;
      tr.a = S(t, {{"case", "none"}}, m);
      tr.b = S(study, {{"case", cases}}, m);
      tr.thesis = every.thesis;
      tr.direction = Claim::kSlight;
      tr.band = kInconsequentialBand;
      tr.percent = true;
      tr.summarize = false;
      return tr;
    };
    const std::vector<TrendSpec> readings = {
        pct("as shipped, base meter", t, "flow-bias-plus|flow-bias-minus"),
        pct("as shipped, wastewater meter", t, "af-bias-plus|af-bias-minus"),
        pct("control law only, base meter",
            rd,
            "flow-bias-plus-control-law|flow-bias-minus-control-law"),
        pct("control law only, wastewater meter",
            rd,
            "af-bias-plus-control-law|af-bias-minus-control-law"),
        pct("all three probes, wastewater meter",
            rd,
            "af-bias-plus-all-probes|af-bias-minus-all-probes"),
        pct("pH bias alone (+ and -)", rd, "alone-ph-bias-plus|alone-ph-bias-minus"),
        pct("wastewater-meter bias alone (+ and -)", rd, "alone-af-bias-plus|alone-af-bias-minus"),
        pct("base concentration alone", rd, "alone-base"),
        pct("mixer volume alone", rd, "alone-volume")};
    const std::vector<TrendRow> reading_rows = CompareTrends(ctx, "Table 6.4 readings", readings);
    os << "Every error (+ and -) against no errors, % of the no-error IAE, under each reading "
          "[within +-10 %]:\n\n"
       << Record(reading_rows, ctx, out) << "\n";
    for (std::size_t k = 2; k < 5; ++k)
      any_reading_holds |= reading_rows[k].cells[main].verdict == TrendVerdict::kAgrees;
    os << LostTable(
              ctx,
              {{"control law only: pH bias +0.67",
                S(rd, {{"case", "ph-bias-plus-control-law"}}, m)},
               {"control law only: pH bias -0.67",
                S(rd, {{"case", "ph-bias-minus-control-law"}}, m)},
               {"control law only: + wastewater meter +0.095",
                S(rd, {{"case", "af-bias-plus-control-law"}}, m)},
               {"control law only: + wastewater meter -0.095",
                S(rd, {{"case", "af-bias-minus-control-law"}}, m)},
               {"control law only: + base meter +0.095",
                S(rd, {{"case", "flow-bias-plus-control-law"}}, m)},
               {"control law only: + base meter -0.095",
                S(rd, {{"case", "flow-bias-minus-control-law"}}, m)},
               {"all probes: pH bias +0.67", S(rd, {{"case", "ph-bias-plus-all-probes"}}, m)},
               {"all probes: pH bias -0.67", S(rd, {{"case", "ph-bias-minus-all-probes"}}, m)}})
       << "\n";
  }
  const LevelVerdict none_level = none_row.verdicts[main].verdict;
  int lost_4_5 = 0, runs_4_5 = 0;
  for (const char* c : {"ph-bias-plus",
                        "ph-bias-minus",
                        "flow-bias-plus",
                        "flow-bias-minus",
                        "af-bias-plus",
                        "af-bias-minus"}) {
    const auto [lost, n] = ctx.LostControl(mc, S(t, {{"case", c}}, m));
    lost_4_5 += lost;
    runs_4_5 += n;
  }
  std::ostringstream verdict;
  verdict
      << "The level of the error-free runs "
      << (none_level == LevelVerdict::kConsistent
              ? "is the thesis's"
              : "differs from the thesis's (" + std::string(ToString(none_level)) + ")")
      << "; the errors' cost "
      << (every_verdict == TrendVerdict::kAgrees ? "is the thesis's too" : "is not")
      << ": every error, + and -, raises pmbc's IAE by "
      << DiffCi(every_pct, 0, 100.0 / none_mean, " %") << " over " << ctx.Phrase(mc)
      << ", against the thesis's +4 %; with the pH bias (rows 4-5) pmbc loses the step in "
      << lost_4_5 << " of " << runs_4_5 << " runs."
      << (any_reading_holds
              ? " One of the other readings of the bias gives the thesis's few per cent (above)."
              : " No reading of the bias tried here gives the thesis's few per cent.")
      << " In pmbc, with the bias in the fit the controller loses the step, with the bias in the "
         "control law only it keeps control but carries a steady offset in the reading, and a bias "
         "on the base flow meter (the table's reading of row 5) breaks the loop in either reading.";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict
     << " What in the thesis could explain it: the bias's reach (not stated), a controller with an "
        "integral that survives re-parameterization (chapter 7 proposes one), a trigger that tests "
        "the clipped set point (the listing tests the unclipped one), or errors smaller than "
        "stated. The first 200 s matter too: the listing's initial state is the steady state for "
        "the model's 0.1 M titrant, so the real 0.1093 M gives a start-up transient that the "
        "0-1700 s window counts and the 200-1800 s window does not (the second base-concentration "
        "row above), while the thesis's rows 1-3 show no such cost.\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
