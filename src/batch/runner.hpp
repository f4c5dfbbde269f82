// Running the cases of a study: each case builds its own scenario and random stream, so its
// result does not depend on the thread or process that runs it or when; results are stored
// in the db as they arrive, one transaction each. Shared by `pmbc batch`, `pmbc reproduce`
// and the MPI runner `pmbc-mpi` (batch_mpi.cpp), which sends a case's outcome between
// processes in the wire format below, so every runner stores the same rows.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "batch/results_db.hpp"
#include "batch/study.hpp"

namespace pmbc::batch {

//! One case's result: its results row (deterministic) and its timings row.
struct CaseOutcome {
  ResultRow row;
  TimingRow timing;
};

//! Runs case `c` of `st` on its own: its own scenario and random stream, so the row does
//! not depend on which thread or process runs it, or when. `worker` and `jobs` go into the
//! timings row only.
[[nodiscard]] CaseOutcome RunCase(const Study& st, const StudyCase& c, int worker, int jobs);

//! The outcome as bytes (to send between processes): every field exactly, doubles by their
//! bits, integers little-endian whatever the host.
[[nodiscard]] std::string EncodeOutcome(const CaseOutcome& o);
//! The outcome EncodeOutcome gave. Throws std::runtime_error when `bytes` is not one.
[[nodiscard]] CaseOutcome DecodeOutcome(std::string_view bytes);

//! Told after each stored result: how many results were stored so far and how many of them
//! failed. The command line draws its progress bar with it; an empty one is never called.
using ProgressCallback = std::function<void(int stored, int failed)>;

//! Stores outcomes as they arrive, one transaction each, and calls `progress`. Use it from
//! one thread.
class OutcomeStore {
 public:
  OutcomeStore(ResultsDb& db, ProgressCallback progress)
      : db_(db), progress_(std::move(progress)) {}
  void Store(const CaseOutcome& o);
  [[nodiscard]] int stored() const { return stored_; }
  [[nodiscard]] int failed() const { return failed_; }

 private:
  ResultsDb& db_;
  ProgressCallback progress_;
  int stored_ = 0;
  int failed_ = 0;
};

//! Runs `todo` (cases of `st`) on `jobs` threads; the calling thread stores each result in
//! `db` as it arrives and calls `progress`. Returns how many of them failed.
int RunStudyCases(const Study& st,
                  const std::vector<const StudyCase*>& todo,
                  int jobs,
                  ResultsDb& db,
                  const ProgressCallback& progress = {});

}  // namespace pmbc::batch
