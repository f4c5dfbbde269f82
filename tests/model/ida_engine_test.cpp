// The ida engine (the plant as one DAE in SUNDIALS IDA) against the exact engine on the
// inputs of a step-scenario closed loop replayed open loop; its counters across restarts;
// consistent initialisation from extreme compositions; the failure path; the options.
// The measured figures are in docs/engines.md section 5 (build/benchmarks/accuracy_ida).
#include "model/ida_engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/exact_engine.hpp"
#include "model/mass_balance.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"

namespace pmbc::model {
namespace {

// The exact engine's closed loop of the step scenario (base case, seed 747), pass by pass.
const std::vector<MixerInputs>& StepInputs(bool blender = false) {
  static std::map<bool, std::vector<MixerInputs>> cache;
  auto it = cache.find(blender);
  if (it != cache.end()) return it->second;
  control::ClosedLoopOptions o;
  o.engine = EngineKind::kExact;
  o.plant.blender = blender;
  QBasicRandom rng(747.0);
  std::vector<MixerInputs> v;
  control::RunClosedLoop(
      o, rng, [&v](const control::PassRecord& r) { v.push_back(control::MixerInputsOf(r)); });
  return cache.emplace(blender, std::move(v)).first->second;
}

PlantParams Plant(bool blender) {
  PlantParams p;
  p.blender = blender;
  return p;
}

const ReplayResult& ExactReplay(bool blender = false) {
  static std::map<bool, ReplayResult> cache;
  auto it = cache.find(blender);
  if (it != cache.end()) return it->second;
  return cache.emplace(blender, Replay(StepInputs(blender), EngineKind::kExact, Plant(blender)))
      .first->second;
}

// Max |pH_ida - pH_exact| over the replay at influent, midpoint, effluent (and blender).
struct Errors {
  std::array<double, 4> max{};
  EngineStats stats;
};

Errors IdaErrors(const IdaOptions& o, bool blender = false) {
  EngineOptions eo;
  eo.ida = o;
  const ReplayResult r =
      Replay(StepInputs(blender), EngineKind::kIda, Plant(blender), ListingInitialState(), eo);
  const ReplayResult& ex = ExactReplay(blender);
  Errors e;
  e.stats = r.stats;
  for (std::size_t i = 0; i < r.passes.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      e.max[k] = std::max(e.max[k], std::abs(r.passes[i].values.ph[k] - ex.passes[i].values.ph[k]));
    }
    if (blender) {
      e.max[3] =
          std::max(e.max[3], std::abs(r.passes[i].values.ph_blend - ex.passes[i].values.ph_blend));
    }
  }
  std::cout << "ida rtol " << o.rtol << (o.ph_in_error_test ? " pH in" : " pH out")
            << ": max |dpH| influent " << e.max[0] << ", midpoint " << e.max[1] << ", effluent "
            << e.max[2];
  if (blender) std::cout << ", blender " << e.max[3];
  std::cout << " (" << e.stats.ida_steps << " steps)\n";
  return e;
}

IdaOptions Rtol(double rtol, bool ph_in) {
  IdaOptions o;
  o.rtol = rtol;
  o.ph_in_error_test = ph_in;
  return o;
}

// Each replay once (about 0.1-0.3 s each in Release).
const Errors& Cached(double rtol, bool ph_in) {
  static std::map<std::pair<double, bool>, Errors> cache;
  const auto key = std::make_pair(rtol, ph_in);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, IdaErrors(Rtol(rtol, ph_in))).first;
  return it->second;
}

TEST(IdaEngine, DefaultsReplayTheStepInputsWithinAThousandthOfAPhAtEveryPoint) {
  // The issue's requirement for the default rtol 1e-5 with the pH in the error test, its
  // weight absolute (measured: influent 0, outside the DAE; midpoint 1.6e-5, effluent 6.6e-4).
  constexpr double kDefaultTol = 1e-3;  // [pH]
  const Errors& e = Cached(IdaOptions{}.rtol, true);
  EXPECT_LE(e.max[0], kDefaultTol);
  EXPECT_LE(e.max[1], kDefaultTol);
  EXPECT_LE(e.max[2], kDefaultTol);
}

