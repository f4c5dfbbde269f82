// The work-precision study's core (work_precision.hpp) and the short version of the study
// of benchmarks/RESULTS.md: Euler's observed order on the invariants and IDA's error falling
// with rtol, on the base-flow staircase and on a window of the step closed loop. Orders of
// accuracy only, never times.
#include "model/work_precision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/exact_mixer.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"

namespace pmbc::model {
namespace {

// The bounds on Euler's observed order (first order, dt 2e-4 to 2e-2 s).
constexpr double kOrderLow = 0.9;
constexpr double kOrderHigh = 1.1;

// A short staircase across equivalence (1.11 L/min): 4 levels of 10 s, 200 samples.
BaseFlowStaircase ShortStaircase() {
  BaseFlowStaircase s;
  s.levels_lpm = {1.05, 1.10, 1.12, 1.15};
  s.hold_s = 10.0;
  return s;
}

struct Inputs {
  std::vector<MixerInputs> inputs;
  PlantState initial;
};

Inputs StaircaseCase() {
  const BaseFlowStaircase s = ShortStaircase();
  return {StaircaseInputs(s), StaircaseInitialState(s, {})};
}

// 10 s of the exact engine's step closed loop (seed 747) from 414 s, where the effluent
// crosses the steep region after the 400 s upset, from the exact state at 414 s.
Inputs StepLoopWindow() {
  control::ClosedLoopOptions o;
  o.engine = EngineKind::kExact;
  QBasicRandom rng(747.0);
  std::vector<MixerInputs> all;
  control::RunClosedLoop(
      o, rng, [&all](const control::PassRecord& p) { all.push_back(control::MixerInputsOf(p)); });
  constexpr std::size_t kFirst = 2070, kCount = 50;  // 414 s / 0.2 s, 10 s
  const ReplayResult exact = Replay(std::span(all).first(kFirst), EngineKind::kExact, {});
  return {std::vector<MixerInputs>(all.begin() + kFirst, all.begin() + kFirst + kCount),
          exact.passes.back().state};
}

// Euler's observed order on the invariants above atol, and how many of the 8 were compared.
struct Order {
  double slope = 0.0;
  int compared = 0;
};

Order EulerOrder(const Inputs& c) {
  const ReplayResult exact = Replay(c.inputs, EngineKind::kExact, {}, c.initial);
  std::vector<double> dt, err;
  Order o;
  for (int n : {10, 100, 1000}) {  // dt 2e-2, 2e-3, 2e-4 s
    const ReplayResult r = Replay(c.inputs, EngineKind::kThesis, {}, c.initial, EulerSubsteps(n));
    const ReplayErrors e = CompareReplays(r.passes, exact.passes, 0.2);
    dt.push_back(0.2 / n);
    err.push_back(e.max_invariant_rel);
    o.compared = e.invariants_compared;
  }
  o.slope = LogLogSlope(dt, err);
  return o;
}

TEST(WorkPrecision, EulerInvariantErrorIsFirstOrderOnTheStaircase) {
  const Order o = EulerOrder(StaircaseCase());
  EXPECT_EQ(o.compared, 8);  // the staircase's influent carries salt throughout
  EXPECT_GE(o.slope, kOrderLow);
  EXPECT_LE(o.slope, kOrderHigh);
}

TEST(WorkPrecision, EulerInvariantErrorIsFirstOrderOnTheStepLoopWindow) {
  // The influent's salt is clipped to zero from 400 s: by 414 s both mixers' salt is washed
  // out below 1e-15 mol/L, under atol, and not compared; the order is that of the other 6.
  const Order o = EulerOrder(StepLoopWindow());
  EXPECT_EQ(o.compared, 6);
  EXPECT_GE(o.slope, kOrderLow);
  EXPECT_LE(o.slope, kOrderHigh);
}

// IDA's max effluent-pH error falls with rtol, with the pH in and out of the error test, by at
// least a factor 3 per two decades (docs/engines.md 5.4 measures 4 to 10 per decade); its
// invariants' error (above atol) by at least 5 per two decades: measured 7.2 to 100 with the
// pH's absolute weight (7.2: the staircase, pH in, rtol 1e-6 to 1e-8, where atol_ph 1e-8 takes
// over from rtol / ln 10 in the pH's weight). Compared on every invariant (the window's salt,
// below atol, included) it falls 0.7 from rtol 1e-4 to 1e-6 on the window (0.107 to 0.153), the
// flat error of issue 21, and the test fails.
TEST(WorkPrecision, IdaErrorFallsWithRtolWithThePhInAndOutOfTheErrorTest) {
  constexpr double kMinFallPerTwoDecades = 3.0;
  constexpr double kMinInvariantFallPerTwoDecades = 5.0;
  for (const Inputs& c : {StaircaseCase(), StepLoopWindow()}) {
    const ReplayResult exact = Replay(c.inputs, EngineKind::kExact, {}, c.initial);
    for (bool ph_in : {true, false}) {
      double previous = std::numeric_limits<double>::infinity();
      double previous_invariants = std::numeric_limits<double>::infinity();
      for (double rtol : {1e-4, 1e-6, 1e-8}) {
        EngineOptions o;
        o.ida.rtol = rtol;
        o.ida.ph_in_error_test = ph_in;
        const ReplayResult r = Replay(c.inputs, EngineKind::kIda, {}, c.initial, o);
        const ReplayErrors e = CompareReplays(r.passes, exact.passes, 0.2);
        EXPECT_LT(e.max_abs_ph[2] * kMinFallPerTwoDecades, previous)
            << "rtol " << rtol << (ph_in ? " pH in" : " pH out");
        EXPECT_GT(e.max_abs_ph[2], 0.0);
        previous = e.max_abs_ph[2];
        EXPECT_LT(e.max_invariant_rel * kMinInvariantFallPerTwoDecades, previous_invariants)
            << "rtol " << rtol << (ph_in ? " pH in" : " pH out");
        previous_invariants = e.max_invariant_rel;
      }
    }
  }
}

TEST(CompareReplays, IdenticalReplaysHaveNoErrorAndInfiniteDigits) {
  const Inputs c = StaircaseCase();
  const ReplayResult a = Replay(c.inputs, EngineKind::kExact, {}, c.initial);
  const ReplayErrors e = CompareReplays(a.passes, a.passes, 0.2);
  EXPECT_EQ(e.passes, c.inputs.size());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(e.max_abs_ph[k], 0.0);
    EXPECT_EQ(e.rms_ph[k], 0.0);
  }
  EXPECT_EQ(e.max_invariant_rel, 0.0);
  EXPECT_TRUE(std::isinf(e.final_invariant_digits));
}

TEST(CompareReplays, MeasuresAKnownOffset) {
  std::vector<ReplayPass> ref(4), run(4);
  for (std::size_t i = 0; i < 4; ++i) {
    ref[i].values.ph = {2.0, 4.0, 7.0};
    ref[i].state.mixers[0].composition = {
        .weak_acid = 0.05, .strong_acid = 0.01, .salt = 0.005, .base = 0.04};
    ref[i].state.mixers[1].composition = ref[i].state.mixers[0].composition;
    run[i] = ref[i];
  }
  run[1].values.ph[2] = 7.3;  // 0.3 at the second sample
  run[3].values.ph[2] = 6.9;  // 0.1 at the last
  run[3].state.mixers[1].composition.base = 0.04 * (1.0 + 1e-6);
  const ReplayErrors e = CompareReplays(run, ref, 0.2);
  EXPECT_NEAR(e.max_abs_ph[2], 0.3, 1e-12);
  EXPECT_NEAR(e.max_abs_ph_out_time_s, 0.4, 1e-12);
  EXPECT_NEAR(e.rms_ph[2], std::sqrt((0.09 + 0.01) / 4.0), 1e-12);
  EXPECT_NEAR(e.final_abs_ph[2], 0.1, 1e-12);
  EXPECT_NEAR(e.max_invariant_rel, 1e-6, 1e-15);
  EXPECT_NEAR(e.final_invariant_digits, 6.0, 1e-6);
  EXPECT_EQ(e.max_abs_ph[0], 0.0);
  EXPECT_THROW((void)CompareReplays({}, ref, 0.2), std::invalid_argument);
  EXPECT_THROW((void)CompareReplays(run, ref, 0.0), std::invalid_argument);
}

// The step window's case in miniature: mixer 2's salt washed out to 4e-16 mol/L, far below
// atol (1e-12), carries a 10 % relative error; the base a 1e-6 one. Above atol only the base
// counts (max error and scd); with atol 0 the salt sets both, as it did before issue 21.
TEST(CompareReplays, ComponentsThatStayAtOrBelowAtolAreNotCompared) {
  std::vector<ReplayPass> ref(3), run(3);
  for (std::size_t i = 0; i < 3; ++i) {
    ref[i].values.ph = {2.0, 4.0, 7.0};
    ref[i].state.mixers[0].composition = {
        .weak_acid = 0.05, .strong_acid = 0.01, .salt = 0.005, .base = 0.04};
    ref[i].state.mixers[1].composition = {
        .weak_acid = 0.04, .strong_acid = 0.008, .salt = 4e-16, .base = 0.05};
    run[i] = ref[i];
    run[i].state.mixers[1].composition.salt = 4e-16 * 1.1;
  }
  run[2].state.mixers[1].composition.base = 0.05 * (1.0 + 1e-6);
  const ReplayErrors e = CompareReplays(run, ref, 0.2);
  EXPECT_EQ(e.invariants_compared, 7);
  EXPECT_EQ(e.final_invariants_compared, 7);
  EXPECT_NEAR(e.max_invariant_rel, 1e-6, 1e-15);
  EXPECT_NEAR(e.final_invariant_rel, 1e-6, 1e-15);
  EXPECT_NEAR(e.final_invariant_digits, 6.0, 1e-6);
  const ReplayErrors all = CompareReplays(run, ref, 0.2, 0.0);
  EXPECT_EQ(all.invariants_compared, 8);
  EXPECT_NEAR(all.max_invariant_rel, 0.1, 1e-12);
  EXPECT_NEAR(all.final_invariant_digits, 1.0, 1e-9);
  // A negative atol is refused; with nothing above atol there is no scd (NaN).
  EXPECT_THROW((void)CompareReplays(run, ref, 0.2, -1.0), std::invalid_argument);
  const ReplayErrors none = CompareReplays(run, ref, 0.2, 1.0);
  EXPECT_EQ(none.invariants_compared, 0);
  EXPECT_EQ(none.max_invariant_rel, 0.0);
  EXPECT_TRUE(std::isnan(none.final_invariant_digits));
}

TEST(LogLogSlope, RecoversThePowerOfAnExactPowerLaw) {
  const std::vector<double> x = {1e-4, 1e-3, 1e-2, 0.1};
  std::vector<double> y;
  for (double v : x) y.push_back(3.0 * v * v);
  EXPECT_NEAR(LogLogSlope(x, y), 2.0, 1e-12);
  EXPECT_THROW((void)LogLogSlope(std::vector<double>{1.0}, std::vector<double>{1.0}),
               std::invalid_argument);
  EXPECT_THROW((void)LogLogSlope(std::vector<double>{1.0, 2.0}, std::vector<double>{1.0, 0.0}),
               std::invalid_argument);
  EXPECT_THROW((void)LogLogSlope(std::vector<double>{2.0, 2.0}, std::vector<double>{1.0, 3.0}),
               std::invalid_argument);
}

TEST(WorkAtError, InterpolatesLogWorkInLogErrorBetweenTheBracketingPoints) {
  const std::vector<WorkPoint> curve = {{1e-1, 1.0}, {1e-3, 100.0}, {1e-2, 10.0}, {1e-5, 1000.0}};
  const auto w = WorkAtError(curve, 1e-4);  // between (1e-3, 100) and (1e-5, 1000)
  ASSERT_TRUE(w.has_value());
  EXPECT_TRUE(w->bracketed);
  EXPECT_NEAR(w->cpu_s, std::sqrt(100.0 * 1000.0), 1e-9);
  const auto first = WorkAtError(curve, 0.5);
  ASSERT_TRUE(first.has_value());
  EXPECT_FALSE(first->bracketed);
  EXPECT_EQ(first->cpu_s, 1.0);
  EXPECT_FALSE(WorkAtError(curve, 1e-6).has_value());
}

// Above 2 tau the fastest mixer's Euler error grows; below it decays. BF 1.5 L/min: tau of
// mixer 2 = 60 * 0.02 / 3.5 s, the limit 0.6857 s.
TEST(EulerStabilityLimit, IsTwiceTheSmallestResidenceTimeAndSeparatesDecayFromGrowth) {
  BaseFlowStaircase s;
  s.levels_lpm = {1.5};
  const MixerInputs in = StaircaseInputs(s).front();
  const double limit = EulerStabilityLimit(in, {});
  EXPECT_NEAR(limit, 2.0 * 60.0 * 0.02 / 3.5, 1e-12);
  for (const double factor : {0.97, 1.03}) {
    PlantParams p;
    p.dt_s = factor * limit;
    PlantState euler = ListingInitialState(), exact = euler;
    double first = 0.0, last = 0.0;
    for (int i = 0; i < 400; ++i) {
      ThesisEulerStep(euler, in, p);
      ExactMixerStep(exact, in, p);
      const double d =
          std::abs(euler.mixers[1].composition.base - exact.mixers[1].composition.base);
      if (i == 10) first = d;
      last = d;
    }
    if (factor < 1.0) {
      EXPECT_LT(last, first) << "dt below the limit";
    } else {
      EXPECT_GT(last, 10.0 * first) << "dt above the limit";
    }
  }
}

TEST(BaseFlowStaircase, RejectsInputThatIsNoStaircase) {
  BaseFlowStaircase s;
  s.levels_lpm = {};
  EXPECT_THROW((void)StaircaseInputs(s), std::invalid_argument);
  s.levels_lpm = {1.0, -0.1};
  EXPECT_THROW((void)StaircaseInputs(s), std::invalid_argument);
  s.levels_lpm = {1.0};
  s.hold_s = 0.1;
  EXPECT_THROW((void)StaircaseInputs(s), std::invalid_argument);
  s.hold_s = 20.0;
  s.split = 1.5;
  EXPECT_THROW((void)StaircaseInputs(s), std::invalid_argument);
  s.split = 0.6;
  EXPECT_EQ(StaircaseInputs(s).size(), 100u);
}

}  // namespace
}  // namespace pmbc::model
