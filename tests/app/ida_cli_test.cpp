// `pmbc run --engine ida` and `pmbc replay --engine ida` through the binary: the counters and
// the timing in the summary, the round trip, the IDA flags and their errors, and the failure
// path (exit 1, the completed rows written atomically, a summary with status "failed").
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using test::Contains;
using test::ReadText;
using test::RunPmbc;
using test::ScratchDir;
using test::SplitLines;

nlohmann::json ReadJson(const std::filesystem::path& p) {
  return nlohmann::json::parse(ReadText(p));
}

// The column `name` of a CSV, as numbers.
std::vector<double> Column(const std::string& csv, const std::string& name) {
  const std::vector<std::string> lines = SplitLines(csv);
  std::vector<double> v;
  if (lines.empty()) return v;
  std::size_t col = 0;
  {
    std::stringstream h(lines[0]);
    std::string cell;
    for (std::size_t i = 0; std::getline(h, cell, ','); ++i) {
      if (cell == name) col = i;
    }
  }
  for (std::size_t r = 1; r < lines.size(); ++r) {
    std::stringstream row(lines[r]);
    std::string cell;
    for (std::size_t i = 0; std::getline(row, cell, ','); ++i) {
      if (i == col) v.push_back(std::stod(cell));
    }
  }
  return v;
}

