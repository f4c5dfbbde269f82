// Accuracy and work of the ida engine against the exact engine on identical inputs: the
// figures of docs/engines.md section 5, as CSV on stdout (study,case,measure,value). No timing
// here (bm_replay times the same replays).
//   cmake --build build -j2 && build/benchmarks/accuracy_ida            (about a minute)
//   build/benchmarks/accuracy_ida rtol                                  (one study)
//
// Inputs: the exact engine's closed loop of the step scenario (base case, seed 747, and the
// other thesis seeds where said), recorded pass by pass and replayed open loop, plant only.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/ida_engine.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"

namespace {

using namespace pmbc;

void Emit(const std::string& study, const std::string& c, const std::string& measure, double v) {
  std::printf("%s,%s,%s,%.6g\n", study.c_str(), c.c_str(), measure.c_str(), v);
}

std::vector<model::MixerInputs> Record(std::int64_t seed, bool blender = false) {
  control::ClosedLoopOptions o;
  o.engine = model::EngineKind::kExact;
  o.plant.blender = blender;
  model::QBasicRandom rng(static_cast<double>(seed));
  std::vector<model::MixerInputs> v;
  control::RunClosedLoop(
      o, rng, [&v](const control::PassRecord& p) { v.push_back(control::MixerInputsOf(p)); });
  return v;
}

// One IDA replay against the exact one: errors at every point, work, or the failure.
void Compare(const std::string& study,
             const std::string& c,
             const std::vector<model::MixerInputs>& inputs,
             const model::ReplayResult& exact,
             const model::IdaOptions& o,
             bool blender = false) {
  model::PlantParams p;
  p.blender = blender;
  model::EngineOptions eo;
  eo.ida = o;
  model::ReplayResult r;
  try {
    r = model::Replay(inputs, model::EngineKind::kIda, p, model::ListingInitialState(), eo);
  } catch (const model::ReplayFailure& f) {
    Emit(study, c, "failed", 1);
    Emit(study, c, "failure_time_s", f.info().time_s);
    Emit(study, c, "failure_flag", f.info().flag);
    Emit(study, c, "passes_completed", static_cast<double>(f.partial().passes.size()));
    Emit(study, c, "ida_steps", static_cast<double>(f.partial().stats.ida_steps));
    std::fprintf(stderr, "%s %s: %s\n", study.c_str(), c.c_str(), f.what());
    return;
  }
  Emit(study, c, "failed", 0);
  const char* names[] = {"in", "mid", "out", "blend"};
  std::vector<double> out;
  for (std::size_t k = 0; k < (blender ? 4u : 3u); ++k) {
    double worst = 0.0, at = 0.0;
    int nan = 0;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const model::PointValues& a = r.passes[i].values;
      const model::PointValues& b = exact.passes[i].values;
      const double d = k < 3 ? std::abs(a.ph[k] - b.ph[k]) : std::abs(a.ph_blend - b.ph_blend);
      if (std::isnan(d)) {
        ++nan;
        continue;
      }
      if (k == 2) out.push_back(d);
      if (d > worst) {
        worst = d;
        at = 0.2 * static_cast<double>(i);
      }
    }
    Emit(study, c, std::string("max_abs_dph_") + names[k], worst);
    if (k == 2) Emit(study, c, "max_abs_dph_out_time_s", at);
    if (nan > 0) Emit(study, c, std::string("nan_ph_") + names[k], nan);
  }
  std::sort(out.begin(), out.end());
  if (!out.empty()) {
    Emit(study, c, "median_abs_dph_out", out[out.size() / 2]);
    Emit(study, c, "p99_abs_dph_out", out[out.size() * 99 / 100]);
  }
  const model::EngineStats& s = r.stats;
  Emit(study, c, "ida_steps", static_cast<double>(s.ida_steps));
  Emit(study, c, "ida_residual_evals", static_cast<double>(s.ida_residual_evals));
  Emit(study, c, "ida_jacobian_evals", static_cast<double>(s.ida_jacobian_evals));
  Emit(study, c, "ida_nonlinear_iterations", static_cast<double>(s.ida_nonlinear_iterations));
  Emit(study, c, "ida_nonlinear_conv_failures", static_cast<double>(s.ida_nonlinear_conv_failures));
  Emit(study, c, "ida_error_test_failures", static_cast<double>(s.ida_error_test_failures));
  Emit(study, c, "ida_restarts", static_cast<double>(s.ida_restarts));
  Emit(study, c, "ida_calc_ic_calls", static_cast<double>(s.ida_calc_ic_calls));
  Emit(study, c, "ida_clamped_concentrations", static_cast<double>(s.ida_clamped_concentrations));
}

