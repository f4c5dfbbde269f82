// ## Section 6.9: the weights at set point 9.
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Section69(const Context& ctx) {
  const std::string st = "section-6-9";
  SectionResult out;
  out.title = "Section 6.9: set point 9 (ramp upset)";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis**: at set point 9 \"the controller responses showed adequate control with "
        "practically no deviation in the IAE's (882.6 for weighting factors of 0.25, 0.25, 0.5 "
        "versus 889.3 for equal weighting factors of 0.33)\".\n\n"
     << "**pmbc**: `studies/section-6-9.toml`, `iae`.\n\n"
     << Record(CompareLevels(ctx,
                             "6.9",
                             {FromThesis("s6.9/equal", "equal weights"),
                              FromThesis("s6.9/weights", "0.25, 0.25, 0.5")}),
               ctx,
               out)
     << "\n";
  TrendSpec t;
  t.claim = "weights 0.25,0.25,0.5 - equal weights, set point 9 [within +-5 %]";
  t.a = S(st, {{"weights", "0.333333/0.333333/0.333333"}}, "iae");
  t.b = S(st, {{"weights", "0.25/0.25/0.5"}}, "iae");
  t.thesis = TV1("s6.9/weights") - TV1("s6.9/equal");
  t.direction = Claim::kSlight;
  const std::vector<TrendRow> trends = CompareTrends(ctx, "6.9", {t});
  const TrendVerdict v = trends[0].cells[ctx.MainColumn()].verdict;
  os << Record(trends, ctx, out) << "\n"
     << LostTable(ctx, {{"equal weights", t.a}, {"0.25, 0.25, 0.5", t.b}}) << "\n";
  std::ostringstream verdict;
  verdict
      << "The weights change the IAE by "
      << DiffCi(ctx.PairedStats(ctx.columns()[ctx.MainColumn()], t.a, t.b), 2) << " over "
      << ctx.Phrase(ctx.columns()[ctx.MainColumn()]) << ": "
      << (v == TrendVerdict::kAgrees
              ? "practically no difference at set point 9, as the thesis says"
          : v == TrendVerdict::kDisagrees ? "more than a slight difference"
                                          : "not resolved against the +-5 % band")
      << ". pmbc's fits at set point 9 hardly depend on the weights, where at set point 7 (6.8) "
         "they decide whether the step is kept.";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict << "\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
