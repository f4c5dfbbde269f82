// Running the cases of a study: each case builds its own scenario and random stream, so its
// result does not depend on the thread that runs it or when; results are stored in the db
// as they arrive, one transaction each. Shared by `pmbc batch` and `pmbc reproduce`.
#pragma once

#include <vector>

#include "progress.hpp"
#include "results_db.hpp"
#include "study.hpp"

namespace pmbc::app {

//! Runs `todo` (cases of `st`) on `jobs` threads; the calling thread stores each result in
//! `db` as it arrives and updates `progress`. Returns how many of them failed.
int RunStudyCases(const Study& st, const std::vector<const StudyCase*>& todo, int jobs, ResultsDb& db,
                  Progress& progress);

}  // namespace pmbc::app
