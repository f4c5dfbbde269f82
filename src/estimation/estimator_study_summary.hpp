// The Markdown summaries of `pmbc estimator-study`: the Monte Carlo statistics, the
// identifiability map and the replay's refits, as tables. No file IO. [docs/estimation.md
// section 10]
#pragma once

#include <string>
#include <vector>

#include "estimation/estimator_monte_carlo.hpp"
#include "estimation/estimator_replay.hpp"
#include "estimation/identifiability.hpp"

namespace pmbc::estimation {

//! The Monte Carlo study's summary: the setting, then per quantity a table of bias, sd,
//! RMSE and coverage of every config, then the outcomes and the joint coverage.
std::string MonteCarloMarkdown(const MonteCarloOptions& o, const MonteCarloResult& r);

//! The identifiability map's summary: per weight set, tables of dGf's profile half-width,
//! the base set point's error and log10 cond(J'J) over the midpoint and effluent positions.
std::string IdentifiabilityMarkdown(const IdentifiabilityOptions& o,
                                    const std::vector<IdentifiabilityCell>& cells);

//! The replay's summary of the run `run_path`: one row per config (`matches[c]`: the
//! controller refits that reproduce the run's model exactly); `out_of_step_ph` as in
//! SummarizeReplay.
std::string ReplayMarkdown(const std::string& run_path,
                           const std::vector<ReplayInstant>& instants,
                           const std::vector<ReplaySummary>& summaries,
                           const std::vector<int>& matches,
                           double out_of_step_ph);

}  // namespace pmbc::estimation
