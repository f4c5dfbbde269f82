// One 1800 s closed loop of the step scenario, base-case controller, thesis engine, no I/O.
// Aim (issue 3): under 3 ms on the project's 2-core machine.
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

}  // namespace

BENCHMARK_MAIN();
