// `pmbc report`: tables of a results db grouped by any coordinate of the study, with the
// mean, sample standard deviation and 95 % Student t interval over seeds of each measure,
// and paired differences against a baseline setting; Markdown or CSV; and one row per
// case (the golden files of `pmbc batch --compare`). [docs/batch.md]
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "batch/results_db.hpp"

namespace pmbc::batch {

//! The study as the db records it (the study row's design).
struct ReportDesign {
  std::string name;
  std::string pmbc_version;
  std::vector<std::string> coordinates;          //!< "case" (when listed), then the axes
  std::vector<std::vector<std::string>> labels;  //!< each coordinate's value labels, design order
  std::vector<std::int64_t> seeds;
  std::string rng;
  std::vector<std::string> measures;  //!< the study's measures
  std::int64_t case_count = 0;
};

//! Reads the design of a study row. Throws std::runtime_error when it is malformed.
ReportDesign ParseDesign(const StudyRecord& study);

//! A results row's coordinates: the label of each of design.coordinates ("" when absent).
std::vector<std::string> RowCoordinates(const ReportDesign& design, const ResultRow& row);

//! What to report.
struct ReportOptions {
  std::vector<std::string> by;        //!< coordinates to group by (design order if unset)
  std::vector<std::string> measures;  //!< measures to report
  //! Paired differences against the cases with coordinate `first` at value `second`.
  std::optional<std::pair<std::string, std::string>> baseline;
  bool csv = false;
  bool per_case = false;
};

//! Checks `options` against the design (coordinates, measures, the baseline's value) and
//! resolves the baseline's value to the design's label. Throws InputError naming the flag.
void CheckReportOptions(const ReportDesign& design, ReportOptions& options);

//! The report text (Markdown, or CSV with options.csv; per case with options.per_case).
std::string Report(const ReportDesign& design,
                   const std::vector<ResultRow>& rows,
                   const ReportOptions& options);

//! One CSV row per case, ordered by case_index: case_id, case_index, the coordinates,
//! seed_index, seed, rng, status, the measures, error (commas in it become ';'), and the
//! provenance of the row: pmbc_version and revision (the code revision that computed it,
//! empty when not recorded).
std::string PerCaseCsv(const ReportDesign& design,
                       const std::vector<ResultRow>& rows,
                       const std::vector<std::string>& measures);

}  // namespace pmbc::batch