TEST(IdaEngine, MeetsTheIssuesEffluentAccuracyWithThePhInAndOutOfTheErrorTest) {
  // Issue 6: <= 5e-3 at rtol 1e-6 with the pH in the error test (measured 8.9e-4); <= 2e-5 at
  // rtol 1e-10 with it out (measured 5.3e-6) and, now that its failures at tight rtol are
  // understood and avoided (docs/engines.md 5.4), with it in (measured 4.2e-6).
  constexpr double kLooseTol = 5e-3, kTightTol = 2e-5;  // [pH]
  EXPECT_LE(Cached(1e-6, true).max[2], kLooseTol);
  EXPECT_LE(Cached(1e-10, false).max[2], kTightTol);
  EXPECT_LE(Cached(1e-10, true).max[2], kTightTol);
  // The influent (no dynamics) and the midpoint are reported too: the influent is the scalar
  // solve of a constant outside the DAE, the midpoint is better buffered than the effluent.
  for (const auto& [rtol, in] :
       {std::pair{1e-6, true}, std::pair{1e-10, false}, std::pair{1e-10, true}}) {
    EXPECT_LE(Cached(rtol, in).max[0], 1e-9) << rtol << in;
    EXPECT_LE(Cached(rtol, in).max[1], Cached(rtol, in).max[2]) << rtol << in;
  }
}

TEST(IdaEngine, EffluentErrorFallsWithRtol) {
  // pH in the error test (its weight absolute): 1.6e-4, 1.6e-5, 4.0e-6 at rtol 1e-6, 1e-8,
  // 1e-10 (before issue 21, with the relative weight, 8.9e-4, 4.6e-5, 4.2e-6); each hundredfold
  // cut of rtol at least thirds the error (the last ratio is 4.0, near the floor of 5.4).
  constexpr double kMinRatio = 3.0;
  const double e6 = Cached(1e-6, true).max[2];
  const double e8 = Cached(1e-8, true).max[2];
  const double e10 = Cached(1e-10, true).max[2];
  EXPECT_GT(e6, kMinRatio * e8);
  EXPECT_GT(e8, kMinRatio * e10);
  // pH out of the error test is the less accurate at loose rtol (the steps ignore the steep
  // titration curve) and catches up at tight rtol.
  EXPECT_GT(Cached(1e-6, false).max[2], 4.0 * e6);
}

TEST(IdaEngine, CountersAccumulateAcrossRestarts) {
  const Errors& e = Cached(IdaOptions{}.rtol, true);
  const EngineStats& s = e.stats;
  EXPECT_EQ(s.steps, 8999);
  EXPECT_EQ(s.ida_restarts, 8999);  // one IDAReInit per sample (restart scalar)
  EXPECT_EQ(s.ida_calc_ic_calls, 0);
  EXPECT_GT(s.ida_steps, 3 * 8999);       // several BDF steps per 0.2 s sample
  EXPECT_GE(s.ida_jacobian_evals, 8999);  // at least one setup after each restart
  EXPECT_GE(s.ida_residual_evals, s.ida_nonlinear_iterations);
  EXPECT_GT(s.ida_error_test_failures, 0);
  EXPECT_EQ(s.ida_clamped_concentrations, 0);
  // IDAReInit zeroes IDA's own counters: the engine's sums only grow.
  IdaEngine engine(PlantParams{});
  long long last = 0;
  for (int i = 0; i < 5; ++i) {
    (void)engine.Step(StepInputs()[static_cast<std::size_t>(i)]);
    EXPECT_GT(engine.stats().ida_steps, last);
    last = engine.stats().ida_steps;
  }
}

