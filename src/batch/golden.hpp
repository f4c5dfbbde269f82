// Regression against stored results: compare a batch's results with a golden file (the
// CSV of `pmbc report --per-case --csv`), measure by measure, within tolerances such as
// "iae=abs:1e-3,default=rel:1e-9". [docs/batch.md]
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "common/name_table.hpp"
#include "io/csv.hpp"

namespace pmbc::batch {

//! How a tolerance is measured: absolute or relative to the golden number.
enum class ToleranceKind { kAbs, kRel };
inline constexpr NameTable<ToleranceKind> kToleranceKindNames{
    {{ToleranceKind::kAbs, "abs"}, {ToleranceKind::kRel, "rel"}}};

//! How far a number may move: |new - golden| <= value (abs) or <= value |golden| (rel).
struct Tolerance {
  using Kind = ToleranceKind;
  Kind kind = Kind::kRel;
  double value = 1e-9;
  [[nodiscard]] bool Accepts(double golden, double now) const;
  [[nodiscard]] std::string Text() const;  //!< "abs:0.001"
};

//! Per-measure tolerances and a default.
struct Tolerances {
  std::map<std::string, Tolerance> per_measure;
  Tolerance fallback;  //!< "default=": rel:1e-9 unless given
  [[nodiscard]] const Tolerance& For(const std::string& measure) const;
  [[nodiscard]] std::string Text() const;
};

//! Parses "iae=abs:1e-3,default=rel:1e-9" (measure or "default" = abs|rel:value, value >= 0).
//! Throws InputError naming --tolerance.
Tolerances ParseTolerances(const std::string& text);

//! One number that moved (or a case or status that does not match).
struct Moved {
  std::string case_id;      //!< the new case's id ("" when the golden case is missing)
  std::string coordinates;  //!< "split.fixed=0.7 seed=747"
  std::string measure;      //!< a measure, "status", or "case" (missing)
  std::string golden;       //!< the golden cell ("" = empty)
  std::string now;          //!< the new value as text
  std::string tolerance;    //!< the tolerance it broke
};

struct Comparison {
  int golden_cases = 0;               //!< rows of the golden file
  int compared_numbers = 0;           //!< cells compared
  int not_in_golden = 0;              //!< cases of the study without a golden row (not compared)
  std::vector<std::string> measures;  //!< the measures compared (golden columns)
  std::vector<Moved> moved;
  //! The code revisions that made the golden rows (its "revision" column; "" = empty cell),
  //! with their counts; empty when the file has no such column. Never compared.
  std::map<std::string, std::int64_t> golden_revisions;
};

//! Checks `golden` against the study's design before any case runs: the coordinate columns
//! and the seed column are there, and at least one measure column; each seed is a whole
//! number, each status ok or failed, each measure cell a number or empty; no case appears
//! twice; and some row is a case of the study (else it is another study's golden file).
//! The provenance columns (io::kProvenanceKeys) are not checked. Throws InputError naming the
//! file and the line (and the column).
void CheckGolden(const ReportDesign& design, const io::CsvTable& golden);

//! Compares `rows` with `golden` (checked first with CheckGolden), matching rows by their
//! coordinates and seed; the golden file's provenance columns (io::kProvenanceKeys:
//! pmbc_version, revision) are read, never compared. Throws InputError when the golden file
//! lacks a coordinate column, the seed column or every measure column, or holds a case twice.
Comparison CompareGolden(const ReportDesign& design,
                         const std::vector<ResultRow>& rows,
                         const io::CsvTable& golden,
                         const Tolerances& tolerances);

//! The moved numbers as a Markdown table: case, coordinates, measure, golden, new, tolerance.
std::string MovedTable(const Comparison& c);

}  // namespace pmbc::batch
