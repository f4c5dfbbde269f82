// Starting or resuming a study in a results db: the one check that a db holds this study
// (its cases and settings, and this pmbc version) before any case runs, and the list of the
// cases still to run. Used by `pmbc batch`, `pmbc-mpi` and `pmbc reproduce`. [docs/batch.md]
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "batch/results_db.hpp"
#include "batch/study.hpp"

namespace pmbc::batch {

//! The study record a db of `st` holds: name, hash, version, design, file and text.
[[nodiscard]] StudyRecord MakeStudyRecord(const Study& st, const std::string& study_file);

//! What a db holds for a study, and what is left to run.
struct ResumePlan {
  StudyRecord record;                  //!< the study as the db holds it
  int retried = 0;                     //!< failed cases dropped (retry_failed)
  std::vector<const StudyCase*> todo;  //!< the cases of the study not in the db, in order
};

//! Checks that `db` (named `db_name` in messages) holds `st` made by this pmbc version, or
//! writes the study into a new db; with `retry_failed` drops the failed cases; lists the
//! cases still to run. Throws io::InputError ending with `remedy` (e.g. "give a new --db to
//! start afresh") when the db holds another study or another version's results.
[[nodiscard]] ResumePlan ResumeStudy(ResultsDb& db,
                                     const Study& st,
                                     const std::string& db_name,
                                     const std::string& study_file,
                                     bool retry_failed,
                                     std::string_view remedy);

}  // namespace pmbc::batch