TEST(IdaEngine, BlenderPhMatchesTheExactEngine) {
  // The blender's residence time is 100 s and its stream near neutral, where the titration
  // curve is steep: its pH carries the integration error of 500 samples, so it needs a tighter
  // rtol than the default 1e-5 (there: blender 3.6e-3, effluent 1.1e-3; docs/engines.md 5.5).
  // At rtol 1e-7 (the default before issue 21; measured: blender 8.2e-5, effluent 3.7e-5;
  // before issue 21 blender 7.6e-6, effluent 1.7e-4).
  IdaOptions o;
  o.rtol = 1e-7;
  const Errors e = IdaErrors(o, true);
  EXPECT_LE(e.max[2], 1e-3);
  EXPECT_LE(e.max[3], 1e-4);
}

// A plant state with mixer 1 at pH ~1 and mixer 2 at pH ~13 at 310 K.
PlantState ExtremeState() {
  PlantState s;
  s.mixers[0].composition = {.weak_acid = 0.01, .strong_acid = 0.1, .salt = 0.001, .base = 0.0};
  s.mixers[0].temperature_k = 310.0;
  s.mixers[1].composition = {.weak_acid = 0.01, .strong_acid = 0.002, .salt = 0.001, .base = 0.11};
  s.mixers[1].temperature_k = 290.0;
  s.blender = s.mixers[1];
  return s;
}

TEST(IdaEngine, RestartsAreConsistentFromExtremeCompositions) {
  // From pH 1 (mixer 1) and pH 13 (mixer 2), with the first algebraic guess from the scalar
  // solve or pH 7, 1 or 13, every restart procedure finds the equilibrium; later samples
  // jump dG (5000 -> 9000 -> 3000 cal/mol) and the influent (strong acid -> salt only), so
  // IDACalcIC starts far from the new root. Against the exact engine after each sample:
  // |dpH| <= 1e-4 (IDA's tolerances, the steep curves of pH 1-13).
  constexpr double kTol = 1e-4;  // [pH]
  std::vector<MixerInputs> inputs(3);
  inputs[0].influent.composition = {.weak_acid = 0.0, .strong_acid = 0.1, .salt = 0.0, .base = 0.0};
  inputs[0].influent.dg_cal_per_mol = 5000.0;
  inputs[0].influent.temperature_k = 300.0;
  inputs[0].influent.flow_lpm = 1.0;
  inputs[0].base_flow_1_lpm = 0.5;
  inputs[0].base_flow_2_lpm = 1.0;
  inputs[1] = inputs[0];
  inputs[1].influent.composition = {
      .weak_acid = 0.0, .strong_acid = 0.0, .salt = 0.02, .base = 0.0};
  inputs[1].influent.dg_cal_per_mol = 9000.0;
  inputs[1].influent.temperature_k = 330.0;
  inputs[2] = inputs[1];
  inputs[2].influent.dg_cal_per_mol = 3000.0;
  inputs[2].base_flow_1_lpm = 0.0;
  for (bool blender : {false, true}) {
    const PlantParams p = Plant(blender);
    ExactEngine exact(p, ExtremeState());
    std::vector<PointValues> ref;
    for (const MixerInputs& in : inputs) ref.push_back(exact.Step(in));
    for (IdaRestart restart :
         {IdaRestart::kScalar, IdaRestart::kCalcIcSlope, IdaRestart::kCalcIc}) {
      for (double guess : {0.0, 7.0, 1.0, 13.0}) {
        // IDACalcIC's Newton from pH 7 for the pH-1 stream (0.1 M strong acid) fails: there
        // the log ratio's slope is ~3e-4 per pH, the first step overshoots by ~1e4 pH units,
        // [H+] overflows, the residual reports +1 and IDACalcIC gives up (IDA_NO_RECOVERY;
        // docs/engines.md 5.3). From pH 1 or 13, 12 units off the other mixer's root, it works.
        if (guess == 7.0 && restart != IdaRestart::kScalar) continue;
        IdaOptions o;
        o.restart = restart;
        if (guess > 0.0) o.initial_ph_guess = guess;  // 0: the scalar solve of the initial state
        IdaEngine engine(p, ExtremeState(), o);
        for (std::size_t i = 0; i < inputs.size(); ++i) {
          PointValues v;
          try {
            v = engine.Step(inputs[i]);
          } catch (const EngineFailure& e) {
            ADD_FAILURE() << ToString(restart) << " guess " << guess << " blender " << blender
                          << " sample " << i << ": " << e.what();
            break;
          }
          for (std::size_t k = 0; k < 3; ++k) {
            EXPECT_NEAR(v.ph[k], ref[i].ph[k], kTol)
                << ToString(restart) << " guess " << guess << " sample " << i << " point " << k;
          }
          if (blender) {
            EXPECT_NEAR(v.ph_blend, ref[i].ph_blend, kTol) << ToString(restart);
          }
        }
        // The extremes are reached: pH ~1 in mixer 1 and ~13 in mixer 2 at the first sample.
        EXPECT_LT(ref[0].ph[1], 1.5);
        EXPECT_GT(ref[0].ph[2], 12.5);
      }
    }
  }
}

