// One 1800 s closed loop of the step scenario, base-case controller, no I/O: the thesis
// engine (aim, issue 3: under 3 ms on the project's 2-core machine), and each engine
// (BM_ClosedLoopStepEngine/0 thesis, /1 exact, /2 ida at its defaults); the thesis engine's
// also without the engine timer (BM_ClosedLoopStepThesisNoTimer), as the batch runs it.
//   cmake --build build -j2 && build/benchmarks/bm_closed_loop
#include <benchmark/benchmark.h>

#include "control/closed_loop.hpp"
#include "model/random.hpp"

namespace {

void BM_ClosedLoopStepThesis(benchmark::State& state) {
  const pmbc::control::ClosedLoopOptions options;
  double iae = 0.0;
  long long newton = 0;
  for (auto _ : state) {
    pmbc::model::QBasicRandom rng(747.0);
    const auto s = pmbc::control::RunClosedLoop(options, rng);
    iae = s.iae;
    newton = s.engine.newton_iterations;
    // DoNotOptimize on a const reference: the non-const overload of benchmark 1.7.1 clobbers
    // doubles under GCC 12 (it reported the Newton count as the IAE).
    const double& sink = iae;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["iae"] = iae;
  state.counters["newton_iterations"] = static_cast<double>(newton);
  state.counters["passes"] = 8999;
}
BENCHMARK(BM_ClosedLoopStepThesis)->Unit(benchmark::kMillisecond);

// The same loop as the batch runs it (batch/runner.cpp): without the engine timer
// (time_plant = false, plant_time_s 0), two clock reads a pass fewer; the same IAE.
void BM_ClosedLoopStepThesisNoTimer(benchmark::State& state) {
  pmbc::control::ClosedLoopOptions options;
  options.time_plant = false;
  double iae = 0.0;
  for (auto _ : state) {
    pmbc::model::QBasicRandom rng(747.0);
    iae = pmbc::control::RunClosedLoop(options, rng).iae;
    const double& sink = iae;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["iae"] = iae;
}
BENCHMARK(BM_ClosedLoopStepThesisNoTimer)->Unit(benchmark::kMillisecond);

void BM_ClosedLoopStepThesisComputedSplit(benchmark::State& state) {
  pmbc::control::ClosedLoopOptions options;
  options.controller.split.mode = pmbc::control::SplitMode::kComputed;
  for (auto _ : state) {
    pmbc::model::QBasicRandom rng(747.0);
    const double iae = pmbc::control::RunClosedLoop(options, rng).iae;
    benchmark::DoNotOptimize(iae);
  }
}
BENCHMARK(BM_ClosedLoopStepThesisComputedSplit)->Unit(benchmark::kMillisecond);

// range(0): 0 thesis, 1 exact, 2 ida at its defaults (model::IdaOptions).
void BM_ClosedLoopStepEngine(benchmark::State& state) {
  pmbc::control::ClosedLoopOptions options;
  const pmbc::model::EngineKind kinds[] = {pmbc::model::EngineKind::kThesis,
                                           pmbc::model::EngineKind::kExact,
                                           pmbc::model::EngineKind::kIda};
  options.engine = kinds[state.range(0)];
  pmbc::control::ClosedLoopSummary s;
  for (auto _ : state) {
    pmbc::model::QBasicRandom rng(747.0);
    s = pmbc::control::RunClosedLoop(options, rng);
    const double& sink = s.iae;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["iae"] = s.iae;
  state.counters["passes"] = s.passes;
  state.SetLabel(pmbc::model::ToString(options.engine));
}
BENCHMARK(BM_ClosedLoopStepEngine)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
