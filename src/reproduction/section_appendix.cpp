// "## Appendix: the thesis's numbers as transcribed": thesis_values.cpp in full.
#include <sstream>
#include <string>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"
#include "reproduction/thesis_values.hpp"

namespace pmbc::reproduction::detail {

std::string TranscriptionTable() {
  std::ostringstream os;
  os << "## Appendix: the thesis's numbers as transcribed\n\n"
     << "Every figure above comes from this table (`src/reproduction/thesis_values.cpp`, checked "
        "against SPEC 3 by `tests/reproduction/reproduction_test.cpp`). \"As printed\" is the "
        "OCR's text; `?` marks a digit the OCR lost.\n\n"
     << "| id | source | what | as printed | values | study | cases | seed | measure |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const ThesisValue& v : ThesisValues()) {
    std::string cases;
    for (const auto& [c, l] : v.select) cases += (cases.empty() ? "" : ", ") + c + " = " + l;
    os << "| `" << v.id << "` | " << v.source << " | " << EscapeCell(v.what) << " | "
       << EscapeCell(v.printed) << " | " << JoinNumbers(v.values, 1) << " | " << v.study << " | "
       << EscapeCell(cases) << " | " << (v.seed >= 0 ? std::to_string(v.seed) : "-") << " | "
       << v.measure << " |\n";
  }
  return os.str() + "\n";
}

}  // namespace pmbc::reproduction::detail
