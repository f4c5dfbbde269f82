#include "batch/golden.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "io/provenance.hpp"
#include "scenario/measures.hpp"

namespace pmbc::batch {
namespace {

std::string Key(const std::vector<std::string>& coordinates, const std::string& seed) {
  std::string k;
  for (const std::string& c : coordinates) k += c + '\x1f';
  return k + seed;
}

std::string Describe(const ReportDesign& d,
                     const std::vector<std::string>& coords,
                     const std::string& seed) {
  std::string s;
  for (std::size_t k = 0; k < d.coordinates.size(); ++k)
    s += d.coordinates[k] + "=" + coords[k] + " ";
  return s + "seed=" + seed;
}

}  // namespace

bool Tolerance::Accepts(double golden, double now) const {
  const double diff = std::abs(now - golden);
  if (kind == Kind::kAbs) return diff <= value;
  return diff <= value * std::abs(golden);
}

std::string Tolerance::Text() const {
  return std::string(kToleranceKindNames.Name(kind)) + ":" + io::FormatDouble(value);
}

const Tolerance& Tolerances::For(const std::string& measure) const {
  auto it = per_measure.find(measure);
  return it == per_measure.end() ? fallback : it->second;
}

std::string Tolerances::Text() const {
  std::string s;
  for (const auto& [m, t] : per_measure) s += m + "=" + t.Text() + ",";
  return s + "default=" + fallback.Text();
}

Tolerances ParseTolerances(const std::string& text) {
  Tolerances t;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, end - pos);
    pos = end + 1;
    if (item.empty()) {
      if (end == text.size()) break;
      continue;
    }
    const std::string hint = "; write e.g. iae=abs:1e-3,default=rel:1e-9";
    const auto eq = item.find('=');
    const auto colon = item.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos) {
      throw io::InputError("--tolerance '" + item +
                           "': expected MEASURE=abs:VALUE or MEASURE=rel:VALUE" + hint);
    }
    const std::string name = item.substr(0, eq);
    const std::string kind = item.substr(eq + 1, colon - eq - 1);
    const std::string value = item.substr(colon + 1);
    if (name != "default" && !scenario::FindMeasure(name)) {
      throw io::InputError(
          "--tolerance '" + item + "': '" + name +
          "' is not a measure (nor default); measures are: " + scenario::MeasureNames());
    }
    Tolerance tol;
    const std::optional<ToleranceKind> parsed = kToleranceKindNames.Find(kind);
    if (!parsed) {
      throw io::InputError("--tolerance '" + item + "': '" + kind + "' is neither abs nor rel" +
                           hint);
    }
    tol.kind = *parsed;
    const io::ParsedNumber v = io::ParseNumberText(value);
    if (v.problem != io::NumberProblem::kNone || v.value < 0) {
      throw io::InputError("--tolerance '" + item + "': '" + value + "' is not a number >= 0" +
                           hint);
    }
    tol.value = v.value;
    if (name == "default")
      t.fallback = tol;
    else
      t.per_measure[name] = tol;
  }
  return t;
}

void CheckGolden(const ReportDesign& design, const io::CsvTable& golden) {
  std::vector<std::size_t> coord_col;
  for (const std::string& c : design.coordinates) coord_col.push_back(golden.ColumnIndex(c));
  const std::size_t seed_col = golden.ColumnIndex("seed");
  const auto status_col = golden.FindColumn("status");
  std::vector<std::size_t> measure_cols;
  for (const scenario::Measure& m : scenario::Measures()) {
    if (auto c = golden.FindColumn(m.name)) measure_cols.push_back(*c);
  }
  if (measure_cols.empty()) {
    throw io::InputError(
        golden.file + " line " + std::to_string(golden.header_line) +
        ": no measure columns (iae, ...); give the CSV of pmbc report --per-case --csv");
  }
  const std::set<std::int64_t> seeds(design.seeds.begin(), design.seeds.end());
  std::set<std::string> seen;
  bool any_of_study = false;
  for (const io::CsvRow& g : golden.rows) {
    const std::string& seed = g.cells[seed_col];
    const std::string at = golden.file + " line " + std::to_string(g.line);
    std::int64_t seed_value = 0;
    const auto [ptr, ec] = std::from_chars(seed.data(), seed.data() + seed.size(), seed_value);
    if (ec != std::errc() || ptr != seed.data() + seed.size()) {
      throw io::InputError(at + ", column 'seed': \"" + seed + "\" is not a whole number");
    }
    if (status_col && g.cells[*status_col] != "ok" && g.cells[*status_col] != "failed") {
      throw io::InputError(at + ", column 'status': \"" + g.cells[*status_col] +
                           "\" is neither ok nor failed");
    }
    for (std::size_t c : measure_cols) {
      if (!g.cells[c].empty()) (void)golden.Number(g, c);
    }
    std::vector<std::string> coords;
    bool of_study = seeds.count(seed_value) > 0;
    for (std::size_t k = 0; k < coord_col.size(); ++k) {
      coords.push_back(g.cells[coord_col[k]]);
      const auto& labels = design.labels[k];
      of_study = of_study && std::find(labels.begin(), labels.end(), coords.back()) != labels.end();
    }
    any_of_study = any_of_study || of_study;
    if (!seen.insert(Key(coords, seed)).second) {
      throw io::InputError(at + ": the case " + Describe(design, coords, seed) + " appears twice");
    }
  }
  if (!golden.rows.empty() && !any_of_study) {
    throw io::InputError(golden.file + ": none of its " + std::to_string(golden.rows.size()) +
                         " cases is a case of study '" + design.name +
                         "' (its coordinates and seeds); give the golden file of this study");
  }
}