std::string Sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

struct Fixture {
  std::vector<model::MixerInputs> inputs = Record(747);
  model::ReplayResult exact = model::Replay(inputs, model::EngineKind::kExact, {});
};

// rtol 1e-5 .. 1e-10, pH in and out of the error test; and the ablation (ODE in IDA, pH by
// the scalar solve afterwards).
void Rtol(const Fixture& f) {
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    for (const char* mode : {"ph_in", "ph_out", "afterwards"}) {
      model::IdaOptions o;
      o.rtol = rtol;
      o.ph_in_error_test = std::strcmp(mode, "ph_in") == 0;
      if (std::strcmp(mode, "afterwards") == 0) o.algebra = model::IdaAlgebra::kAfterwards;
      Compare("rtol", std::string(mode) + "_rtol" + Sci(rtol), f.inputs, f.exact, o);
    }
  }
}

// The algebraic unknowns: pH with the log-ratio or the charge-balance residual, or (x, delta);
// each with the default (scalar) restart and with IDACalcIC.
void Formulation(const Fixture& f) {
  for (auto form : {model::IdaFormulation::kPhLogRatio,
                    model::IdaFormulation::kPhChargeBalance,
                    model::IdaFormulation::kXDelta}) {
    for (auto restart : {model::IdaRestart::kScalar,
                         model::IdaRestart::kCalcIcSlope,
                         model::IdaRestart::kCalcIc}) {
      for (double rtol : {1e-6, 1e-8}) {
        model::IdaOptions o;
        o.formulation = form;
        o.restart = restart;
        o.rtol = rtol;
        Compare("formulation",
                model::ToString(form) + "_" + model::ToString(restart) + "_rtol" + Sci(rtol),
                f.inputs,
                f.exact,
                o);
      }
    }
  }
}

// The restart and the first step after it, at the default rtol; the prototype's procedure
// is calc-ic + last.
void Restart(const Fixture& f) {
  for (auto restart :
       {model::IdaRestart::kScalar, model::IdaRestart::kCalcIcSlope, model::IdaRestart::kCalcIc}) {
    for (auto step : {model::IdaInitialStep::kCurvature,
                      model::IdaInitialStep::kLast,
                      model::IdaInitialStep::kIda}) {
      for (bool ph_in : {true, false}) {
        model::IdaOptions o;
        o.restart = restart;
        o.initial_step = step;
        o.ph_in_error_test = ph_in;
        Compare(
            "restart",
            model::ToString(restart) + "_" + model::ToString(step) + (ph_in ? "_ph_in" : "_ph_out"),
            f.inputs,
            f.exact,
            o);
      }
    }
  }
  for (int order : {1, 2, 3, 5}) {
    model::IdaOptions o;
    o.max_order = order;
    Compare("max_order", "order" + std::to_string(order), f.inputs, f.exact, o);
  }
}

// The pH in the error test at tight rtol: which (rtol, atol_ph) finish within IDA's default
// 500 steps per call, and what the engine's default 20000 per sample costs where they do not.
void TightPh(const Fixture& f) {
  for (long max_steps : {500L, 20000L}) {
    for (double rtol : {1e-9, 1e-10, 1e-11, 1e-12}) {
      for (double atol_ph : {1e-6, 1e-8, 1e-10, 1e-12}) {
        model::IdaOptions o;
        o.rtol = rtol;
        o.atol_ph = atol_ph;
        o.max_steps = max_steps;
        Compare(
            "tight_ph_in",
            "maxsteps" + std::to_string(max_steps) + "_rtol" + Sci(rtol) + "_atolph" + Sci(atol_ph),
            f.inputs,
            f.exact,
            o);
      }
    }
  }
}

