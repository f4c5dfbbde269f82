// The estimators of the fictitious acid: one fit and one covariance, Ceres against the
// thesis's AdaptPar, and a 1800 s closed loop (step scenario, base case, seed 747) with each.
//   cmake --build build -j2 && build/benchmarks/bm_estimator
// The data: the readings the base-case controller fitted at t = 84.2 s with seed 747
// (effluent near 7, first composition), where AdaptPar converges in 15 iterations.
#include <benchmark/benchmark.h>

#include <string>

#include "control/closed_loop.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_step.hpp"
#include "estimation/estimator_thesis.hpp"
#include "model/random.hpp"

namespace {

using pmbc::estimation::EstimationData;
using pmbc::estimation::EstimatorOptions;
using pmbc::estimation::FictitiousAcid;
using pmbc::estimation::ResidualKind;

EstimationData OperatingPoint() {
  return EstimationData{.ph = {2.65798577, 3.929910745, 6.789350871},
                        .base = {0.0, 0.02497428002, 0.03568414478},
                        .influent_temperature_k = 298.0,
                        .effluent_temperature_k = 298.0,
                        .wastewater_flow_lpm = 2.0,
                        .base_flow_lpm = 1.11,
                        .split = 0.6};
}

// The controller's model before the fit: the listing's start.
const FictitiousAcid kPrevious = pmbc::estimation::kInitialAcid;

void BM_AdaptPar(benchmark::State& state) {
  const EstimationData d = OperatingPoint();
  int iterations = 0;
  for (auto _ : state) {
    const auto r = pmbc::estimation::AdaptPar(kPrevious, d);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.acid.af);
  }
  state.counters["newton_iterations"] = iterations;
}
BENCHMARK(BM_AdaptPar);

// The controller's per-step fit (EstimateStep: TinySolver, Estimate as its fallback).
// range(0): 0 inverted residual, 1 pH residual; range(1): 1 with covariance.
void BM_CeresFit(benchmark::State& state) {
  const EstimationData d = OperatingPoint();
  EstimatorOptions o;
  o.residual = state.range(0) == 0 ? ResidualKind::kInvertedEquilibrium : ResidualKind::kPh;
  o.compute_covariance = state.range(1) == 1;
  int iterations = 0;
  pmbc::estimation::StepFallback fallback = pmbc::estimation::StepFallback::kNone;
  for (auto _ : state) {
    const auto r = pmbc::estimation::EstimateStep(d, o, kPrevious, &fallback);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.acid.af);
  }
  state.counters["iterations"] = iterations;
  state.counters["fallback"] = fallback == pmbc::estimation::StepFallback::kNone ? 0 : 1;
  state.SetLabel(std::string(o.residual == ResidualKind::kPh ? "ph" : "inverted") +
                 (o.compute_covariance ? ", with covariance" : ", no covariance"));
}
BENCHMARK(BM_CeresFit)->ArgsProduct({{0, 1}, {0, 1}});

// The full ceres::Problem (Estimate: offline fits, losses, covariances), the same data.
void BM_CeresFitFullProblem(benchmark::State& state) {
  const EstimationData d = OperatingPoint();
  EstimatorOptions o;
  o.residual = state.range(0) == 0 ? ResidualKind::kInvertedEquilibrium : ResidualKind::kPh;
  o.compute_covariance = state.range(1) == 1;
  int iterations = 0;
  for (auto _ : state) {
    const auto r = pmbc::estimation::Estimate(d, o, kPrevious);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.acid.af);
  }
  state.counters["ceres_iterations"] = iterations;
  state.SetLabel(std::string(o.residual == ResidualKind::kPh ? "ph" : "inverted") +
                 (o.compute_covariance ? ", with covariance" : ", no covariance"));
}
BENCHMARK(BM_CeresFitFullProblem)->ArgsProduct({{0, 1}, {0, 1}});

// The covariance alone (EstimateCovariance builds the three-block problem, then the rank
// test and Ceres Covariance with DENSE_SVD).
void BM_CeresCovariance(benchmark::State& state) {
  const EstimationData d = OperatingPoint();
  EstimatorOptions o;
  o.residual = state.range(0) == 0 ? ResidualKind::kInvertedEquilibrium : ResidualKind::kPh;
  const FictitiousAcid at = pmbc::estimation::Estimate(d, o, kPrevious).acid;
  for (auto _ : state) {
    const auto c = pmbc::estimation::EstimateCovariance(d, o, at);
    benchmark::DoNotOptimize(c.af_standard_error);
  }
  state.SetLabel(o.residual == ResidualKind::kPh ? "ph" : "inverted");
}
BENCHMARK(BM_CeresCovariance)->Arg(0)->Arg(1);

// range(0): 0 thesis (AdaptPar), 1 Ceres inverted, 2 Ceres pH.
void BM_ClosedLoopStep(benchmark::State& state) {
  pmbc::control::ClosedLoopOptions o;
  if (state.range(0) > 0) {
    o.controller.estimator_kind = pmbc::control::EstimatorKind::kCeres;
    o.controller.ceres.weights = o.controller.estimator.weights;
    o.controller.ceres.residual =
        state.range(0) == 1 ? ResidualKind::kInvertedEquilibrium : ResidualKind::kPh;
  }
  pmbc::control::ClosedLoopSummary s;
  for (auto _ : state) {
    pmbc::model::QBasicRandom rng(747.0);
    s = pmbc::control::RunClosedLoop(o, rng);
    benchmark::DoNotOptimize(s.iae);
  }
  state.counters["iae"] = s.iae;
  state.counters["fits"] = s.fits.Total();
  state.SetLabel(state.range(0) == 0   ? "thesis"
                 : state.range(0) == 1 ? "ceres inverted"
                                       : "ceres ph");
}
BENCHMARK(BM_ClosedLoopStep)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
