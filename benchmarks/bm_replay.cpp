// Replay of a recorded 1800 s input (the step scenario, base-case controller, seed 747,
// thesis engine) through one engine, plant only: no instruments, controller or random
// draws, no I/O. The inputs are recorded once, outside the timed loop.
//   cmake --build build -j2 && build/benchmarks/bm_replay
#include <benchmark/benchmark.h>

#include <vector>

#include "control/closed_loop.hpp"
#include "model/mixer.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"

namespace {

using namespace pmbc;

const std::vector<model::MixerInputs>& StepInputs() {
  static const std::vector<model::MixerInputs> inputs = [] {
    std::vector<model::MixerInputs> v;
    model::QBasicRandom rng(747.0);
    control::RunClosedLoop({}, rng, [&v](const control::PassRecord& r) {
      model::MixerInputs in;
      in.influent = r.influent;
      in.base_flow_1_lpm = r.base_flow_1_lpm;
      in.base_flow_2_lpm = r.base_flow_2_lpm;
      v.push_back(in);
    });
    return v;
  }();
  return inputs;
}

void ReplayThrough(benchmark::State& state, model::EngineKind kind, int substeps, bool blender) {
  const std::vector<model::MixerInputs>& inputs = StepInputs();
  model::PlantParams p;
  p.blender = blender;
  const model::EngineOptions options = model::EulerSubsteps(substeps);
  model::EngineStats stats;
  for (auto _ : state) {
    const model::ReplayResult r = model::Replay(inputs, kind, p, model::ListingInitialState(), options);
    benchmark::DoNotOptimize(r.passes.back().values.ph[2]);
    stats = r.stats;
  }
  state.counters["passes"] = static_cast<double>(inputs.size());
  state.counters["solver_iterations"] =
      static_cast<double>(stats.newton_iterations + stats.speciation_iterations);
  state.counters["ns_per_pass"] = benchmark::Counter(
      static_cast<double>(inputs.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ReplayStepExact(benchmark::State& s) { ReplayThrough(s, model::EngineKind::kExact, 1, false); }
void BM_ReplayStepThesis(benchmark::State& s) { ReplayThrough(s, model::EngineKind::kThesis, 1, false); }
void BM_ReplayStepExactBlender(benchmark::State& s) {
  ReplayThrough(s, model::EngineKind::kExact, 1, true);
}
void BM_ReplayStepThesisSubsteps(benchmark::State& s) {
  ReplayThrough(s, model::EngineKind::kThesis, static_cast<int>(s.range(0)), false);
}

BENCHMARK(BM_ReplayStepExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayStepThesis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayStepExactBlender)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayStepThesisSubsteps)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