TEST(IdaEngine, AFailureIsAnEngineFailureAndLeavesTheLastCompletedSample) {
  // The test hook makes the residual fail (-1) from t = 1.1 s on: samples 0-4 complete,
  // sample 5 (1.0-1.2 s) fails in IDASolve with IDA_RES_FAIL.
  IdaOptions o;
  o.fail_at_s = 1.1;
  const std::vector<MixerInputs> in(StepInputs().begin(), StepInputs().begin() + 20);
  IdaEngine engine(PlantParams{}, ListingInitialState(), o);
  try {
    (void)Replay(in, engine);
    FAIL() << "the replay did not fail";
  } catch (const ReplayFailure& f) {
    const EngineFailureInfo& info = f.info();
    EXPECT_EQ(f.partial().passes.size(), 5u);
    EXPECT_EQ(info.sample, 5);
    EXPECT_EQ(info.engine, "ida");
    EXPECT_EQ(info.call, "IDASolve");
    EXPECT_LT(info.flag, 0);
    EXPECT_EQ(info.flag_name, "IDA_RES_FAIL");
    EXPECT_GE(info.time_s, 1.0 - 1e-9);
    EXPECT_LT(info.time_s, 1.2);
    for (double ph : {info.ph[0], info.ph[1], info.ph[2]}) EXPECT_TRUE(std::isfinite(ph));
    EXPECT_TRUE(std::isnan(info.ph[3]));  // no blender
    EXPECT_TRUE(std::isfinite(info.state.mixers[1].composition.base));
    EXPECT_NE(std::string(f.what()).find("IDA_RES_FAIL"), std::string::npos) << f.what();
    // The engine is left at the last completed sample.
    EXPECT_EQ(engine.state().mixers[1].composition.base,
              f.partial().passes.back().state.mixers[1].composition.base);
    EXPECT_EQ(engine.stats().steps, 5);
  }
}

TEST(IdaEngine, ManyEnginesAreBuiltAndFreedWithoutLeaks) {
  // Every SUNDIALS object is owned by RAII; the sanitizer build checks that nothing leaks,
  // this that construction and destruction work in any order and with either linear solver.
  for (int i = 0; i < 50; ++i) {
    IdaOptions o;
    o.linear_solver = static_cast<IdaLinearSolver>(i % 3);
    o.fast_vector_ops = i % 3 != 0;
    o.formulation = i % 5 == 0 ? IdaFormulation::kXDelta : IdaFormulation::kPhLogRatio;
    auto a = std::make_unique<IdaEngine>(Plant(i % 4 == 0), ListingInitialState(), o);
    auto b = std::make_unique<IdaEngine>(Plant(false), ListingInitialState(), o);
    (void)a->Step(StepInputs()[0]);
    a.reset();
    (void)b->Step(StepInputs()[0]);
  }
}

