// The equilibrium solve across pH: the robust SolveSpeciationK (equilibrium.hpp) and the
// thesis's 2x2 Newton (equilibrium_thesis.hpp), each cold and warm-started; and SSINV.
//   cmake --build build -j2 --target bm_equilibrium && build/benchmarks/bm_equilibrium
//
// The stream at pH p (the argument, 1..13): the regulatory influent's weak acid (0.05 mol/L)
// and salt (0.005 mol/L), dG 5000 cal/mol at 298 K, with the strong acid 0.0055 mol/L and the
// base the charge balance needs for pH p; below the weak acid's buffer, no base and the strong
// acid instead. [W89 Eqs 3.4.1-3.4.3]
//   eps = alpha + Kw/h + x(h) - h,  x(h) = (Ka beta - h gamma) / (Ka + h)
// Cold: the robust solve without a guess, the thesis Newton from the listing's x = 1e-5,
// delta = 0. Warm: from the solution of the same stream with 0.1 % less base (as the engines
// warm-start from the previous sample's).
#include <benchmark/benchmark.h>

#include <cmath>

#include "estimation/fictitious_acid.hpp"
#include "model/composition.hpp"
#include "model/equilibrium.hpp"
#include "model/equilibrium_thesis.hpp"
#include "model/influent.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace {

using namespace pmbc;

constexpr double kTemperatureK = model::kBaseCaseTemperatureK;
constexpr double kDg = model::kBaseCaseDgCalPerMol;

struct Stream {
  model::Composition c;
  double ka = 0.0;
  double kw = 0.0;
};

Stream AtPh(double ph) {
  Stream s;
  s.ka = model::DissociationConstant(kDg, kTemperatureK);
  s.kw = model::WaterIonProduct(kTemperatureK);
  const double h = std::pow(10.0, -ph);
  s.c = model::kBaseCaseComposition;
  const double x = (s.ka * s.c.weak_acid - h * s.c.salt) / (s.ka + h);
  const double eps = s.c.strong_acid + s.kw / h + x - h;
  if (eps >= 0.0) {
    s.c.base = eps;
  } else {
    s.c.strong_acid = h - s.kw / h - x;  // no base: the strong acid sets the pH
  }
  return s;
}

Stream LessBase(Stream s) {
  s.c.base *= 0.999;
  if (s.c.base == 0.0) s.c.strong_acid *= 1.001;
  return s;
}

void BM_SolveSpeciationCold(benchmark::State& state) {
  const Stream s = AtPh(static_cast<double>(state.range(0)));
  int iterations = 0;
  for (auto _ : state) {
    const model::SpeciationResult r = model::SolveSpeciationK(s.c, s.ka, s.kw);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.ph);
  }
  state.counters["iterations"] = iterations;
}

void BM_SolveSpeciationWarm(benchmark::State& state) {
  const Stream s = AtPh(static_cast<double>(state.range(0)));
  const Stream near = LessBase(s);
  model::SpeciationOptions o;
  o.ph_guess = model::SolveSpeciationK(near.c, near.ka, near.kw).ph;
  int iterations = 0;
  for (auto _ : state) {
    const model::SpeciationResult r = model::SolveSpeciationK(s.c, s.ka, s.kw, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.ph);
  }
  state.counters["iterations"] = iterations;
}

void ThesisNewton(benchmark::State& state, bool warm) {
  const Stream s = AtPh(static_cast<double>(state.range(0)));
  model::ThesisNewtonState start;
  if (warm) {
    const Stream near = LessBase(s);
    (void)model::ThesisSpeciation(near.c, near.ka, near.kw, start);
  }
  model::ThesisSpeciationResult r;
  for (auto _ : state) {
    model::ThesisNewtonState st = start;
    r = model::ThesisSpeciation(s.c, s.ka, s.kw, st);
    // DoNotOptimize on a const reference: the non-const overload of benchmark 1.7.1 clobbers
    // doubles under GCC 12 (see bm_closed_loop.cpp).
    const double& sink = r.ph;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["restarts"] = r.singular_restarts + r.negative_restarts;
  state.counters["converged"] = r.converged ? 1 : 0;
  state.counters["ph_error"] = std::abs(r.ph - static_cast<double>(state.range(0)));
}

void BM_ThesisNewtonCold(benchmark::State& state) { ThesisNewton(state, false); }
void BM_ThesisNewtonWarm(benchmark::State& state) { ThesisNewton(state, true); }

BENCHMARK(BM_SolveSpeciationCold)->DenseRange(1, 13);
BENCHMARK(BM_SolveSpeciationWarm)->DenseRange(1, 13);
BENCHMARK(BM_ThesisNewtonCold)->DenseRange(1, 13);
BENCHMARK(BM_ThesisNewtonWarm)->DenseRange(1, 13);

// SSINV: the base flow that brings the effluent to the target pH (argument) under the
// controller's initial fictitious acid. [PMBC.BAS SSINV]
void BM_Ssinv(benchmark::State& state) {
  const double target = static_cast<double>(state.range(0));
  const estimation::FictitiousAcid acid;
  const estimation::SsinvInputs in;
  for (auto _ : state) {
    const double bf = estimation::SteadyStateBaseFlow(target, acid, in);
    benchmark::DoNotOptimize(bf);
  }
}
BENCHMARK(BM_Ssinv)->Arg(5)->Arg(7)->Arg(9);

}  // namespace

BENCHMARK_MAIN();
