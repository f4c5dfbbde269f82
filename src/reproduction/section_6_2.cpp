// ## Section 6.2: the step run's highest and lowest effluent pH against the thesis's levels.
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

SectionResult Section62(const Context& ctx) {
  SectionResult out;
  out.title = "Section 6.2: the step upsets' levels";
  std::ostringstream os;
  os << "## " << out.title << "\n\n"
     << "**The thesis**: after the 400 s upset the effluent \"begins to level at 12.3 pH units\" "
        "(offset 5.3) until the model is re-parameterized; after the 1200 s upset \"at 4.5 pH "
        "units\" (offset 2.5). pmbc: the highest and lowest true effluent pH of the step run "
        "(`studies/section-6-4.toml`, case step), one run's figure against pmbc's 95 % prediction "
        "interval of one run.\n\n"
     << Record(CompareLevels(ctx,
                             "6.2",
                             {FromThesis("s6.2/peak", "highest effluent pH (after 400 s)"),
                              FromThesis("s6.2/trough", "lowest effluent pH (after 1200 s)")}),
               ctx,
               out)
     << "\n";
  const Column& mc = ctx.columns()[ctx.MainColumn()];
  const batch::SampleStats peak = ctx.Stats(mc, S("section-6-4", {{"case", "step"}}, "ph_out_max"));
  const batch::SampleStats trough =
      ctx.Stats(mc, S("section-6-4", {{"case", "step"}}, "ph_out_min"));
  std::ostringstream verdict;
  verdict << "Over " << ctx.Phrase(mc) << " the effluent peaks at " << MeanCi(peak, 2)
          << " after the 400 s upset (the thesis: 12.3) and falls to " << MeanCi(trough, 2)
          << " after the 1200 s upset (4.5); the run loses control in "
          << ctx.LostControl(mc, S("section-6-4", {{"case", "step"}}, "ph_out_max")).first << " of "
          << peak.n
          << " seeds. The thesis's levels are read off its figure, so a few tenths are within the "
             "reading.";
  out.verdict = verdict.str();
  os << "**Verdict.** " << out.verdict << "\n\n";
  out.markdown = os.str();
  return out;
}

}  // namespace pmbc::reproduction::detail