TEST(IdaEngine, EveryLinearSolverAndVectorBuildGivesTheSameReplay) {
  // Eigen's LU and project-built vector operations round differently from SUNDIALS's, nothing
  // more: the first 400 samples agree to 1e-9 pH.
  const std::vector<MixerInputs> in(StepInputs().begin(), StepInputs().begin() + 400);
  IdaOptions fast;  // the block-triangular substitution
  IdaOptions eigen;
  eigen.linear_solver = IdaLinearSolver::kEigen;
  IdaOptions slow;
  slow.linear_solver = IdaLinearSolver::kSundialsDense;
  slow.fast_vector_ops = false;
  EngineOptions a, b, c;
  a.ida = fast;
  b.ida = slow;
  c.ida = eigen;
  const ReplayResult ra = Replay(in, EngineKind::kIda, PlantParams{}, ListingInitialState(), a);
  const ReplayResult rb = Replay(in, EngineKind::kIda, PlantParams{}, ListingInitialState(), b);
  const ReplayResult rc = Replay(in, EngineKind::kIda, PlantParams{}, ListingInitialState(), c);
  for (std::size_t i = 0; i < in.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(ra.passes[i].values.ph[k], rb.passes[i].values.ph[k], 1e-9) << i << " " << k;
      EXPECT_NEAR(ra.passes[i].values.ph[k], rc.passes[i].values.ph[k], 1e-9) << i << " " << k;
    }
  }
}

TEST(IdaEngine, ConservesMatterWithinItsToleranceByTheIntegratedOutflow) {
  // The outlet integrated as five more differential unknowns (IdaOptions::outlet_integral):
  // in - out - accumulation of each conserved quantity over the first 2000 samples of the step
  // inputs, at rtol 1e-10. Every term is IDA's own, so the residual is the integration error
  // of IDA's balances: at most 1e-9 of the throughput (a lost term is 1e-3 or more).
  constexpr double kRelTol = 1e-9;
  const std::vector<MixerInputs> in(StepInputs().begin(), StepInputs().begin() + 2000);
  for (bool blender : {false, true}) {
    IdaOptions o;
    o.rtol = 1e-10;
    o.outlet_integral = true;
    const PlantParams p = Plant(blender);
    IdaEngine engine(p, ListingInitialState(), o);
    PlantBalance b;
    double worst = 0.0;
    for (const MixerInputs& x : in) {
      const PlantState before = engine.state();
      (void)engine.Step(x);
      AddPass(b, x, p, before, engine.state(), engine.outlet_integral());
    }
    for (std::size_t q = 0; q < kConservedCount; ++q) {
      const auto c = static_cast<Conserved>(q);
      worst = std::max(worst, std::abs(b.Residual(c)) / b.Scale(c));
      EXPECT_LE(std::abs(b.Residual(c)), kRelTol * b.Scale(c))
          << "quantity " << q << ", blender " << blender;
    }
    std::cout << "ida mass balance, rtol 1e-10, blender " << blender << ": worst residual " << worst
              << " of the throughput\n";
  }
}

