// "## In short" and the two summaries, made from the sections' computed rows (never from
// their Markdown).
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "reproduction/markdown.hpp"
#include "reproduction/sections.hpp"

namespace pmbc::reproduction::detail {

std::string InShort(const std::vector<SectionResult>& sections) {
  std::string s = "## In short\n\n";
  for (const SectionResult& sec : sections) {
    if (!sec.verdict.empty()) s += "- **" + sec.Name() + "**: " + sec.verdict + "\n";
  }
  return s + "\n";
}

std::string Summaries(const Context& ctx, const std::vector<SectionResult>& sections) {
  const std::vector<Column>& columns = ctx.columns();
  std::vector<const LevelRow*> levels;
  std::vector<const TrendRow*> trends;
  for (const SectionResult& sec : sections) {
    for (const LevelRow& l : sec.levels) {
      if (l.spec.summarize) levels.push_back(&l);
    }
    for (const TrendRow& t : sec.trends) {
      if (t.spec.summarize) trends.push_back(&t);
    }
  }
  std::ostringstream os;
  os << "## Summary: the thesis's numbers\n\n"
     << "Level verdicts per section (thesis figures consistent with pmbc's / pmbc higher / pmbc "
        "lower; the tables below give each):\n\n| section | figures |";
  for (const Column& c : columns) os << " " << ctx.ShortName(c) << " |";
  os << "\n|---|---:|";
  for (std::size_t k = 0; k < columns.size(); ++k) os << "---|";
  os << "\n";
  // Sections in the order their first level appears.
  std::vector<std::string> names;
  for (const LevelRow* l : levels) {
    if (std::find(names.begin(), names.end(), l->section) == names.end())
      names.push_back(l->section);
  }
  for (const std::string& name : names) {
    int n = 0;
    for (const LevelRow* l : levels) n += l->section == name;
    os << "| " << name << " | " << n << " |";
    for (std::size_t k = 0; k < columns.size(); ++k) {
      int consistent = 0, higher = 0, lower = 0;
      for (const LevelRow* l : levels) {
        if (l->section != name) continue;
        const LevelVerdict v = l->verdicts[k].verdict;
        consistent += v == LevelVerdict::kConsistent;
        higher += v == LevelVerdict::kPmbcHigher;
        lower += v == LevelVerdict::kPmbcLower;
      }
      os << " " << consistent << " / " << higher << " / " << lower << " |";
    }
    os << "\n";
  }
  os << "\n## Summary: the thesis's trends\n\n| section | claim (b - a) | thesis |";
  for (const Column& c : columns) os << " " << ctx.ShortName(c) << " |";
  os << "\n|---|---|---:|";
  for (std::size_t k = 0; k < columns.size(); ++k) os << "---|";
  os << "\n";
  for (const TrendRow* t : trends) {
    os << "| " << t->section << " | " << EscapeCell(t->spec.claim) << " | " << t->thesis << " |";
    for (const TrendCell& cell : t->cells) os << " " << Bold(cell.verdict) << " |";
    os << "\n";
  }
  os << "\nIn all:";
  for (std::size_t k = 0; k < columns.size(); ++k) {
    int agree = 0, disagree = 0, unresolved = 0;  // "-" (too few runs) counts as unresolved
    for (const TrendRow* t : trends) {
      const TrendVerdict v = t->cells[k].verdict;
      agree += v == TrendVerdict::kAgrees;
      disagree += v == TrendVerdict::kDisagrees;
      unresolved += v == TrendVerdict::kUnresolved || v == TrendVerdict::kNone;
    }
    os << (k ? ";" : "") << " " << ctx.ShortName(columns[k]) << " " << agree << " agree, "
       << disagree << " disagree, " << unresolved << " unresolved";
  }
  os << ".\n\n";
  return os.str();
}

}  // namespace pmbc::reproduction::detail
