// Run failures other than IDA's, through the binary: the thesis Newton's cap, a set point that is
// not finite, the robust speciation's refusal, the thesis Euler's zero flow in a replay. Each ends
// with exit 1, the rows of the completed passes written atomically, and a summary with status
// "failed", the simulated time and the state. Also the [thesis] flags and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::ReadText;
using test::RunPmbc;
using test::ScratchDir;
using test::SplitLines;

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(ReadText(p)); }

void CopyErrorData(const ScratchDir& dir) {
  fs::create_directories(dir / "tests" / "data");
  fs::copy(fs::path(PMBC_SOURCE_DIR) / "tests" / "data" / "errors",
           dir / "tests" / "data" / "errors");
}

// The failed summary's common checks; returns its failure object.
nlohmann::json ExpectFailedSummary(const nlohmann::json& s,
                                   long long sample,
                                   const char* flag_name) {
  EXPECT_EQ(s["status"], "failed");
  const nlohmann::json& f = s["failure"];
  EXPECT_EQ(f["flag_name"], flag_name);
  EXPECT_EQ(f["sample"], sample);
  EXPECT_EQ(s["passes"], sample);
  EXPECT_NEAR(f["time_s"].get<double>(), 0.2 * static_cast<double>(sample + 1), 1e-9);
  EXPECT_TRUE(f["state"]["effluent"]["base"].is_number());
  EXPECT_TRUE(f["state"]["midpoint"]["temperature_k"].is_number());
  EXPECT_FALSE(f["message"].get<std::string>().empty());
  return f;
}

TEST(RunFailureCli, TheThesisNewtonsCapExitsOneWritingTheCompletedRowsAndAFailedSummary) {
  ScratchDir dir;
  const auto r = RunPmbc(dir,
                         "run --newton-max-passes 21 --out run.csv --summary s.json "
                         "--record-inputs in.csv");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "pmbc: failed: engine thesis: ThesisSpeciation failed at t = 286"));
  EXPECT_TRUE(Contains(r.err, "reached its cap of 21 passes"));
  EXPECT_TRUE(Contains(r.err, "wrote the 1429 passes before it"));
  const nlohmann::json s = ReadJson(dir / "s.json");
  const nlohmann::json f = ExpectFailedSummary(s, 1429, "NEWTON_MAX_PASSES");
  EXPECT_EQ(f["call"], "ThesisSpeciation");
  EXPECT_EQ(f["engine"], "thesis");
  EXPECT_TRUE(f["state"]["ph"]["midpoint"].is_number());  // solved before the effluent failed
  EXPECT_TRUE(f["state"]["ph"]["effluent"].is_null());
  EXPECT_EQ(s["engine_counters"]["newton_not_converged"], 1);
  EXPECT_EQ(s["settings"]["thesis"]["newton_max_passes"], 21);
  EXPECT_EQ(SplitLines(ReadText(dir / "run.csv")).size(), 1430u);
  EXPECT_EQ(SplitLines(ReadText(dir / "in.csv")).size(), 1430u);
  // The completed rows are the default run's, byte for byte.
  ASSERT_EQ(RunPmbc(dir, "run --duration 286 --out full.csv").exit_code, 0);
  EXPECT_EQ(ReadText(dir / "run.csv"), ReadText(dir / "full.csv"));
  EXPECT_EQ(dir.WorkEntries(),
            (std::vector<std::string>{"full.csv", "in.csv", "run.csv", "s.json"}));
}