TEST(IdaCli, RunWritesTheIdaCountersAndTheTimingOnlyWhenAsked) {
  ScratchDir dir;
  const auto r = RunPmbc(dir, "run --engine ida --duration 60 --summary s.json --out run.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadJson(dir / "s.json");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["engine"], "ida");
  const nlohmann::json& c = s["engine_counters"];
  EXPECT_EQ(c["steps"], 299);
  EXPECT_EQ(c["ida_restarts"], 299);
  EXPECT_GT(c["ida_steps"].get<long long>(), 299);
  for (const char* k : {"ida_residual_evals",
                        "ida_jacobian_evals",
                        "ida_nonlinear_iterations",
                        "ida_nonlinear_conv_failures",
                        "ida_error_test_failures"}) {
    EXPECT_TRUE(c.contains(k)) << k;
  }
  EXPECT_FALSE(s.contains("plant_time_s"));
  EXPECT_FALSE(s.contains("wall_time_s"));
  EXPECT_EQ(s["settings"]["ida"]["rtol"], 1e-5);
  EXPECT_EQ(s["settings"]["ida"]["ph_error_test"], true);

  const auto t = RunPmbc(dir,
                         "run --engine ida --duration 60 --summary t.json --timing "
                         "--rtol 1e-6 --ida-ph-error-test off --ida-max-order 3");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const nlohmann::json j = ReadJson(dir / "t.json");
  EXPECT_GT(j["plant_time_s"].get<double>(), 0.0);
  EXPECT_GE(j["wall_time_s"].get<double>(), j["plant_time_s"].get<double>());
  EXPECT_EQ(j["settings"]["ida"]["rtol"], 1e-6);
  EXPECT_EQ(j["settings"]["ida"]["ph_error_test"], false);
  EXPECT_EQ(j["settings"]["ida"]["max_order"], 3);
  // The other engines' summaries have no IDA counters.
  const auto e = RunPmbc(dir, "run --engine exact --duration 10 --summary e.json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_FALSE(ReadJson(dir / "e.json")["engine_counters"].contains("ida_steps"));
}

TEST(IdaCli, AnIdaRunReplayedThroughTheIdaEngineGivesBackItsPhBitForBit) {
  // The same inputs, the same initial state, the same options: IDA is deterministic.
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --engine ida --duration 100 --out run.csv --record-inputs in.csv")
                .exit_code,
            0);
  const auto r = RunPmbc(dir, "replay in.csv --engine ida --out st.csv --summary rs.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "IDA steps"));
  const std::string run = ReadText(dir / "run.csv"), st = ReadText(dir / "st.csv");
  for (const char* col : {"ph_in", "ph_mid", "ph_out"}) {
    const std::vector<double> a = Column(run, col), b = Column(st, col);
    ASSERT_EQ(a.size(), 499u);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << col << " row " << i;
  }
  const nlohmann::json s = ReadJson(dir / "rs.json");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["passes"], 499);
  EXPECT_EQ(s["ida"]["restart"], "scalar");
  EXPECT_GT(s["engine_counters"]["ida_steps"].get<long long>(), 499);
}

TEST(IdaCli, AForcedFailureExitsOneWritingTheCompletedRowsAndAFailedSummary) {
  // 80 IDA steps per sample are enough before the 400 s upset and not at it (docs/cli.md):
  // the run stops there with IDA_TOO_MUCH_WORK.
  ScratchDir dir;
  const auto r = RunPmbc(dir,
                         "run --engine ida --duration 420 --ida-max-steps 80 --out run.csv "
                         "--summary s.json --record-inputs in.csv");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "pmbc: failed: engine ida: IDASolve failed"));
  EXPECT_TRUE(Contains(r.err, "IDA_TOO_MUCH_WORK"));
  const nlohmann::json s = ReadJson(dir / "s.json");
  EXPECT_EQ(s["status"], "failed");
  const nlohmann::json& f = s["failure"];
  EXPECT_EQ(f["flag_name"], "IDA_TOO_MUCH_WORK");
  EXPECT_EQ(f["flag"], -1);
  EXPECT_EQ(f["call"], "IDASolve");
  const long long sample = f["sample"].get<long long>();
  EXPECT_GE(sample, 1);     // some passes completed ...
  EXPECT_LT(sample, 2099);  // ... and not all of them
  const double t = f["time_s"].get<double>();
  EXPECT_GE(t, 0.2 * static_cast<double>(sample) - 1e-9);
  EXPECT_LT(t, 0.2 * static_cast<double>(sample + 1));
  for (const char* p : {"influent", "midpoint", "effluent"})
    EXPECT_TRUE(f["state"]["ph"][p].is_number()) << p;
  EXPECT_TRUE(f["state"]["effluent"]["base"].is_number());
  EXPECT_EQ(s["passes"], sample);
  // Rows up to the last completed sample, in the run CSV and the inputs CSV.
  EXPECT_EQ(SplitLines(ReadText(dir / "run.csv")).size(), static_cast<std::size_t>(sample) + 1);
  EXPECT_EQ(SplitLines(ReadText(dir / "in.csv")).size(), static_cast<std::size_t>(sample) + 1);
  // Nothing but the outputs (the temporaries were renamed).
  EXPECT_EQ(dir.WorkEntries(), (std::vector<std::string>{"in.csv", "run.csv", "s.json"}));

  // The same failure in a replay of the completed inputs plus one more run's worth.
  ASSERT_EQ(RunPmbc(dir, "run --engine exact --duration 420 --record-inputs full.csv").exit_code,
            0);
  const auto p = RunPmbc(dir,
                         "replay full.csv --engine ida --ida-max-steps 80 --out st.csv "
                         "--summary rs.json");
  EXPECT_EQ(p.exit_code, 1) << p.err;
  const nlohmann::json rs = ReadJson(dir / "rs.json");
  EXPECT_EQ(rs["status"], "failed");
  const long long rsample = rs["failure"]["sample"].get<long long>();
  EXPECT_EQ(rs["passes"], rsample);
  EXPECT_EQ(SplitLines(ReadText(dir / "st.csv")).size(), static_cast<std::size_t>(rsample) + 1);
}

TEST(IdaCli, BadIdaFlagsAreUsageErrors) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --engine exact --duration 2 --record-inputs in.csv").exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run --engine ida --ida-ph-error-test maybe", "neither on nor off"},
      {"run --engine ida --rtol 0", "--rtol: key 'ida.rtol'"},
      {"run --engine ida --ida-max-order 6", "--ida-max-order"},
      {"run --engine ida --ida-formulation x", "--ida-formulation"},
      {"run --engine exact --rtol 1e-6", "apply to the ida engine only"},
      {"run --engine ida --ida-atol-ph -1", "--ida-atol-ph"},
      {"replay in.csv --engine thesis --rtol 1e-6 --out st.csv", "apply to the ida engine only"},
      {"replay in.csv --engine ida --ida-restart foo --out st.csv", "--ida-restart"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = RunPmbc(dir, args + " --summary bad.json");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_TRUE(Contains(r.err, message)) << args;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.json")) << args;
    EXPECT_FALSE(std::filesystem::exists(dir / "st.csv")) << args;
  }
}

}  // namespace
}  // namespace pmbc::app
