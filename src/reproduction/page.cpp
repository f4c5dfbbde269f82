// The page's assembly: every section computed (section_*.cpp), then the head, "In short",
// how to read it, the summaries (from the sections' rows), the sections, what is left out and
// the transcription.
#include "reproduction/page.hpp"

#include <string>
#include <vector>

#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

std::string ReproductionPage(const Results& results,
                             const ReproduceOptions& o,
                             const Reproduction& run) {
  const Context ctx(results, o);
  const std::vector<SectionResult> sections = {Table64(ctx),
                                               Section62(ctx),
                                               Section64(ctx),
                                               Table65(ctx),
                                               Section67(ctx),
                                               Section68(ctx),
                                               Table66(ctx),
                                               Section69(ctx)};
  // The answers first, then how to read them, the summaries and the tables.
  std::string page =
      PageHeader(ctx, run) + InShort(sections) + HowToRead(ctx) + Summaries(ctx, sections);
  for (const SectionResult& sec : sections) page += sec.markdown;
  page += LeftOut(ctx) + "\n" + TranscriptionTable();
  while (page.size() > 1 && page.back() == '\n' && page[page.size() - 2] == '\n') page.pop_back();
  return page;
}

}  // namespace pmbc::reproduction::detail
