// ## Section 6.4: the finishing blender against the effluent it blends (W89 Figure 6.12).
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Section64(const Context& ctx) {
  const std::string st = "section-6-4";
  SectionResult out;
  out.title = "Section 6.4: the finishing blender";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis** (Figure 6.12; no numbers): a blender of about 100 s residence time after "
        "the effluent damps the pH deviations; \"the effluent blending tank reduced both the total "
        "amount of time that the effluent pH was out of specification and the magnitude of the "
        "excursion\" (also the conclusions, 7.1).\n\n"
     << "**pmbc**: `studies/section-6-4.toml` (the step with a 5.2 L blender, "
        "`scenarios/blender.toml`). The controller still reads mixer 2's effluent, so the effluent "
        "is the step run's; each seed compares the blender's outlet with the effluent of the same "
        "run (b = blender, a = effluent), on the true pH.\n\n";
  auto tr = [&](const std::string& claim,
                const std::string& a,
                const std::string& b,
                Claim c,
                bool sum = true) {
    TrendSpec t;
    t.claim = claim;
    t.a = S(st, {{"case", "blender"}}, a);
    t.b = S(st, {{"case", "blender"}}, b);
    t.direction = c;
    t.thesis_text = c == Claim::kLower ? "lower" : "higher";
    t.summarize = sum;
    return t;
  };
  const std::vector<TrendRow> trends =
      CompareTrends(ctx,
                    "6.4",
                    {tr("blender - effluent: highest pH (the excursion's magnitude)",
                        "ph_out_max",
                        "blender_ph_max",
                        Claim::kLower),
                     tr("blender - effluent: lowest pH (the excursion's magnitude)",
                        "ph_out_min",
                        "blender_ph_min",
                        Claim::kHigher),
                     tr("blender - effluent: time outside 7 +- 0.5 [s] (time out of specification)",
                        "time_outside_setpoint_0_5_s",
                        "blender_time_outside_setpoint_0_5_s",
                        Claim::kLower),
                     tr("blender - effluent: time outside 7 +- 1 [s] (time out of specification)",
                        "time_outside_setpoint_1_s",
                        "blender_time_outside_setpoint_1_s",
                        Claim::kLower),
                     tr("blender - effluent: IAE of the true pH (not claimed)",
                        "iae_true",
                        "blender_iae_true",
                        Claim::kLower,
                        false)});
  os << MeasureTable(
            ctx,
            {{"effluent: highest pH", S(st, {{"case", "blender"}}, "ph_out_max")},
             {"blender: highest pH", S(st, {{"case", "blender"}}, "blender_ph_max")},
             {"effluent: lowest pH", S(st, {{"case", "blender"}}, "ph_out_min")},
             {"blender: lowest pH", S(st, {{"case", "blender"}}, "blender_ph_min")},
             {"effluent: time outside 7 +- 0.5 [s]",
              S(st, {{"case", "blender"}}, "time_outside_setpoint_0_5_s")},
             {"blender: time outside 7 +- 0.5 [s]",
              S(st, {{"case", "blender"}}, "blender_time_outside_setpoint_0_5_s")},
             {"effluent: time outside 7 +- 1 [s]",
              S(st, {{"case", "blender"}}, "time_outside_setpoint_1_s")},
             {"blender: time outside 7 +- 1 [s]",
              S(st, {{"case", "blender"}}, "blender_time_outside_setpoint_1_s")},
             {"effluent: IAE of the true pH, 200-1800 s", S(st, {{"case", "blender"}}, "iae_true")},
             {"blender: IAE of the true pH, 200-1800 s",
              S(st, {{"case", "blender"}}, "blender_iae_true")}})
     << "\n"
     << Record(trends, ctx, out) << "\n";
  // The main column's verdicts: the peaks (highest pH) and the time outside +- 0.5 and +- 1.
  const std::size_t main = ctx.MainColumn();
  const bool peaks_cut = trends[0].cells[main].verdict == TrendVerdict::kAgrees;
  const bool longer = trends[2].cells[main].verdict == TrendVerdict::kDisagrees &&
                      trends[3].cells[main].verdict == TrendVerdict::kDisagrees;
  const bool shorter = trends[3].cells[main].verdict == TrendVerdict::kAgrees;
  std::ostringstream verdict;
  verdict << (peaks_cut ? "The blender cuts the excursions' peaks ("
                        : "The blender does not measurably cut the excursions' peaks (")
          << Verdicts(ctx, trends[0]) << (peaks_cut ? ") as the thesis says" : ")");
  if (longer) {
    verdict << "; the time out of specification goes the other way: a 100 s first-order lag "
               "spreads each excursion over several residence times, so the blender's outlet "
               "stays outside +- 0.5 and +- 1 longer, not shorter than the effluent it blends.";
  } else if (shorter) {
    verdict << "; its outlet is outside +- 1 for less time than the effluent it blends, as the "
               "thesis says.";
  } else {
    verdict << "; whether its outlet is outside +- 0.5 and +- 1 for less time than the "
               "effluent it blends is not resolved.";
  }
  if (peaks_cut && longer)
    verdict << " The thesis's claim holds for the magnitude, not for the time.";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict;
  if (peaks_cut && longer) {
    os << " What could explain it: the thesis judged from Figure 6.12, where the damping is "
          "what the eye sees; a first-order blender trades the height of an excursion for its "
          "length.";
  }
  os << "\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
