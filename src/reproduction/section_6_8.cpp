// ## Section 6.8: the least-squares weights on the step (W89 Figure 6.14).
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Section68(const Context& ctx) {
  const std::string st = "section-6-8";
  const std::string eq = "0.333333/0.333333/0.333333", w25 = "0.25/0.25/0.5", w10 = "0.1/0.4/0.5";
  SectionResult out;
  out.title = "Section 6.8: weights in the least squares (step upsets)";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis** (Figure 6.14, no IAE): with weights 0.1, 0.4, 0.5 the controller \"shows "
        "adequate control over the entire time region\"; with 0.25, 0.25, 0.5 only from 100 to "
        "1200 s: after the 1200 s upset all three pH points lie low on the titration curve, the "
        "model is fitted on insufficient data and the effluent stays about 2.5 pH units off, "
        "recovering slowly.\n\n"
     << "**pmbc**: `studies/section-6-8.toml`, with the fixed 60/40 split of the base case and "
        "with the split calculator (the thesis does not say which split the figure ran; Table "
        "6.6's rows with these weights use the calculator). Windows: `iae` is 1200-1800 s there, "
        "`iae_0_1700` 0-1200 s.\n\n";
  auto side = [&](const std::string& split, const std::string& w, const std::string& m) {
    return S(st, {{"split", split}, {"weights", w}}, m);
  };
  std::vector<std::pair<std::string, Side>> rows;
  for (const std::string& sp : {std::string("0.6"), std::string("computed")}) {
    for (const auto& [w, name] : {std::pair{eq, "0.33 each"},
                                  std::pair{w25, "0.25, 0.25, 0.5"},
                                  std::pair{w10, "0.1, 0.4, 0.5"}}) {
      rows.push_back(
          {std::string(sp == "0.6" ? "fixed 60/40" : "computed split") + ", weights " + name,
           side(sp, w, "iae")});
    }
  }
  os << "IAE after the 1200 s upset (1200-1800 s):\n\n" << MeasureTable(ctx, rows) << "\n";
  std::vector<std::pair<std::string, Side>> before = rows;
  for (auto& r : before) r.second.measure = "iae_0_1700";
  os << "IAE before it (0-1200 s):\n\n" << MeasureTable(ctx, before) << "\n";
  std::vector<std::pair<std::string, Side>> trough = rows;
  for (auto& r : trough) r.second.measure = "ph_out_min";
  os << "Lowest true effluent pH (the thesis: about 4.5 with 0.25, 0.25, 0.5):\n\n"
     << MeasureTable(ctx, trough) << "\n"
     << "Seeds that lose control:\n\n"
     << LostTable(ctx, rows) << "\n";
  TrendSpec f;
  f.claim = "weights 0.25,0.25,0.5 - 0.1,0.4,0.5, IAE 1200-1800 s, fixed 60/40";
  f.a = side("0.6", w10, "iae");
  f.b = side("0.6", w25, "iae");
  f.direction = Claim::kHigher;
  f.thesis_text = "higher (2.5 pH off)";
  TrendSpec c = f;
  c.claim = "weights 0.25,0.25,0.5 - 0.1,0.4,0.5, IAE 1200-1800 s, computed split";
  c.a = side("computed", w10, "iae");
  c.b = side("computed", w25, "iae");
  const std::vector<TrendRow> trends = CompareTrends(ctx, "6.8", {f, c});
  os << Record(trends, ctx, out) << "\n";
  const Column& mc = ctx.columns()[ctx.MainColumn()];
  const auto [lost10, n10] = ctx.LostControl(mc, side("0.6", w10, "iae"));
  const auto [lostc10, nc10] = ctx.LostControl(mc, side("computed", w10, "iae"));
  const auto [lost25, n25] = ctx.LostControl(mc, side("0.6", w25, "iae"));
  const TrendVerdict vf = trends[0].cells[ctx.MainColumn()].verdict;
  std::ostringstream verdict;
  verdict
      << "With the fixed split, weights 0.1, 0.4, 0.5 keep control in " << (n10 - lost10) << " of "
      << n10 << " seeds (" << ctx.ShortName(mc) << "), and 0.25, 0.25, 0.5 in " << (n25 - lost25)
      << " of " << n25 << "; after 1200 s the latter are "
      << (vf == TrendVerdict::kAgrees      ? "worse, the thesis's ordering"
          : vf == TrendVerdict::kDisagrees ? "better, against the thesis"
                                           : "not measurably worse")
      << " (" << Verdicts(ctx, trends[0])
      << "). With the split calculator, 0.1, 0.4, 0.5 keep control in " << (nc10 - lostc10)
      << " of " << nc10
      << " seeds: the calculator itself loses the step (Table 6.6, row 1), whatever the weights. "
         "The thesis's 2.5-unit offset after 1200 s appears in pmbc as the seeds whose model is "
         "fitted on the low part of the curve and stays there (the lowest pH in the table of this "
         "section).";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict << "\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
