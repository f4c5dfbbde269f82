// The summaries' provenance: every summary JSON (a run's, a replay's) begins with the keys of
// io::kProvenanceKeys, holding this build's version, revision, build type and compiler.
#include "scenario/run_summary.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "model/plant_engine.hpp"
#include "model/replay.hpp"

namespace pmbc::scenario {
namespace {

void ExpectProvenanceFirst(const nlohmann::ordered_json& j) {
  std::vector<std::string> first;
  for (auto it = j.begin(); it != j.end() && first.size() < io::kProvenanceKeys.size(); ++it)
    first.push_back(it.key());
  const std::vector<std::string> keys(io::kProvenanceKeys.begin(), io::kProvenanceKeys.end());
  EXPECT_EQ(first, keys);
  for (std::string_view key : io::kProvenanceKeys) {
    EXPECT_EQ(j.at(std::string(key)).get<std::string>(), io::ProvenanceValue(key)) << key;
  }
  EXPECT_EQ(j.at("revision").get<std::string>(), io::Revision());
}

TEST(RunSummary, BeginsWithTheProvenanceKeys) {
  const Scenario sc = BuiltinScenario("step");
  ExpectProvenanceFirst(SummaryJson("step", sc, control::ClosedLoopSummary{}));
}

TEST(ReplaySummary, BeginsWithTheProvenanceKeys) {
  ExpectProvenanceFirst(ReplaySummaryJson("inputs.csv",
                                          model::EngineKind::kExact,
                                          model::EngineOptions{},
                                          1,
                                          0,
                                          model::EngineStats{},
                                          false));
}

}  // namespace
}  // namespace pmbc::scenario
