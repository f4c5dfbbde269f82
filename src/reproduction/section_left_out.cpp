// "## What is left out": what the page does not compare, and why.
#include <algorithm>
#include <string>

#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

std::string LeftOut(const Context& ctx) {
  const std::vector<std::string>& engines = ctx.options().engines;
  std::string s = "## What is left out\n\n";
  if (std::find(engines.begin(), engines.end(), "ida") == engines.end()) {
    std::string given;
    for (const std::string& e : engines) given += (given.empty() ? "" : ",") + e;
    s += "- The ida engine's column: not among this run's engines (`--engines " + given +
         "`); `--engines " + given + ",ida` adds it.\n";
  }
  s += "- 6.2's counts of parameterizations (three after the 400 s upset, four after the 1200 s "
       "one) and 6.3's figures (influent pH falls about 0.5, base flow about 17 %; "
       "docs/thesis-decisions.md 10 checks them): they are read off figures, not tables.\n"
       "- 6.1 (regulatory control) and the figures' curves: no numbers to compare.\n"
       "- Table 6.5 over 100 seeds is `studies/table-6-5-100-seeds.toml` (docs/batch.md); this "
       "page uses the `--seeds` of the command for every study.\n"
       "- Other readings of the ambiguities named in SPEC (the ramp's end values, the split filter "
       "0.99 outside 6.7, the text's instrument lags, the correct SSINV denominator) are scenario "
       "options, not run here.\n";
  return s;
}

}  // namespace pmbc::reproduction::detail