TEST(IdaEngine, TheAblationSolvesThePhAfterAnOdeInIda) {
  // IDA on the balances alone, SolveSpeciation afterwards: no algebraic components, the
  // speciation counted; over the whole step replay at rtol 1e-7 (pinned: the bound is that
  // rtol's), as accurate as the DAE with the pH out of the error test (docs/engines.md 5.4).
  // Measured: max |dpH| influent 0 (its pH is solved from the same composition), midpoint
  // 2.3e-6, effluent 2.5e-3 (at 292.2 s); the bounds are twice those.
  constexpr double kMaxPhIn = 1e-12;  // [pH]
  constexpr double kMaxPhMid = 5e-6;  // [pH]
  constexpr double kMaxPhOut = 5e-3;  // [pH]
  IdaOptions o;
  o.rtol = 1e-7;  // the ablation is 100 times less accurate than the DAE at equal rtol (5.4)
  o.algebra = IdaAlgebra::kAfterwards;
  EngineOptions eo;
  eo.ida = o;
  const ReplayResult r =
      Replay(StepInputs(), EngineKind::kIda, PlantParams{}, ListingInitialState(), eo);
  const ReplayResult& ex = ExactReplay();
  ASSERT_EQ(r.passes.size(), ex.passes.size());
  EXPECT_GT(r.stats.speciation_iterations, 0);
  std::array<double, 3> worst{};
  for (std::size_t i = 0; i < r.passes.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      worst[k] = std::max(worst[k], std::abs(r.passes[i].values.ph[k] - ex.passes[i].values.ph[k]));
    }
  }
  std::cout << "ODE ablation, rtol 1e-7: max |dpH| influent " << worst[0] << ", midpoint "
            << worst[1] << ", effluent " << worst[2] << "\n";
  EXPECT_LE(worst[0], kMaxPhIn);
  EXPECT_LE(worst[1], kMaxPhMid);
  EXPECT_LE(worst[2], kMaxPhOut);
}

TEST(IdaOptions, DefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_EQ(Validate(IdaOptions{}), std::nullopt);
  auto bad = [](auto edit) {
    IdaOptions o;
    edit(o);
    return Validate(o).value_or("");
  };
  EXPECT_NE(bad([](IdaOptions& o) { o.rtol = 0.0; }).find("rtol"), std::string::npos);
  EXPECT_NE(bad([](IdaOptions& o) { o.atol_ph = -1.0; }).find("pH"), std::string::npos);
  EXPECT_NE(bad([](IdaOptions& o) { o.max_order = 6; }).find("order"), std::string::npos);
  EXPECT_NE(bad([](IdaOptions& o) { o.max_step_s = 0.0; }).find("step"), std::string::npos);
  EXPECT_NE(bad([](IdaOptions& o) { o.max_steps = 0; }).find("steps"), std::string::npos);
  IdaOptions negative;
  negative.rtol = -1.0;
  EXPECT_THROW(IdaEngine(PlantParams{}, ListingInitialState(), negative), std::invalid_argument);
  for (const char* f : {"ph-log-ratio", "ph-charge-balance", "x-delta"}) {
    EXPECT_EQ(ToString(ParseIdaFormulation(f)), f);
  }
  for (const char* r : {"scalar", "calc-ic-slope", "calc-ic"})
    EXPECT_EQ(ToString(ParseIdaRestart(r)), r);
  for (const char* s : {"curvature", "last", "ida"}) EXPECT_EQ(ToString(ParseIdaInitialStep(s)), s);
  EXPECT_THROW(ParseIdaRestart("calcic"), std::invalid_argument);
}

TEST(PlantEngine, ParsesAndMakesTheIdaEngineAndKeepsItsOptionsToIt) {
  EXPECT_EQ(ParseEngineKind("ida"), EngineKind::kIda);
  EXPECT_EQ(ToString(EngineKind::kIda), "ida");
  EXPECT_EQ(MakeEngine(EngineKind::kIda, PlantParams{})->name(), "ida");
  EngineOptions o;
  o.ida.rtol = 1e-6;
  EXPECT_EQ(Validate(EngineKind::kIda, o), std::nullopt);
  EXPECT_NE(Validate(EngineKind::kExact, o), std::nullopt);
  EXPECT_THROW(MakeEngine(EngineKind::kThesis, PlantParams{}, ListingInitialState(), o),
               std::invalid_argument);
  EXPECT_NE(Validate(EngineKind::kIda, EulerSubsteps(2)), std::nullopt);
}

}  // namespace
}  // namespace pmbc::model
