// The run summary (`pmbc run --summary`, and every batch case): the measures, counters and
// settings of one closed loop as JSON. Batch studies read their measures from it
// (measures.hpp), so a batch row and a run's summary cannot disagree. [docs/cli.md]
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "control/closed_loop.hpp"
#include "model/plant_engine.hpp"
#include "model/replay.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::scenario {

//! Sets the provenance members of `j` (io::kProvenanceKeys: pmbc_version, revision,
//! build_type, compiler), in that order: every summary JSON begins with them.
void AddProvenance(nlohmann::ordered_json& j);

//! The engine's counters for the summary (the IDA ones for the ida engine only).
nlohmann::ordered_json EngineCountersJson(const model::EngineStats& e, model::EngineKind kind);

//! The summary's "failure": where and why the engine failed, and its state there.
nlohmann::ordered_json FailureJson(const model::EngineFailureInfo& f, bool blender);

//! The JSON summary of a run of `sc` given as `scenario_source` (a built-in name or a file):
//! measures, counters and every setting (no wall-clock time). With a failure: status
//! "failed", the failure, and the measures of the passes completed.
nlohmann::ordered_json SummaryJson(const std::string& scenario_source,
                                   const Scenario& sc,
                                   const control::ClosedLoopSummary& s,
                                   const model::EngineFailureInfo* failure = nullptr);

//! The JSON summary of an open-loop replay (`pmbc replay --summary`, and pmbc.replay in
//! Python) of the inputs named `inputs` on `kind` with `options` (`substeps` for the thesis
//! engine): status, failure, passes, the engine's settings and counters.
nlohmann::ordered_json ReplaySummaryJson(const std::string& inputs,
                                         model::EngineKind kind,
                                         const model::EngineOptions& options,
                                         int substeps,
                                         std::size_t passes,
                                         const model::EngineStats& stats,
                                         bool blender,
                                         const model::EngineFailureInfo* failure = nullptr);

}  // namespace pmbc::scenario