// Issue 21's engine changes one at a time (the influent outside the DAE is in all of them):
// errors and counters, and the CPU time of the replay against the exact engine's in this
// process (best of 3 each; the machine is shared, so the ratio is the figure).
double BestCpuSeconds(const std::function<void()>& run) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const std::clock_t t0 = std::clock();
    run();
    best = std::min(best, static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC);
  }
  return best;
}

void Engine21(const Fixture& f) {
  const double exact_s =
      BestCpuSeconds([&f] { (void)model::Replay(f.inputs, model::EngineKind::kExact, {}); });
  Emit("engine21", "exact", "cpu_s", exact_s);
  struct Case {
    std::string name;
    model::IdaOptions o;
  };
  std::vector<Case> cases;
  for (double rtol : {1e-7, 1e-6, 5e-6, 1e-5}) {
    model::IdaOptions o;
    o.rtol = rtol;
    o.linear_solver = model::IdaLinearSolver::kEigen;
    o.ph_absolute_tolerance = false;
    cases.push_back({"eigen_phrel_rtol" + Sci(rtol), o});
    o.linear_solver = model::IdaLinearSolver::kBlockTriangular;
    cases.push_back({"tri_phrel_rtol" + Sci(rtol), o});
    o.ph_absolute_tolerance = true;
    cases.push_back({"tri_phabs_rtol" + Sci(rtol), o});
    for (double eta : {1.5, 3.0}) {
      o.eta_max = eta;
      cases.push_back({"tri_phabs_eta" + Sci(eta) + "_rtol" + Sci(rtol), o});
    }
  }
  for (const Case& c : cases) {
    Compare("engine21", c.name, f.inputs, f.exact, c.o);
    model::EngineOptions eo;
    eo.ida = c.o;
    const double s = BestCpuSeconds([&] {
      (void)model::Replay(f.inputs, model::EngineKind::kIda, {}, model::ListingInitialState(), eo);
    });
    Emit("engine21", c.name, "cpu_s", s);
    Emit("engine21", c.name, "x_exact", s / exact_s);
  }
}

// The pH in the error test at tight rtol with IDA's 500 steps per call: does a smaller step
// growth bound (IDASetEtaMax) keep IDA out of the trap of docs/engines.md 5.4?
void EtaTrap(const Fixture& f) {
  for (double eta : {2.0, 1.5, 1.2}) {
    for (double rtol : {1e-9, 1e-10, 1e-11, 1e-12}) {
      for (double atol_ph : {1e-8, 1e-10, 1e-12}) {
        model::IdaOptions o;
        o.rtol = rtol;
        o.atol_ph = atol_ph;
        o.max_steps = 500;
        o.eta_max = eta;
        Compare("eta_trap",
                "eta" + Sci(eta) + "_rtol" + Sci(rtol) + "_atolph" + Sci(atol_ph),
                f.inputs,
                f.exact,
                o);
      }
    }
  }
}

// The other thesis seeds and the blender, at the defaults.
void Seeds(const Fixture& f) {
  Compare("seeds", "seed747", f.inputs, f.exact, {});
  for (std::int64_t seed : {137, 274, 3117}) {
    const std::vector<model::MixerInputs> in = Record(seed);
    const model::ReplayResult ex = model::Replay(in, model::EngineKind::kExact, {});
    Compare("seeds", "seed" + std::to_string(seed), in, ex, {});
  }
  model::PlantParams p;
  p.blender = true;
  const std::vector<model::MixerInputs> in = Record(747, true);
  const model::ReplayResult ex = model::Replay(in, model::EngineKind::kExact, p);
  Compare("seeds", "seed747_blender", in, ex, {}, true);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::pair<std::string, std::function<void(const Fixture&)>>> studies = {
      {"rtol", Rtol},
      {"formulation", Formulation},
      {"restart", Restart},
      {"tight_ph_in", TightPh},
      {"seeds", Seeds},
      {"engine21", Engine21},
      {"eta_trap", EtaTrap}};
  const Fixture f;
  std::printf("study,case,measure,value\n");
  for (const auto& [name, run] : studies) {
    if (argc > 1 && name != argv[1]) continue;
    run(f);
    std::fflush(stdout);
  }
  return 0;
}
