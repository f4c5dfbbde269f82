// Replay of a recorded 1800 s input (the step scenario, base-case controller, seed 747,
// thesis engine) through one engine, plant only: no instruments, controller or random
// draws, no I/O. The inputs are recorded once, outside the timed loop.
// The ida benchmarks replay the exact engine's closed loop instead (the inputs of
// build/benchmarks/accuracy_ida, whose errors they pair with), against the exact engine on
// the same inputs (BM_ReplayExactLoopExact).
//   cmake --build build -j2 && build/benchmarks/bm_replay
//   build/benchmarks/bm_replay --benchmark_filter='ExactLoop|Ida' --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/mixer.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"

namespace {

using namespace pmbc;

std::vector<model::MixerInputs> RecordStep(model::EngineKind engine) {
  std::vector<model::MixerInputs> v;
  model::QBasicRandom rng(747.0);
  control::ClosedLoopOptions o;
  o.engine = engine;
  control::RunClosedLoop(
      o, rng, [&v](const control::PassRecord& r) { v.push_back(control::MixerInputsOf(r)); });
  return v;
}

const std::vector<model::MixerInputs>& ExactLoopInputs() {
  static const std::vector<model::MixerInputs> inputs = RecordStep(model::EngineKind::kExact);
  return inputs;
}

const std::vector<model::MixerInputs>& StepInputs() {
  static const std::vector<model::MixerInputs> inputs = [] {
    std::vector<model::MixerInputs> v;
    model::QBasicRandom rng(747.0);
    control::RunClosedLoop(
        {}, rng, [&v](const control::PassRecord& r) { v.push_back(control::MixerInputsOf(r)); });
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
    const model::ReplayResult r =
        model::Replay(inputs, kind, p, model::ListingInitialState(), options);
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

void BM_ReplayStepExact(benchmark::State& s) {
  ReplayThrough(s, model::EngineKind::kExact, 1, false);
}
void BM_ReplayStepThesis(benchmark::State& s) {
  ReplayThrough(s, model::EngineKind::kThesis, 1, false);
}
void BM_ReplayStepExactBlender(benchmark::State& s) {
  ReplayThrough(s, model::EngineKind::kExact, 1, true);
}
void BM_ReplayStepThesisSubsteps(benchmark::State& s) {
  ReplayThrough(s, model::EngineKind::kThesis, static_cast<int>(s.range(0)), false);
}

// The ida engine on the exact closed loop's inputs: IDA's counters as benchmark counters.
void ReplayIda(benchmark::State& state, const model::IdaOptions& o) {
  const std::vector<model::MixerInputs>& inputs = ExactLoopInputs();
  model::EngineOptions options;
  options.ida = o;
  model::EngineStats stats;
  for (auto _ : state) {
    const model::ReplayResult r =
        model::Replay(inputs, model::EngineKind::kIda, {}, model::ListingInitialState(), options);
    benchmark::DoNotOptimize(r.passes.back().values.ph[2]);
    stats = r.stats;
  }
  state.counters["ida_steps"] = static_cast<double>(stats.ida_steps);
  state.counters["res_evals"] = static_cast<double>(stats.ida_residual_evals);
  state.counters["jac_evals"] = static_cast<double>(stats.ida_jacobian_evals);
  state.counters["err_fails"] = static_cast<double>(stats.ida_error_test_failures);
  state.counters["conv_fails"] = static_cast<double>(stats.ida_nonlinear_conv_failures);
}

void BM_ReplayExactLoopExact(benchmark::State& state) {
  const std::vector<model::MixerInputs>& inputs = ExactLoopInputs();
  for (auto _ : state) {
    const model::ReplayResult r = model::Replay(inputs, model::EngineKind::kExact, {});
    benchmark::DoNotOptimize(r.passes.back().values.ph[2]);
  }
}

// Args: -log10(rtol), pH in the error test (1) or not (0).
void BM_ReplayIda(benchmark::State& state) {
  model::IdaOptions o;
  o.rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  o.ph_in_error_test = state.range(1) == 1;
  ReplayIda(state, o);
}

// The ablations and the procedure of the prototype, at the default rtol 1e-7.
void BM_ReplayIdaPrototypeRestart(benchmark::State& state) {
  model::IdaOptions o;  // IDACalcIC from the previous pH, the first step from the last one
  o.restart = model::IdaRestart::kCalcIc;
  o.initial_step = model::IdaInitialStep::kLast;
  ReplayIda(state, o);
}
void BM_ReplayIdaCalcIcSlope(benchmark::State& state) {
  model::IdaOptions o;
  o.restart = model::IdaRestart::kCalcIcSlope;
  ReplayIda(state, o);
}
void BM_ReplayIdaSundialsBuiltVectorsAndLu(benchmark::State& state) {
  model::IdaOptions o;
  o.fast_vector_ops = false;
  o.linear_solver = model::IdaLinearSolver::kSundialsDense;
  ReplayIda(state, o);
}
void BM_ReplayIdaSundialsBuiltLu(benchmark::State& state) {
  model::IdaOptions o;
  o.linear_solver = model::IdaLinearSolver::kSundialsDense;
  ReplayIda(state, o);
}
void BM_ReplayIdaOdeThenPh(benchmark::State& state) {
  model::IdaOptions o;
  o.algebra = model::IdaAlgebra::kAfterwards;
  ReplayIda(state, o);
}

BENCHMARK(BM_ReplayStepExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayExactLoopExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayIda)->ArgsProduct({{5, 6, 7, 8, 9, 10}, {1, 0}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayIdaPrototypeRestart)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayIdaCalcIcSlope)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayIdaSundialsBuiltVectorsAndLu)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayIdaSundialsBuiltLu)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayIdaOdeThenPh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayStepThesis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayStepExactBlender)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayStepThesisSubsteps)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
