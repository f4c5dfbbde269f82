// The exact engine: the stable exponential convolutions, the semigroup property, the
// steady state, the cumulative balance of every engine, and the first-order convergence
// of the thesis engine's explicit Euler to it. [docs/engines.md]
#include "model/exact_engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "model/exact_mixer.hpp"
#include "model/mass_balance.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"
#include "model/thesis_engine.hpp"

namespace pmbc::model {
namespace {

// ---------------------------------------------------------------------------------------
// ExponentialConvolution

// The textbook formula for distinct rates, in long double (64-bit mantissa):
//   E = sum_i e^{-r_i t} / prod_{j != i} (r_j - r_i)
long double DistinctRatesReference(const std::vector<double>& r, double t) {
  long double sum = 0.0L;
  for (std::size_t i = 0; i < r.size(); ++i) {
    long double den = 1.0L;
    for (std::size_t j = 0; j < r.size(); ++j) {
      if (j != i) den *= static_cast<long double>(r[j]) - static_cast<long double>(r[i]);
    }
    sum += std::exp(-static_cast<long double>(r[i]) * t) / den;
  }
  return sum;
}

double Conv(const std::vector<double>& r, double t) { return ExponentialConvolution(r, t); }

TEST(ExponentialConvolution, MatchesTheDistinctRatesFormulaOnBothSidesOfTheSeriesThreshold) {
  // Rates at least 0.3/t apart, so the long double reference loses at most a factor
  // (1/0.3)^4 ~ 120 of its 5e-20 rounding; the series and the recursion lose a few bits.
  constexpr double kRelTol = 2e-15;
  const std::vector<std::vector<double>> cases = {{0.0, 0.5},
                                                  {2.2, 2.6},
                                                  {0.0, 2.2, 2.6},
                                                  {2.2, 2.6, 0.01},
                                                  {0.0, 2.2, 2.6, 4.0},
                                                  {0.0, 1.5, 3.0, 4.5, 6.0},
                                                  {1.0, 4.0, 9.0},
                                                  {0.0, 0.5, 0.99},
                                                  {0.0, 0.5, 1.01},
                                                  {0.0, 3.0, 10.0, 30.0},
                                                  {5.0, 7.0, 20.0, 50.0, 120.0}};
  for (const auto& r : cases) {
    for (double t : {0.2, 1.0, 2.0}) {
      // Skip combinations whose rates are closer than 0.3/t (reference inaccurate).
      std::vector<double> s = r;
      std::sort(s.begin(), s.end());
      bool spaced = true;
      for (std::size_t i = 1; i < s.size(); ++i) spaced = spaced && (s[i] - s[i - 1]) * t >= 0.3;
      if (!spaced) continue;
      const long double ref = DistinctRatesReference(r, t);
      const double got = Conv(r, t);
      EXPECT_LE(std::abs(static_cast<long double>(got) - ref) / ref, kRelTol)
          << "n = " << r.size() << ", t = " << t << ", first rate " << r[0];
    }
  }
}

TEST(ExponentialConvolution, EqualRatesGiveTheLimitTPowerOverFactorialTimesExp) {
  // E(a, ..., a) [n times] = t^(n-1) e^{-a t} / (n-1)!; a few units in the last place.
  constexpr double kRelTol = 1e-15;
  for (std::size_t n = 1; n <= kMaxConvolutionRates; ++n) {
    for (double a : {0.0, 0.01, 2.6, 15.0}) {
      for (double t : {0.2, 1.0}) {
        const std::vector<double> r(n, a);
        double expected = std::exp(-a * t);
        for (std::size_t k = 1; k < n; ++k) expected *= t / static_cast<double>(k);
        EXPECT_NEAR(Conv(r, t), expected, kRelTol * expected) << "n " << n << " a " << a;
      }
    }
  }
}

TEST(ExponentialConvolution, NearEqualRatesStayAccurateWhereTheNaiveFormulaCancels) {
  // E(a, a + d) = t e^{-a t} (1 - h/2 + h^2/6 - ...), h = d t. The naive
  // (e^{-a t} - e^{-b t}) / (b - a) loses about 16 + log10(h) digits.
  constexpr double kRelTol = 4e-16;
  const double t = 0.2, a = 2.2217;
  for (double d : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 1e-300}) {
    const double h = d * t;
    const double expected = t * std::exp(-a * t) * (1.0 - h / 2.0 + h * h / 6.0 - h * h * h / 24.0);
    EXPECT_NEAR(Conv({a, a + d}, t), expected, kRelTol * expected) << "d = " << d;
    // Three rates, two of them near-equal, and all three near-equal.
    const double e3 = Conv({0.0, a, a}, t);
    EXPECT_NEAR(Conv({0.0, a, a + d}, t), e3, 2.0 * d * t * e3 + kRelTol * e3) << "d = " << d;
    const double e3b = Conv({a, a, a}, t);
    EXPECT_NEAR(Conv({a, a + d, a + 2 * d}, t), e3b, 2.0 * d * t * e3b + kRelTol * e3b);
  }
}

TEST(ExponentialConvolution, RejectsBadArguments) {
  EXPECT_THROW(Conv({}, 0.2), std::invalid_argument);
  EXPECT_THROW(Conv(std::vector<double>(kMaxConvolutionRates + 1, 1.0), 0.2),
               std::invalid_argument);
  EXPECT_THROW(Conv({-1.0}, 0.2), std::invalid_argument);
  EXPECT_THROW(Conv({1.0}, -0.2), std::invalid_argument);
  EXPECT_THROW(Conv({NAN, 1.0}, 0.2), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The exact mixer step

MixerInputs TypicalInputs() {
  MixerInputs in;
  in.influent.composition = {.weak_acid = 0.03, .strong_acid = 0.01, .salt = 5e-5, .base = 0.0};
  in.influent.dg_cal_per_mol = 7000.0;
  in.influent.temperature_k = 305.0;
  in.influent.flow_lpm = 2.01;
  in.base_flow_1_lpm = 0.9 * 0.6;
  in.base_flow_2_lpm = 0.9 * 0.4;
  return in;
}

// A state far from the steady state of TypicalInputs, in every vessel.
PlantState FarState() {
  PlantState s = ListingInitialState();
  s.blender.composition = {.weak_acid = 0.01, .strong_acid = 0.0, .salt = 0.004, .base = 0.08};
  s.blender.temperature_k = 290.0;
  return s;
}

// Largest relative difference over the vessels' invariants and temperatures; values below
// `floor` count as `floor` (a concentration that decays to zero geometrically stops at the
// smallest subnormal, 5e-324, not at 0) [-].
double MaxRelDiff(const PlantState& a, const PlantState& b, bool blender, double floor = 1e-300) {
  double worst = 0.0;
  const std::array<const MixerState*, 3> va = {&a.mixers[0], &a.mixers[1], &a.blender};
  const std::array<const MixerState*, 3> vb = {&b.mixers[0], &b.mixers[1], &b.blender};
  for (std::size_t i = 0; i < (blender ? 3u : 2u); ++i) {
    const std::array<double, 5> x = {va[i]->composition.weak_acid,
                                     va[i]->composition.strong_acid,
                                     va[i]->composition.salt,
                                     va[i]->composition.base,
                                     va[i]->temperature_k};
    const std::array<double, 5> y = {vb[i]->composition.weak_acid,
                                     vb[i]->composition.strong_acid,
                                     vb[i]->composition.salt,
                                     vb[i]->composition.base,
                                     vb[i]->temperature_k};
    for (std::size_t k = 0; k < 5; ++k) {
      const double scale = std::max({std::abs(x[k]), std::abs(y[k]), floor});
      worst = std::max(worst, std::abs(x[k] - y[k]) / scale);
    }
  }
  return worst;
}

struct FlowCase {
  const char* name;
  double bf1, bf2;
};

// Typical split flows; BF2 = 0 (equal residence times: split 1); zero base flow (equal);
// BF2 tiny (near-equal residence times).
constexpr FlowCase kFlowCases[] = {{"split 0.6", 0.54, 0.36},
                                   {"BF2 = 0", 0.9, 0.0},
                                   {"no base", 0.0, 0.0},
                                   {"BF2 = 1e-9", 0.9, 1e-9},
                                   {"BF1 = 0", 0.0, 0.9}};

TEST(ExactMixerStep, TwoTenthSecondStepsEqualOneFifthSecondStep) {
  // Rounding only: each coefficient and each sum of positive terms is good to a few units
  // in the last place (1e-14 is 45 ulp).
  constexpr double kRelTol = 1e-14;
  for (bool blender : {false, true}) {
    for (const FlowCase& f : kFlowCases) {
      MixerInputs in = TypicalInputs();
      in.base_flow_1_lpm = f.bf1;
      in.base_flow_2_lpm = f.bf2;
      PlantParams p;
      p.blender = blender;
      PlantState one = FarState();
      ExactMixerStep(one, in, p);
      PlantParams half = p;
      half.dt_s = 0.1;
      PlantState two = FarState();
      ExactMixerStep(two, in, half);
      ExactMixerStep(two, in, half);
      EXPECT_LE(MaxRelDiff(one, two, blender), kRelTol) << f.name << ", blender " << blender;
    }
  }
}

TEST(ExactMixerStep, ConvergesToTheSteadyStateTheMassBalancePredicts) {
  // 60 of the slowest vessel's residence times: the transient is e^-60 (1e-26) of the
  // initial offset; what is left is rounding. A vessel of residence time tau remembers the
  // rounding of about tau/dt passes (its per-pass factor is e^{-dt/tau}), so the tolerance
  // is a few eps times (1 + tau/dt): 1e-14 for the mixers, 3e-12 with the blender
  // (measured 1.6e-13). Concentrations whose steady state is 0 are compared against
  // 1e-12 mol/L (far below every steady state that is not 0, 5e-5 mol/L of salt).
  constexpr double kEps = 2.220446049250313e-16;
  constexpr double kUlpsPerPassRemembered = 16.0;
  constexpr double kResidenceTimes = 60.0;
  constexpr double kZeroFloor = 1e-12;  // [mol/L]
  for (bool blender : {false, true}) {
    for (const FlowCase& f : kFlowCases) {
      MixerInputs in = TypicalInputs();
      in.base_flow_1_lpm = f.bf1;
      in.base_flow_2_lpm = f.bf2;
      PlantParams p;
      p.blender = blender;
      const double tau_s =
          60.0 * (blender ? p.blender_volume_l : p.mixer_volume_l) / (in.influent.flow_lpm + f.bf1);
      const double rel_tol = kUlpsPerPassRemembered * kEps * (1.0 + tau_s / p.dt_s);
      const int passes = static_cast<int>(std::ceil(kResidenceTimes * tau_s / p.dt_s));
      PlantState s = FarState();
      for (int i = 0; i < passes; ++i) ExactMixerStep(s, in, p);
      const PlantState expected = SteadyState(in, p);
      EXPECT_LE(MaxRelDiff(s, expected, blender, kZeroFloor), rel_tol)
          << f.name << ", blender " << blender;
      // And the steady state is a fixed point of one step, to a few units in the last place.
      constexpr double kFixedPointRelTol = 8.0 * kEps;
      PlantState fixed = expected;
      ExactMixerStep(fixed, in, p);
      EXPECT_LE(MaxRelDiff(fixed, expected, blender), kFixedPointRelTol)
          << f.name << ", blender " << blender;
    }
  }
}

TEST(ExactMixerStep, ZeroFlowLeavesTheMixersAsTheyAre) {
  MixerInputs in = TypicalInputs();
  in.influent.flow_lpm = 0.0;
  in.base_flow_1_lpm = 0.0;
  in.base_flow_2_lpm = 0.0;
  PlantParams p;
  p.blender = true;
  PlantState s = FarState();
  ExactMixerStep(s, in, p);
  EXPECT_EQ(MaxRelDiff(s, FarState(), true), 0.0);
}

TEST(ExactMixerStep, RejectsNegativeFlows) {
  MixerInputs in = TypicalInputs();
  in.base_flow_2_lpm = -0.1;
  PlantState s = FarState();
  EXPECT_THROW(ExactMixerStep(s, in, PlantParams{}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Recorded-like inputs: 1800 s of piecewise-constant inputs that move every pass as a
// closed loop's do (flow noise, a base flow that changes at every control instant, the
// step upsets at 400 s and 1200 s, a drifting temperature), with passes of zero base flow
// and of split 1 (equal residence times) mixed in. Deterministic (PCG64, seed 1).
std::vector<MixerInputs> SyntheticInputs(int passes = 8999) {
  Pcg64Random rng(1);
  std::vector<MixerInputs> v;
  v.reserve(static_cast<std::size_t>(passes));
  double bf = 1.11, temp = 298.0;
  for (int i = 0; i < passes; ++i) {
    const double time = 0.2 * i;
    MixerInputs in;
    const int phase = time < 400.0 ? 0 : (time < 1200.0 ? 1 : 2);
    constexpr double kWa[] = {0.05, 0.03, 0.06}, kSa[] = {0.0055, 0.01, 0.004},
                     kSalt[] = {0.005, 0.00005, 0.002}, kDg[] = {5000.0, 7000.0, 6000.0};
    in.influent.composition = {.weak_acid = kWa[phase] * (1.0 + 0.01 * (rng.Uniform() - 0.5)),
                               .strong_acid = kSa[phase],
                               .salt = kSalt[phase],
                               .base = 0.0};
    in.influent.dg_cal_per_mol = kDg[phase] + 20.0 * (rng.Uniform() - 0.5);
    temp += 0.02 * (rng.Uniform() - 0.5);
    in.influent.temperature_k = temp;
    in.influent.flow_lpm = 2.0 + 0.002 * (rng.Uniform() - 0.5);
    if (i % 5 == 0) bf = std::clamp(bf + 0.2 * (rng.Uniform() - 0.5), 0.0, 1.5);
    double split = 0.6;
    if (i % 97 == 3) split = 1.0;
    const double bf_pass = (i % 89 == 7) ? 0.0 : bf;
    in.base_flow_1_lpm = bf_pass * split;
    in.base_flow_2_lpm = bf_pass * (1.0 - split);
    v.push_back(in);
  }
  return v;
}

// ---------------------------------------------------------------------------------------
// The cumulative balance

MixerState Outlet(const PlantState& s, const PlantParams& p) {
  return p.blender ? s.blender : s.mixers[1];
}

TEST(PlantBalance, ClosesToRoundingForTheExactEngineWithExactOutflowIntegrals) {
  // Each pass's in, out and accumulation are exact up to rounding of a few ulp; over 8999
  // passes the sums random-walk to about sqrt(8999) x 4 eps = 1e-13 of the throughput at worst.
  // Measured: below 2e-15 on these inputs, 1.2e-14 on the recorded step run
  // (docs/engines.md). A lost term (a wrong coupling, a missing integral) is 1e-3 or more.
  constexpr double kRelTol = 1e-13;
  const std::vector<MixerInputs> inputs = SyntheticInputs();
  for (bool blender : {false, true}) {
    PlantParams p;
    p.blender = blender;
    ExactEngine engine(p);
    PlantBalance b;
    for (const MixerInputs& in : inputs) {
      const PlantState before = engine.state();
      const MixerState outlet = Outlet(ExactIntervalIntegral(before, in, p), p);
      (void)engine.Step(in);
      AddPass(b, in, p, before, engine.state(), outlet);
    }
    for (std::size_t q = 0; q < kConservedCount; ++q) {
      const auto c = static_cast<Conserved>(q);
      EXPECT_LE(std::abs(b.Residual(c)), kRelTol * b.Scale(c))
          << "quantity " << q << ", blender " << blender;
    }
  }
}

TEST(PlantBalance, ThesisEulerLosesOnlyItsInterVesselTransferTerm) {
  // One Euler pass removes F1 c1(old) dt/60 from mixer 1 but adds F1 c1(new) dt/60 to
  // mixer 2 (DataGen updates mixer 1 first): the plant-wide residual of a pass is
  //   -dt/60 [F1 (c1_new - c1_old) + (blender) F (c2_new - c2_old)],
  // with the outflow as the step removes it, dt c_outlet(old). Checked to rounding.
  constexpr double kRelTol = 1e-13;  // as the exact engine's balance: sums of 8999 roundings
  const std::vector<MixerInputs> inputs = SyntheticInputs();
  for (bool blender : {false, true}) {
    PlantParams p;
    p.blender = blender;
    ThesisEngine engine(p);
    PlantBalance b;
    std::array<double, kConservedCount> predicted{};
    for (const MixerInputs& in : inputs) {
      const PlantState before = engine.state();
      MixerState outlet = Outlet(before, p);
      outlet.composition.weak_acid *= p.dt_s;
      outlet.composition.strong_acid *= p.dt_s;
      outlet.composition.salt *= p.dt_s;
      outlet.composition.base *= p.dt_s;
      outlet.temperature_k *= p.dt_s;
      (void)engine.Step(in);
      const PlantState& after = engine.state();
      AddPass(b, in, p, before, after, outlet);
      const double f1 = (in.influent.flow_lpm + in.base_flow_1_lpm) * p.dt_s / 60.0;
      const double f =
          (in.influent.flow_lpm + in.base_flow_1_lpm + in.base_flow_2_lpm) * p.dt_s / 60.0;
      auto add = [&](std::size_t q, double m1b, double m1a, double m2b, double m2a) {
        predicted[q] -= f1 * (m1b - m1a) + (blender ? f * (m2b - m2a) : 0.0);
      };
      const Composition& a1 = before.mixers[0].composition;
      const Composition& b1 = after.mixers[0].composition;
      const Composition& a2 = before.mixers[1].composition;
      const Composition& b2 = after.mixers[1].composition;
      add(0, b1.weak_acid, a1.weak_acid, b2.weak_acid, a2.weak_acid);
      add(1, b1.strong_acid, a1.strong_acid, b2.strong_acid, a2.strong_acid);
      add(2, b1.salt, a1.salt, b2.salt, a2.salt);
      add(3, b1.base, a1.base, b2.base, a2.base);
      add(4,
          after.mixers[0].temperature_k,
          before.mixers[0].temperature_k,
          after.mixers[1].temperature_k,
          before.mixers[1].temperature_k);
    }
    for (std::size_t q = 0; q < kConservedCount; ++q) {
      const auto c = static_cast<Conserved>(q);
      EXPECT_LE(std::abs(b.Residual(c) - predicted[q]), kRelTol * b.Scale(c))
          << "quantity " << q << ", blender " << blender;
    }
    // And the transfer term is not zero: the scheme is not conservative at finite dt.
    EXPECT_GT(std::abs(predicted[0]), 1e3 * kRelTol * b.Scale(Conserved::kWeakAcid));
  }
}

// ---------------------------------------------------------------------------------------
// Convergence of the thesis engine's Euler, substepped, to the exact engine

// Largest difference over every pass, both mixers and the four invariants, each divided
// by the largest magnitude of that invariant in the exact run [-].
double MaxInvariantError(const ReplayResult& euler, const ReplayResult& exact) {
  std::array<double, 4> scale{};
  for (const ReplayPass& r : exact.passes) {
    for (const MixerState& m : r.state.mixers) {
      const Composition& c = m.composition;
      scale = {std::max(scale[0], c.weak_acid),
               std::max(scale[1], c.strong_acid),
               std::max(scale[2], c.salt),
               std::max(scale[3], c.base)};
    }
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < exact.passes.size(); ++i) {
    for (std::size_t m = 0; m < 2; ++m) {
      const Composition& a = euler.passes[i].state.mixers[m].composition;
      const Composition& b = exact.passes[i].state.mixers[m].composition;
      worst = std::max({worst,
                        std::abs(a.weak_acid - b.weak_acid) / scale[0],
                        std::abs(a.strong_acid - b.strong_acid) / scale[1],
                        std::abs(a.salt - b.salt) / scale[2],
                        std::abs(a.base - b.base) / scale[3]});
    }
  }
  return worst;
}

TEST(ThesisEngine, EulerSubstepsConvergeToTheExactEngineAtFirstOrder) {
  // Step dt = 0.2 s / n with n = 10, 100, 1000 (2e-2 to 2e-4 s): first order means each
  // tenfold refinement divides the error by 10. The band [8, 12] allows the O(dt^2) term,
  // which at dt = 2e-2 s (dt k2 = 0.05) is a few per cent of the first.
  constexpr double kMinRatio = 8.0, kMaxRatio = 12.0;
  const std::vector<MixerInputs> inputs = SyntheticInputs();
  const PlantParams p;
  const ReplayResult exact = Replay(inputs, EngineKind::kExact, p);
  std::array<double, 3> err{};
  const std::array<int, 3> substeps = {10, 100, 1000};
  for (std::size_t k = 0; k < substeps.size(); ++k) {
    const ReplayResult euler =
        Replay(inputs, EngineKind::kThesis, p, ListingInitialState(), EulerSubsteps(substeps[k]));
    err[k] = MaxInvariantError(euler, exact);
  }
  for (std::size_t k = 0; k + 1 < err.size(); ++k) {
    const double ratio = err[k] / err[k + 1];
    EXPECT_GE(ratio, kMinRatio) << "n " << substeps[k] << " -> " << substeps[k + 1] << ": errors "
                                << err[k] << ", " << err[k + 1];
    EXPECT_LE(ratio, kMaxRatio) << "n " << substeps[k] << " -> " << substeps[k + 1] << ": errors "
                                << err[k] << ", " << err[k + 1];
  }
}

TEST(ThesisEngine, OneSubstepIsTheListingsDataGenBitForBit) {
  const std::vector<MixerInputs> inputs = SyntheticInputs(500);
  ThesisEngine plain(PlantParams{});
  ThesisEngine one(PlantParams{}, ListingInitialState(), 1);
  for (const MixerInputs& in : inputs) {
    const PointValues a = plain.Step(in);
    const PointValues b = one.Step(in);
    ASSERT_EQ(a.ph, b.ph);
  }
  EXPECT_THROW(ThesisEngine(PlantParams{}, ListingInitialState(), 0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The engine

TEST(ExactEngine, PhAtEachPointIsTheRobustEquilibriumOfItsState) {
  PlantParams p;
  p.blender = true;
  ExactEngine engine(p);
  const MixerInputs in = TypicalInputs();
  for (int i = 0; i < 50; ++i) {
    const PointValues v = engine.Step(in);
    const PlantState& s = engine.state();
    const double g = in.influent.dg_cal_per_mol;
    // The warm start changes at most the last bits of the converged pH.
    EXPECT_NEAR(
        v.ph[1], SolveSpeciation(s.mixers[0].composition, g, s.mixers[0].temperature_k).ph, 1e-12);
    EXPECT_NEAR(
        v.ph[2], SolveSpeciation(s.mixers[1].composition, g, s.mixers[1].temperature_k).ph, 1e-12);
    EXPECT_NEAR(
        v.ph_blend, SolveSpeciation(s.blender.composition, g, s.blender.temperature_k).ph, 1e-12);
    EXPECT_EQ(v.temperature_k[0], in.influent.temperature_k);
  }
  EXPECT_EQ(engine.stats().steps, 50);
  EXPECT_GT(engine.stats().speciation_iterations, 0);
  EXPECT_EQ(engine.stats().not_converged, 0);
}

TEST(PlantEngine, ParsesAndMakesTheExactEngine) {
  EXPECT_EQ(ParseEngineKind("exact"), EngineKind::kExact);
  EXPECT_EQ(ToString(EngineKind::kExact), "exact");
  EXPECT_EQ(MakeEngine(EngineKind::kExact, PlantParams{})->name(), "exact");
  EXPECT_THROW(ParseEngineKind("idas"), std::invalid_argument);
  EXPECT_THROW(
      MakeEngine(EngineKind::kExact, PlantParams{}, ListingInitialState(), EulerSubsteps(10)),
      std::invalid_argument);
}

}  // namespace
}  // namespace pmbc::model
