// The parts of `pmbc batch` that do not depend on how the cases are spread: the flags, the
// preparation (the study, the golden file, the results db and the cases still to run) and
// the closing report. The threaded runner (cmd_batch.cpp) and the MPI runner (batch_mpi.cpp,
// `pmbc-mpi`) both use them; both run and store the cases with batch_runner.hpp, so the two
// store the same rows. [docs/batch.md]
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batch/golden.hpp"
#include "batch/results_db.hpp"
#include "batch/study.hpp"
#include "cli.hpp"
#include "io/csv.hpp"
#include "progress.hpp"

namespace pmbc::app {

//! The flags of `pmbc batch` (docs/batch.md).
struct BatchConfig {
  InputFile study_input;  //!< the argument or --in
  std::string db;
  int jobs = 1;  //!< threads (the threaded runner only)
  std::string progress = "auto";
  bool retry_failed = false;
  bool allow_mixed_revisions = false;  //!< resume a db holding another revision's results
  bool list = false;
  std::string compare;
  std::string tolerance = "default=rel:1e-9";
  bool tolerance_given = false;
};

//! Registers the study argument and the flags on `sub`, --jobs only with `threads` (the MPI
//! runner's workers are its ranks). Call `FinishBatchFlags` from the subcommand's callback.
void AddBatchFlags(CLI::App& sub, BatchConfig& cfg, bool threads);
//! Records which flags were given (--tolerance needs --compare).
void FinishBatchFlags(CLI::App& sub, BatchConfig& cfg);

//! A batch whose flags, study, golden file and db are checked: what to run and where.
struct BatchPlan {
  BatchConfig cfg;
  ProgressMode progress_mode = ProgressMode::kAuto;
  batch::Tolerances tolerances;
  batch::Study study;
  std::optional<io::CsvTable> golden;
  std::unique_ptr<batch::ResultsDb> db;  //!< null until OpenBatchDb
  std::string db_name;                   //!< for messages: the path, or "memory (no --db)"
  batch::StudyRecord record;
  int retried = 0;                            //!< failed cases dropped by --retry-failed
  std::vector<const batch::StudyCase*> todo;  //!< the cases of `study` not in the db, in order
};

//! Checks the flags (all but --jobs), reads the study and the golden file. Throws
//! InputError (exit code 2).
[[nodiscard]] BatchPlan ReadBatch(const BatchConfig& cfg);

//! --list: the study's cases as CSV (case_id, case_index, coordinates, seed_index, seed,
//! rng), one line each.
[[nodiscard]] std::string CaseListCsv(const batch::Study& st);

//! Opens (or creates) the db, checks that it holds this study and this pmbc version, drops
//! the failed cases with --retry-failed, and lists the cases still to run. Throws
//! InputError (exit code 2).
void OpenBatchDb(BatchPlan& plan);

//! The line before the run: "pmbc batch: study NAME: N cases (...); K already in DB, M to
//! run with RUNNERS" (RUNNERS e.g. "2 jobs").
[[nodiscard]] std::string BatchStartLine(const BatchPlan& plan, const std::string& runners);

//! After the run (which took `wall_s`): the closing line, the failed cases (on standard
//! error) and the golden comparison. Returns the exit code: 0 ok, 1 some cases failed, 3 a
//! number moved.
[[nodiscard]] int ReportBatch(BatchPlan& plan, double wall_s);

}  // namespace pmbc::app
