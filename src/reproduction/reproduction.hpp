// `pmbc reproduce`: the thesis's tables side by side with pmbc's, with their uncertainty
// (docs/reproduction.md). It runs the shipped studies twice: as shipped (the thesis's seeds,
// QuickBASIC's stream, the thesis engine) and re-seeded with PCG64 seeds over a list of
// engines; then it sets every number of the thesis (thesis_values.hpp) beside pmbc's mean
// and 95 % interval, and every trend the thesis draws beside pmbc's paired difference.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "batch/runner.hpp"

namespace pmbc::reproduction {

//! What `pmbc reproduce` runs.
struct ReproduceOptions {
  std::string studies_dir = "studies";     //!< where the shipped studies are
  std::vector<std::int64_t> thesis_seeds;  //!< QuickBASIC seeds; empty: the studies' own
  int seeds = 50;                          //!< PCG64 seeds per study [-]
  std::uint64_t master = 1;                //!< batch::SplitMix64 master of the PCG64 seeds
  std::vector<std::string> engines = {"thesis", "exact"};  //!< engines of the PCG64 part
  int jobs = 1;                                            //!< threads [-]
  std::string db_dir;                  //!< keep (and resume) the results dbs here; "" = memory
  bool allow_mixed_revisions = false;  //!< resume dbs holding another code revision's results
  //! Called before each study's cases run, with how many will run; returns the callback told
  //! of each stored result (the command line's progress bar). Empty: no progress.
  std::function<batch::ProgressCallback(int total)> progress;
  std::string command;  //!< the command line, echoed in the page
};

//! The studies the page is made of (file names in studies_dir without .toml), in page order.
const std::vector<std::string>& ReproductionStudies();

//! A study's text with [study] seeds = {count, master}, rng = "pcg64", an [[axis]] of the
//! engines (key "engine") and the name suffixed "-pcg64"; everything else as it was.
//! Throws InputError when the text is not TOML or has no [study] table.
std::string Pcg64StudyText(const std::string& text,
                           const std::string& source,
                           int seeds,
                           std::uint64_t master,
                           const std::vector<std::string>& engines);

//! A study's text with [study] seeds replaced by `seeds` (the stream stays the study's).
std::string SeedsStudyText(const std::string& text,
                           const std::string& source,
                           const std::vector<std::int64_t>& seeds);

//! What a reproduction made.
struct Reproduction {
  std::string page;     //!< the Markdown page
  int cases = 0;        //!< cases in the studies [-]
  int ran = 0;          //!< cases run now (the others were in db_dir) [-]
  int failed = 0;       //!< failed cases [-]
  double wall_s = 0.0;  //!< wall time of the whole reproduction [s]
};

//! Runs the studies and writes the page; progress lines go to `log`. Throws InputError
//! for a missing study, a bad option or a db of other results in db_dir.
Reproduction Reproduce(const ReproduceOptions& options, std::ostream& log);

}  // namespace pmbc::reproduction
