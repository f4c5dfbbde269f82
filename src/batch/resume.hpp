// Starting or resuming a study in a results db: the one check that a db holds this study
// (its cases and settings, this pmbc version, and results of this code revision) before any
// case runs, and the list of the cases still to run. Used by `pmbc batch`, `pmbc-mpi`,
// `pmbc reproduce` and the Python module. [docs/batch.md]
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "batch/results_db.hpp"
#include "batch/study.hpp"

namespace pmbc::batch {

//! The study record a db of `st` holds: name, hash, version, design, file and text.
[[nodiscard]] StudyRecord MakeStudyRecord(const Study& st, const std::string& study_file);

//! How to resume, and what the refusals tell the user to do.
struct ResumeOptions {
  bool retry_failed = false;           //!< drop the failed cases, to run them again
  bool allow_mixed_revisions = false;  //!< add results to a db that holds another revision's
  //! Ends every refusal, e.g. "give a new --db to start afresh".
  std::string remedy = "give a new --db to start afresh";
  //! How the user allows mixed revisions, named in that refusal.
  std::string allow_mixed = "--allow-mixed-revisions";
};

//! What a db holds for a study, and what is left to run.
struct ResumePlan {
  StudyRecord record;                  //!< the study as the db holds it
  int retried = 0;                     //!< failed cases dropped (retry_failed)
  std::vector<const StudyCase*> todo;  //!< the cases of the study not in the db, in order
  //! The revisions of the results already stored, with their counts ("" = not recorded).
  std::map<std::string, std::int64_t> revisions;
};

//! The revisions of `counts` as text: "0e28a2a (30 cases), not recorded (2 cases)".
[[nodiscard]] std::string RevisionsText(const std::map<std::string, std::int64_t>& counts);

//! Checks that `db` (named `db_name` in messages) holds `st` made by this pmbc version and
//! only results of this code revision (io::Revision(); with allow_mixed_revisions, any), or
//! writes the study into a new db; with retry_failed drops the failed cases; lists the cases
//! still to run. Throws io::InputError ending with options.remedy when the db holds another
//! study, another version's results, or (unless allowed) another revision's, before it
//! changes the db.
[[nodiscard]] ResumePlan ResumeStudy(ResultsDb& db,
                                     const Study& st,
                                     const std::string& db_name,
                                     const std::string& study_file,
                                     const ResumeOptions& options);

}  // namespace pmbc::batch
