// The costs that bound how many workers one storing rank can keep busy (pmbc-mpi; the
// threaded batch's storing thread the same): one case of the Table 6.5 study (ramp, 1800 s,
// thesis engine), its row's encoding and decoding (what an MPI worker sends), and storing one
// result in a results db file (one transaction, as the batch does). Rank 0 keeps up with about
// BM_RunCase / BM_StoreOneResult workers (docs/batch.md, "The MPI runner").
//   cmake --build build -j2 && build/benchmarks/bm_batch
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "batch/results_db.hpp"
#include "batch/runner.hpp"
#include "batch/study.hpp"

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