Comparison CompareGolden(const ReportDesign& design,
                         const std::vector<ResultRow>& rows,
                         const io::CsvTable& golden,
                         const Tolerances& tolerances) {
  CheckGolden(design, golden);
  Comparison cmp;
  std::vector<std::size_t> coord_col;
  for (const std::string& c : design.coordinates) coord_col.push_back(golden.ColumnIndex(c));
  const std::size_t seed_col = golden.ColumnIndex("seed");
  const auto status_col = golden.FindColumn("status");
  std::vector<std::pair<std::size_t, std::size_t>>
      measure_cols;  // (golden column, scenario::Measures() index)
  for (std::size_t k = 0; k < scenario::Measures().size(); ++k) {
    if (io::IsProvenanceKey(scenario::Measures()[k].name)) continue;  // never compared
    if (auto c = golden.FindColumn(scenario::Measures()[k].name)) {
      measure_cols.emplace_back(*c, k);
      cmp.measures.push_back(scenario::Measures()[k].name);
    }
  }
  if (measure_cols.empty()) {
    throw io::InputError(
        golden.file + " line " + std::to_string(golden.header_line) +
        ": no measure columns (iae, ...); give the CSV of pmbc report --per-case --csv");
  }
  std::map<std::string, const ResultRow*> by_key;
  for (const ResultRow& r : rows)
    by_key[Key(RowCoordinates(design, r), std::to_string(r.seed))] = &r;
  const auto revision_col = golden.FindColumn("revision");
  std::set<std::string> seen;
  for (const io::CsvRow& g : golden.rows) {
    if (revision_col) cmp.golden_revisions[g.cells[*revision_col]] += 1;
    std::vector<std::string> coords;
    for (std::size_t c : coord_col) coords.push_back(g.cells[c]);
    const std::string seed = g.cells[seed_col];
    const std::string key = Key(coords, seed);
    const std::string where = Describe(design, coords, seed);
    if (!seen.insert(key).second) {
      throw io::InputError(golden.file + " line " + std::to_string(g.line) + ": the case " + where +
                           " appears twice");
    }
    cmp.golden_cases += 1;
    auto it = by_key.find(key);
    if (it == by_key.end()) {
      cmp.moved.push_back({"",
                           where,
                           "case",
                           "present (line " + std::to_string(g.line) + ")",
                           "not in the study",
                           ""});
      continue;
    }
    const ResultRow& r = *it->second;
    if (status_col) {
      const std::string now = r.ok ? "ok" : "failed";
      cmp.compared_numbers += 1;
      if (g.cells[*status_col] != now)
        cmp.moved.push_back({r.case_id, where, "status", g.cells[*status_col], now, "equal"});
    }
    for (const auto& [col, k] : measure_cols) {
      const std::string& cell = g.cells[col];
      const auto& now = r.measures[k];
      const std::string& name = scenario::Measures()[k].name;
      const Tolerance& tol = tolerances.For(name);
      cmp.compared_numbers += 1;
      const std::string now_text = now ? io::FormatDouble(*now) : "";
      if (cell.empty() || !now) {
        if (cell.empty() != !now)
          cmp.moved.push_back({r.case_id, where, name, cell, now_text, tol.Text()});
        continue;
      }
      const double g_value = io::ParseNumber(cell, golden.file, g.line, name);
      if (!tol.Accepts(g_value, *now))
        cmp.moved.push_back({r.case_id, where, name, cell, now_text, tol.Text()});
    }
  }
  for (const auto& [key, row] : by_key) {
    if (!seen.count(key)) cmp.not_in_golden += 1;
  }
  return cmp;
}

std::string MovedTable(const Comparison& c) {
  std::ostringstream os;
  os << "| case | coordinates | measure | golden | new | tolerance "
        "|\n|---|---|---|---:|---:|---|\n";
  for (const Moved& m : c.moved) {
    os << "| " << (m.case_id.empty() ? "-" : m.case_id) << " | " << m.coordinates << " | "
       << m.measure << " | " << (m.golden.empty() ? "(empty)" : m.golden) << " | "
       << (m.now.empty() ? "(empty)" : m.now) << " | " << m.tolerance << " |\n";
  }
  return os.str();
}

}  // namespace pmbc::batch