TEST(RunFailureCli, ASetPointThatIsNotFiniteExitsOneWithTheControllersState) {
  ScratchDir dir;
  CopyErrorData(dir);
  const auto r = RunPmbc(dir,
                         "run --scenario tests/data/errors/setpoint-nan.toml --out run.csv "
                         "--summary s.json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "pmbc: failed: engine thesis: Sprvsr failed at t = 6.4"));
  const nlohmann::json f = ExpectFailedSummary(ReadJson(dir / "s.json"), 31, "NON_FINITE_SETPOINT");
  EXPECT_TRUE(Contains(f["message"].get<std::string>(), "model Af nan mol/L, dGf nan cal/mol"));
  EXPECT_TRUE(f["state"]["ph"]["effluent"].is_number());
  EXPECT_EQ(SplitLines(ReadText(dir / "run.csv")).size(), 32u);
}

TEST(RunFailureCli, TheRobustSpeciationsRefusalExitsOne) {
  ScratchDir dir;
  CopyErrorData(dir);
  const auto r = RunPmbc(dir,
                         "run --scenario tests/data/errors/tiny-mixers.toml "
                         "--thesis-equilibrium robust --summary s.json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "SPECIATION_REFUSED: at the midpoint"));
  EXPECT_TRUE(Contains(r.err, "the explicit Euler step overshoots below zero"));
  const nlohmann::json s = ReadJson(dir / "s.json");
  const nlohmann::json f = ExpectFailedSummary(s, 1, "SPECIATION_REFUSED");
  EXPECT_LT(f["state"]["midpoint"]["salt"].get<double>(), 0.0);
  EXPECT_EQ(s["settings"]["thesis"]["equilibrium"], "robust");
}

TEST(RunFailureCli, AReplayWithAZeroFlowFailsOnTheThesisEngineOnly) {
  ScratchDir dir;
  CopyErrorData(dir);
  const std::string in = "tests/data/errors/inputs-zero-flow.csv";
  const auto r = RunPmbc(dir, "replay " + in + " --out st.csv --summary s.json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "ThesisEulerStep failed at t = 0.4"));
  EXPECT_TRUE(Contains(r.err, "ZERO_FLOW"));
  const nlohmann::json s = ReadJson(dir / "s.json");
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["failure"]["flag_name"], "ZERO_FLOW");
  EXPECT_EQ(s["passes"], 1);
  EXPECT_EQ(s["thesis"]["equilibrium"], "newton");
  EXPECT_EQ(SplitLines(ReadText(dir / "st.csv")).size(), 2u);
  for (const char* engine : {"exact", "ida"}) {
    EXPECT_EQ(RunPmbc(dir, "replay " + in + " --engine " + engine + " --out st.csv").exit_code, 0)
        << engine;
  }
}

TEST(RunFailureCli, TheThesisEngineRunsWithTheRobustEquilibriumFromAFlag) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --duration 600 --summary newton.json").exit_code, 0);
  const auto r =
      RunPmbc(dir, "run --duration 600 --thesis-equilibrium robust --summary robust.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json a = ReadJson(dir / "newton.json");
  const nlohmann::json b = ReadJson(dir / "robust.json");
  EXPECT_EQ(b["status"], "ok");
  EXPECT_EQ(b["settings"]["thesis"]["equilibrium"], "robust");
  EXPECT_EQ(b["engine_counters"]["newton_iterations"], 0);
  EXPECT_GT(b["engine_counters"]["speciation_iterations"].get<long long>(), 0);
  // The same equations after the same Euler steps: the IAE within the Newton's stopping rule.
  EXPECT_NEAR(a["iae"].get<double>(), b["iae"].get<double>(), 1e-3);
}

TEST(RunFailureCli, BadThesisFlagsAreUsageErrors) {
  ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run --thesis-equilibrium fast",
       "--thesis-equilibrium: key 'thesis.equilibrium': 'fast' is not one of: newton, robust"},
      {"run --newton-max-passes 0",
       "--newton-max-passes: key 'thesis.newton_max_passes': 0 is outside 1 to 1e+09"},
      {"run --engine exact --thesis-equilibrium robust",
       "apply to the thesis engine only, not to 'exact'"},
      {"run --engine ida --newton-max-passes 50", "apply to the thesis engine only, not to 'ida'"},
      {"run --thesis-equilibrium robust --newton-max-passes 50",
       "newton equilibrium only, not to robust"},
      {"replay nowhere.csv --engine exact --thesis-equilibrium robust --out st.csv",
       "apply to the thesis engine only"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = RunPmbc(dir, args + " --summary bad.json");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_TRUE(Contains(r.err, message)) << args << ": " << r.err;
  }
  EXPECT_TRUE(dir.WorkEntries().empty());
}

}  // namespace
}  // namespace pmbc::app
