// ## Section 6.7: the split calculator against the fixed 60/40 split, on the ramp and on the step.
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Section67(const Context& ctx) {
  const std::string st = "section-6-7";
  SectionResult out;
  out.title = "Section 6.7: fixed against computed split (ramp upset, and the step)";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis**: the split calculator (Appendix G: the base for a midpoint pH of 5.0 "
        "divided by the base for pH 7, clipped to 60/40-80/20, filtered with 0.99 in the text, 0.6 "
        "in the code) against the fixed 60/40: \"no visual differences (and only slight variations "
        "in IAE; 594.8 for the base case controller versus 612.3 for this variable ratio "
        "controller)\"; the split \"seems to add little to control performance\" (7.1).\n\n"
     << "**pmbc**: `studies/section-6-7.toml`, `iae`. The thesis's 594.8 is none of Table 6.5's "
        "60/40 ramp runs (827.9, 556.7, 578.2, 560.2; mean 630.7) but equals Table 6.4's no-error "
        "\"-\" run 2 (a step run): either another ramp run or a number carried over; one run's "
        "figure, it is compared with pmbc's prediction interval of one run.\n\n"
     << Record(CompareLevels(ctx,
                             "6.7",
                             {FromThesis("s6.7/fixed", "fixed 60/40"),
                              FromThesis("s6.7/computed", "computed, filter 0.6 (code)"),
                              FromThesis("s6.7/computed",
                                         "computed, filter 0.99 (text)",
                                         {{"case", "computed-filter-0.99"}})}),
               ctx,
               out)
     << "\n";
  TrendSpec a;
  a.claim = "computed (filter 0.6) - fixed 60/40 [within +-5 %]";
  a.a = S(st, {{"case", "fixed-60-40"}}, "iae");
  a.b = S(st, {{"case", "computed"}}, "iae");
  a.thesis = TV1("s6.7/computed") - TV1("s6.7/fixed");
  a.direction = Claim::kSlight;
  TrendSpec b = a;
  b.claim = "computed (filter 0.99) - fixed 60/40 [within +-5 %]";
  b.b = S(st, {{"case", "computed-filter-0.99"}}, "iae");
  const std::vector<TrendRow> ramp = CompareTrends(ctx, "6.7", {a, b});
  const TrendVerdict ramp_verdict = ramp[0].cells[ctx.MainColumn()].verdict;
  os << Record(ramp, ctx, out) << "\n"
     << LostTable(
            ctx,
            {{"fixed 60/40", a.a}, {"computed, filter 0.6", a.b}, {"computed, filter 0.99", b.b}})
     << "\n";
  std::ostringstream verdict;
  verdict
      << "On the ramp the split calculator (the code's filter 0.6) changes the IAE by "
      << DiffCi(ctx.PairedStats(ctx.columns()[ctx.MainColumn()], a.a, a.b),
                1,
                100.0 / ctx.Stats(ctx.columns()[ctx.MainColumn()], a.a).mean,
                " %")
      << " over " << ctx.Phrase(ctx.columns()[ctx.MainColumn()]) << ": "
      << (ramp_verdict == TrendVerdict::kAgrees ? "slightly, as the thesis says"
          : ramp_verdict == TrendVerdict::kDisagrees
              ? "more than the +-5 % a \"slight\" variation allows"
              : "a few per cent, not resolved against the +-5 % band")
      << "; with the text's slower filter 0.99 (a time constant of about 100 control instants), "
      << DiffCi(ctx.PairedStats(ctx.columns()[ctx.MainColumn()], b.a, b.b),
                1,
                100.0 / ctx.Stats(ctx.columns()[ctx.MainColumn()], b.a).mean,
                " %")
      << " (verdicts, code's filter: " << Verdicts(ctx, ramp[0])
      << "). On the ramp the calculator loses control in "
      << ctx.LostControl(ctx.columns()[ctx.MainColumn()], a.b).first << " of "
      << ctx.LostControl(ctx.columns()[ctx.MainColumn()], a.b).second << " seeds.";

  // On the step.
  const std::string ss = "section-6-7-step";
  const Column& mc = ctx.columns()[ctx.MainColumn()];
  std::vector<double> none = TV("t6.4/none/+");
  for (double x : TV("t6.4/none/-")) none.push_back(x);
  os << "### On the step\n\n"
     << "The thesis compares the two splits only on the ramp; on the step its figures are Table "
        "6.4's no-error runs (fixed 60/40, 0-1700 s: mean 586.1) and Table 6.6's row 1 (the "
        "calculator, target 5.0: 603.1, +2.9 %, window not stated). pmbc: "
        "`studies/section-6-7-step.toml`, with fixed 70/30 to 80/20 as well: the calculator's "
        "split runs to its 0.8 clip before the 400 s upset.\n\n"
     << Record(CompareLevels(ctx,
                             "6.7",
                             {{"fixed 60/40 (Table 6.4, no errors; 0-1700 s)",
                               none,
                               S(ss, {{"case", "fixed-60-40"}}, "iae_0_1700"),
                               -1,
                               "586.1 (mean of 6)"},
                              {"computed, filter 0.6 (Table 6.6, row 1)",
                               TV("t6.6/row1"),
                               S(ss, {{"case", "computed"}}, "iae"),
                               -1,
                               ""}}),
               ctx,
               out)
     << "\n";
  TrendSpec on_step = ThesisTrend("computed (filter 0.6) - fixed 60/40, step",
                                  S(ss, {{"case", "fixed-60-40"}}, "iae"),
                                  S(ss, {{"case", "computed"}}, "iae"),
                                  {TV1("s6.5/mean-none")},
                                  TV("t6.6/row1"),
                                  "(603.1 - 586.1)");
  os << Record(CompareTrends(ctx, "6.7", {on_step}), ctx, out) << "\n"
     << "Seeds that lose control on the step:\n\n"
     << LostTable(
            ctx,
            {{"fixed 60/40", S(ss, {{"case", "fixed-60-40"}}, "iae")},
             {"fixed 70/30", S(ss, {{"case", "fixed-70-30"}}, "iae")},
             {"fixed 75/25 (the thesis's recommendation)", S(ss, {{"case", "fixed-75-25"}}, "iae")},
             {"fixed 80/20", S(ss, {{"case", "fixed-80-20"}}, "iae")},
             {"computed, filter 0.6", S(ss, {{"case", "computed"}}, "iae")},
             {"computed, filter 0.99", S(ss, {{"case", "computed-filter-0.99"}}, "iae")}})
     << "\n";
  const auto [l80, n80] = ctx.LostControl(mc, S(ss, {{"case", "fixed-80-20"}}, "iae"));
  const auto [l75, n75] = ctx.LostControl(mc, S(ss, {{"case", "fixed-75-25"}}, "iae"));
  const auto [lc, nc] = ctx.LostControl(mc, S(ss, {{"case", "computed"}}, "iae"));
  const auto [l60, n60] = ctx.LostControl(mc, S(ss, {{"case", "fixed-60-40"}}, "iae"));
  verdict
      << " On the step the calculator loses control in " << lc << " of " << nc << " seeds ("
      << ctx.ShortName(mc) << "), and a fixed 80/20 split, the split the calculator reaches, in "
      << l80 << " of " << n80 << "; 75/25, the split the thesis recommends, in " << l75 << " of "
      << n75 << ", 60/40 in " << l60 << " of " << n60
      << ". The loss belongs to the high split on the step, not to the calculator as such: the "
         "thesis's \"inconsequential effect\" of the calculator and its recommendation of 75/25 "
         "rest on the ramp alone.";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict << "\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
