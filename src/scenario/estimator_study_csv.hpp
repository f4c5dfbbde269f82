// The CSVs of `pmbc estimator-study`: the replay's instants read from a `pmbc run --out` CSV,
// and the tables of results of the three modes (Monte Carlo statistics and per-replicate
// fits, the identifiability map, the replay's refits). [docs/cli.md, docs/estimation.md]
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "estimation/estimator_monte_carlo.hpp"
#include "estimation/estimator_replay.hpp"
#include "estimation/identifiability.hpp"
#include "scenario/run_csv.hpp"

namespace pmbc::scenario {

//! The instants of a run where the estimator ran (adapted = 1), with time in [from, to]
//! when given [s]: the controller's readings as it fitted them, the true pH, and the
//! steady-state base of the true flows with titrant `base_concentration` [mol/L].
std::vector<estimation::ReplayInstant> ReplayInstants(const std::vector<RunCsvRow>& rows,
                                                      std::optional<double> from_s,
                                                      std::optional<double> to_s,
                                                      double base_concentration);

//! The header of the per-replicate fits CSV (--fits-out), with its line break.
std::string ReplicateFitsCsvHeader();

//! One replicate's fit (config `c`) as a line of that CSV, with its line break.
std::string ReplicateFitCsvLine(const estimation::ReplicateFit& r,
                                const estimation::StudyConfig& c);

//! The Monte Carlo statistics: one row per config and quantity, and the joint coverage.
void WriteMonteCarloCsv(std::ostream& os, const estimation::MonteCarloResult& r);

//! The identifiability map: one row per weight set and position.
void WriteIdentifiabilityCsv(std::ostream& os,
                             const std::vector<estimation::IdentifiabilityCell>& cells);

//! The replay's refits: one row per instant and config (fits[i][c]).
void WriteReplayCsv(std::ostream& os,
                    const std::vector<estimation::StudyConfig>& configs,
                    const std::vector<estimation::ReplayInstant>& instants,
                    const std::vector<std::vector<estimation::ReplayFit>>& fits);

}  // namespace pmbc::scenario
