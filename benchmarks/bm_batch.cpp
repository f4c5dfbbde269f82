// The costs that bound how many workers one storing rank can keep busy (pmbc-mpi; the
// threaded batch's storing thread the same): one case of the Table 6.5 study (ramp, 1800 s,
// thesis engine), its row's encoding and decoding (what an MPI worker sends), and storing one
// result in a results db file (one transaction, as the batch does). Rank 0 keeps up with about
// BM_RunCase / BM_StoreOneResult workers (docs/batch.md, "The MPI runner"). Where a case's
// time goes (scripts/bench-throughput.sh reports it): BM_CaseScenario (its scenario built from
// the study and its settings JSON), BM_CaseClosedLoop (the closed loop; its counter
// engine_share is the plant engine's part) and BM_CaseSummaryJson (the summary JSON and the
// measures read from it), the three pieces of BM_RunCase.
//   cmake --build build -j2 && build/benchmarks/bm_batch
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batch/results_db.hpp"
#include "batch/runner.hpp"
#include "batch/study.hpp"
#include "control/closed_loop.hpp"
#include "model/random.hpp"
#include "scenario/measures.hpp"
#include "scenario/run_summary.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace pmbc::batch;

const Study& Table65() {
  static const Study st = LoadStudyFile(PMBC_SOURCE_DIR "/studies/table-6-5.toml");
  return st;
}

void BM_RunCase(benchmark::State& state) {
  const Study& st = Table65();
  for (auto _ : state) {
    const CaseOutcome o = RunCase(st, st.cases[0], 0, 1);
    benchmark::DoNotOptimize(o.row.measures.data());
  }
}
BENCHMARK(BM_RunCase)->Unit(benchmark::kMillisecond);

// BM_RunCase's pieces, on the same case, as RunCase does them (batch/runner.cpp).
void BM_CaseScenario(benchmark::State& state) {
  const Study& st = Table65();
  for (auto _ : state) {
    const pmbc::scenario::Scenario sc = st.CaseScenario(st.cases[0]);
    const std::string settings = pmbc::scenario::ScenarioSettings(sc).dump();
    benchmark::DoNotOptimize(settings.data());
  }
}
BENCHMARK(BM_CaseScenario)->Unit(benchmark::kMicrosecond);

void BM_CaseClosedLoop(benchmark::State& state) {
  const Study& st = Table65();
  const pmbc::scenario::Scenario sc = st.CaseScenario(st.cases[0]);
  double plant_s = 0.0;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<pmbc::model::RandomStream> rng = pmbc::model::MakeRandomStream(sc.rng, sc.seed);
    const pmbc::control::ClosedLoopSummary s = pmbc::control::RunClosedLoop(sc.options, *rng);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    plant_s += s.plant_time_s;
    const double& sink = s.iae;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["engine_share"] = wall_s > 0.0 ? plant_s / wall_s : 0.0;
}
BENCHMARK(BM_CaseClosedLoop)->Unit(benchmark::kMillisecond);

void BM_CaseSummaryJson(benchmark::State& state) {
  const Study& st = Table65();
  const StudyCase& c = st.cases[0];
  const pmbc::scenario::Scenario sc = st.CaseScenario(c);
  std::unique_ptr<pmbc::model::RandomStream> rng = pmbc::model::MakeRandomStream(sc.rng, sc.seed);
  const pmbc::control::ClosedLoopSummary s = pmbc::control::RunClosedLoop(sc.options, *rng);
  const std::string& base = st.points[static_cast<std::size_t>(c.point)].base;
  for (auto _ : state) {
    const nlohmann::ordered_json j = pmbc::scenario::SummaryJson(base, sc, s);
    const std::string text = j.dump();
    std::vector<std::optional<double>> measures;
    for (const pmbc::scenario::Measure& m : pmbc::scenario::Measures()) {
      measures.push_back(pmbc::scenario::MeasureValue(j, m));
    }
    benchmark::DoNotOptimize(text.data());
    benchmark::DoNotOptimize(measures.data());
  }
}
BENCHMARK(BM_CaseSummaryJson)->Unit(benchmark::kMicrosecond);

void BM_EncodeDecodeOutcome(benchmark::State& state) {
  const CaseOutcome o = RunCase(Table65(), Table65().cases[0], 0, 1);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string wire = EncodeOutcome(o);
    bytes = wire.size();
    const CaseOutcome back = DecodeOutcome(wire);
    benchmark::DoNotOptimize(back.row.measures.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeDecodeOutcome)->Unit(benchmark::kMicrosecond);

// Each iteration stores another case id, in a db file in a fresh temporary folder (WAL,
// synchronous = NORMAL, as pmbc batch opens it).
void BM_StoreOneResult(benchmark::State& state) {
  std::string folder = (std::filesystem::temp_directory_path() / "pmbc_bm_batch_XXXXXX").string();
  if (::mkdtemp(folder.data()) == nullptr) {
    state.SkipWithError("mkdtemp failed");
    return;
  }
  {
    ResultsDb db(folder + "/results.sqlite");
    CaseOutcome o = RunCase(Table65(), Table65().cases[0], 0, 1);
    std::int64_t i = 0;
    for (auto _ : state) {
      o.row.case_id = o.timing.case_id = std::to_string(i);
      o.row.case_index = i++;
      db.Insert(o.row, o.timing);
    }
  }
  std::filesystem::remove_all(folder);
}
BENCHMARK(BM_StoreOneResult)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
