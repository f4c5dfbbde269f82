// Tests of the robust speciation SolveSpeciation / SolveSpeciationK against an independent
// extended-precision evaluation. [W89 Eqs 3.4.1-3.4.3, 4.2.1-4.2.2; SPEC 1.1]
#include "model/equilibrium.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/units.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {
namespace {

// The reference needs more digits than double; x87 long double (64-bit mantissa) or IEEE quad.
static_assert(std::numeric_limits<long double>::digits >= 64,
              "the reference speciation needs long double wider than double");

// ---------------------------------------------------------------------------------------------
// Independent reference, in long double.
//
// From f1 = 0 with h = alpha + x + delta:  Ka (beta - x) = h (x + gamma), so the total weak
// anion is  [W-] = x + gamma = Ka (beta + gamma) / (Ka + h).
// From f2 = 0:  Kw = h (delta + eps), so  [OH-] = delta + eps = Kw / h.
// Substituting x = [W-] - gamma and delta = [OH-] - eps into h = alpha + x + delta gives the
// charge balance of the ions
//   G(h) = h + gamma + eps - alpha - Kw/h - Ka (beta + gamma) / (Ka + h) = 0
//   ( [H+] + [M+] + [B+] = [S-] + [OH-] + [W-] ),
// which increases with h; it is bisected in pH = -log10 h until the bracket stops shrinking.
// ---------------------------------------------------------------------------------------------

//! Ka [mol/L] in long double from the same formula as DissociationConstant. [W89 Eq. 4.2.1]
long double KaLong(double dg_cal_per_mol, double temperature_k) {
  constexpr long double kRLong = 1.987L;  // cal/(mol K), PMBC.BAS r = 1.987D0
  return std::exp(-static_cast<long double>(dg_cal_per_mol) /
                  (kRLong * static_cast<long double>(temperature_k)));
}

//! Kw [(mol/L)^2] in long double from the same formula as WaterIonProduct. [W89 App. A]
long double KwLong(double temperature_k) {
  constexpr long double kC1 = 38.42818L;
  constexpr long double kC2 = -0.1305219L;
  constexpr long double kC3 = 0.00016287L;
  const long double t = temperature_k;
  return std::pow(10.0L, -(kC1 + kC2 * t + kC3 * t * t));
}

long double IonChargeBalance(const Composition& c, long double ka, long double kw, long double h) {
  const long double alpha = c.strong_acid;
  const long double beta = c.weak_acid;
  const long double gamma = c.salt;
  const long double eps = c.base;
  const long double cations = h + gamma + eps;
  const long double anions = alpha + kw / h + ka * (beta + gamma) / (ka + h);
  return cations - anions;
}

//! Reference pH [-] by bisection in pH of the ion charge balance, in long double.
long double ReferencePh(const Composition& c, long double ka, long double kw) {
  long double p_acid = -3.0L;  // h = 1000 mol/L: G > 0 for any composition drawn here
  long double p_base = 20.0L;  // h = 1e-20 mol/L: Kw/h >= 1e5 mol/L, G < 0
  for (int i = 0; i < 200; ++i) {
    const long double mid = 0.5L * (p_acid + p_base);
    if (mid <= p_acid || mid >= p_base) break;  // the bracket no longer shrinks
    const long double g = IonChargeBalance(c, ka, kw, std::pow(10.0L, -mid));
    if (g > 0.0L) {
      p_acid = mid;
    } else {
      p_base = mid;
    }
  }
  return 0.5L * (p_acid + p_base);
}

// ---------------------------------------------------------------------------------------------
// Deterministic random compositions.
// ---------------------------------------------------------------------------------------------

//! Uniform on [0, 1) from the top 53 bits of mt19937_64, whose output sequence the standard
//! fixes (std::uniform_real_distribution's mapping is implementation-defined).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double UniformIn(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}

double LogUniformIn(std::mt19937_64& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, Uniform01(rng));
}

struct Case {
  Composition c;
  double dg_cal_per_mol = 0.0;
  double temperature_k = 0.0;
  double target_ph = 0.0;
};

//! A composition whose pH is `target_ph`: acids and salt log-uniform on [1e-6, 0.2] mol/L,
//! T uniform on 273-333 K, dG uniform on 3000-9000 cal/mol, and the base the charge balance
//! needs at the target. Draws are repeated until that base is non-negative (the acids alone
//! must not already be above the target pH), so the target pH is uniform.
Case DrawCase(std::mt19937_64& rng, double target_ph) {
  constexpr double kConcMin = 1e-6;  // mol/L
  constexpr double kConcMax = 0.2;   // mol/L
  for (;;) {
    Case k;
    k.target_ph = target_ph;
    k.c.weak_acid = LogUniformIn(rng, kConcMin, kConcMax);
    k.c.strong_acid = LogUniformIn(rng, kConcMin, kConcMax);
    k.c.salt = LogUniformIn(rng, kConcMin, kConcMax);
    k.temperature_k = UniformIn(rng, 273.0, 333.0);
    k.dg_cal_per_mol = UniformIn(rng, 3000.0, 9000.0);
    const double ka = DissociationConstant(k.dg_cal_per_mol, k.temperature_k);
    const double kw = WaterIonProduct(k.temperature_k);
    const double h = std::pow(10.0, -target_ph);
    // h + eps = alpha + Kw/h + x(h),  x(h) = (Ka beta - h gamma) / (Ka + h)
    const double x = (ka * k.c.weak_acid - h * k.c.salt) / (ka + h);
    const double eps = k.c.strong_acid + kw / h + x - h;
    if (eps >= 0.0) {
      k.c.base = eps;
      return k;
    }
  }
}

std::vector<Case> RandomCases(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Case> cases;
  cases.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) cases.push_back(DrawCase(rng, UniformIn(rng, 1.0, 13.0)));
  return cases;
}

constexpr int kNumRandomCases = 20000;
constexpr std::uint64_t kSeed = 20240611;

// The pH of the double-precision solver can be no better than the conditioning of the charge
// balance in double: rounding of F, ~u (alpha + eps) <= 5e-17 mol/L (u = 1.1e-16, alpha and
// eps <= 0.2 here), against dF/dpH >= ln(10) 2 sqrt(Kw) ~ 1.6e-7 mol/L (unbuffered
// neutrality at 273 K) gives at worst ~3e-10 pH.
constexpr double kPhTol = 1e-9;  // SPEC: the robust solver within 1e-9 pH of a reference
// Sharper: the error attainable in double is one ulp of the pH plus the rounding error of F,
// u * (the sum of its terms' magnitudes), carried to pH by dF/dpH. A solver that stops a
// few ulps short or drifts on rounding noise misses it by an order of magnitude (the
// skeleton's solver reached 27x); 4x leaves room for the noise-floor stop at 4 u.
constexpr double kAttainableFactor = 4.0;
// f1, f2 evaluated from the returned (x, delta): their terms are products of numbers each
// carrying a rounding error of ~1 ulp; a few hundred ulps of the largest term is "tiny".
// (Before the solver formed delta as h - alpha - x in base, Kw/h - eps cancelled two numbers
// of ~0.1 into a delta of ~1e-5 and left f1, f2 at up to 7e-11 of their terms.)
constexpr double kResidualRelTol = 1e-13;

// ---------------------------------------------------------------------------------------------

TEST(Speciation, MatchesExtendedPrecisionReferenceAtRandomCompositions) {
  const std::vector<Case> cases = RandomCases(kNumRandomCases, kSeed);
  double worst = 0.0;
  double worst_attainable_ratio = 0.0;
  Case worst_case;
  std::vector<int> per_unit(13, 0);
  for (const Case& k : cases) {
    const SpeciationResult r = SolveSpeciation(k.c, k.dg_cal_per_mol, k.temperature_k);
    const long double ref =
        ReferencePh(k.c, KaLong(k.dg_cal_per_mol, k.temperature_k), KwLong(k.temperature_k));
    const double err = std::abs(static_cast<double>(static_cast<long double>(r.ph) - ref));
    ASSERT_EQ(r.status, SpeciationStatus::kConverged);
    ASSERT_LE(err, kPhTol) << "beta " << k.c.weak_acid << " alpha " << k.c.strong_acid << " gamma "
                           << k.c.salt << " eps " << k.c.base << " dG " << k.dg_cal_per_mol << " T "
                           << k.temperature_k << ": pH " << r.ph << " vs "
                           << static_cast<double>(ref);
    const double ka = DissociationConstant(k.dg_cal_per_mol, k.temperature_k);
    const double kw = WaterIonProduct(k.temperature_k);
    const double h = r.hydrogen;
    const double f_terms =
        h + k.c.base + k.c.strong_acid + kw / h + (ka * k.c.weak_acid + h * k.c.salt) / (ka + h);
    const double dfdph = kLn10 * h * ChargeBalanceSlope(k.c, ka, kw, h);
    const double attainable = (std::nextafter(r.ph, 100.0) - r.ph) +
                              std::numeric_limits<double>::epsilon() * f_terms / dfdph;
    // Against the reference for the very Ka and Kw the solver was given (the long double
    // ones differ in their last bits, which is input rounding, not solver error).
    const double err_same_k =
        std::abs(static_cast<double>(static_cast<long double>(r.ph) - ReferencePh(k.c, ka, kw)));
    EXPECT_LE(err_same_k, kAttainableFactor * attainable) << "pH " << r.ph;
    worst_attainable_ratio = std::max(worst_attainable_ratio, err_same_k / attainable);
    ++per_unit[static_cast<std::size_t>(std::clamp(static_cast<int>(ref), 0, 12))];
    if (err > worst) {
      worst = err;
      worst_case = k;
    }
  }
  // The draws must really span pH 1-13.
  for (int unit = 1; unit <= 12; ++unit) {
    EXPECT_GT(per_unit[static_cast<std::size_t>(unit)], kNumRandomCases / 24)
        << "too few cases with pH in [" << unit << ", " << unit + 1 << ")";
  }
  std::ostringstream os;
  os << "worst |pH - reference| = " << worst << " over " << cases.size() << " compositions, at pH "
     << worst_case.target_ph << " (beta " << worst_case.c.weak_acid << ", alpha "
     << worst_case.c.strong_acid << ", gamma " << worst_case.c.salt << ", eps " << worst_case.c.base
     << ", dG " << worst_case.dg_cal_per_mol << ", T " << worst_case.temperature_k
     << "); worst error / attainable " << worst_attainable_ratio;
  std::cout << "[Speciation] " << os.str() << "\n";
  RecordProperty("worst_ph_error", os.str());
}

TEST(Speciation, ResidualsOfF1AndF2AreTinyRelativeToTheirTerms) {
  const std::vector<Case> cases = RandomCases(kNumRandomCases, kSeed + 1);
  double worst1 = 0.0;
  double worst2 = 0.0;
  for (const Case& k : cases) {
    const double ka = DissociationConstant(k.dg_cal_per_mol, k.temperature_k);
    const double kw = WaterIonProduct(k.temperature_k);
    const SpeciationResult r = SolveSpeciationK(k.c, ka, kw);
    ASSERT_EQ(r.status, SpeciationStatus::kConverged) << "pH " << k.target_ph;
    ASSERT_GT(r.hydrogen, 0.0);
    ASSERT_TRUE(std::isfinite(r.x) && std::isfinite(r.delta));
    // [H+] = 10^-pH, as the solver forms it.
    constexpr double kHydrogenRelTol = 4e-16;  // a couple of ulps of pow
    EXPECT_NEAR(r.hydrogen / std::pow(10.0, -r.ph), 1.0, kHydrogenRelTol);
    // Evaluate f1, f2 in long double from the returned doubles, so that only the solver's
    // own error shows.   [SPEC 1.1]
    const long double alpha = k.c.strong_acid;
    const long double beta = k.c.weak_acid;
    const long double gamma = k.c.salt;
    const long double eps = k.c.base;
    const long double x = r.x;
    const long double del = r.delta;
    const long double kal = ka;
    const long double kwl = kw;
    const long double hp = alpha + x + del;
    const long double f1 = kal * (beta - x) - hp * (x + gamma);
    const long double f2 = kwl - hp * (del + eps);
    // The scale of each equation: the sum of the magnitudes of its expanded terms.
    const long double habs = std::abs(alpha) + std::abs(x) + std::abs(del);
    const long double s1 = kal * beta + kal * std::abs(x) + habs * (std::abs(x) + gamma);
    const long double s2 = kwl + habs * (std::abs(del) + eps);
    const double rel1 = static_cast<double>(std::abs(f1) / s1);
    const double rel2 = static_cast<double>(std::abs(f2) / s2);
    EXPECT_LE(rel1, kResidualRelTol) << "pH " << r.ph;
    EXPECT_LE(rel2, kResidualRelTol) << "pH " << r.ph;
    worst1 = std::max(worst1, rel1);
    worst2 = std::max(worst2, rel2);
    // The weak acid dissociated cannot exceed what there is, nor the salt's anion be
    // protonated beyond the salt: -gamma <= x <= beta.
    constexpr double kBoundSlack = 1e-15;  // relative rounding of x(h)
    EXPECT_LE(r.x, k.c.weak_acid * (1.0 + kBoundSlack));
    EXPECT_GE(r.x, -k.c.salt * (1.0 + kBoundSlack));
  }
  std::cout << "[Speciation] worst relative residual f1 " << worst1 << ", f2 " << worst2 << "\n";
}

TEST(Speciation, ConvergesFromPh1ToPh13) {
  // Strong acid 0.1 mol/L titrated with strong base to every pH from 1 to 13 in steps of
  // 0.25, with and without a weak acid buffer, at both ends of the fit range, from no
  // guess and from guesses at the far ends of the pH scale.
  constexpr int kIterationCap = 100;  // bisection alone needs ~60 steps over pH -1..16
  for (double t : {273.0, 298.0, 333.0}) {
    for (double beta : {0.0, 0.05}) {
      const double ka = DissociationConstant(5000.0, t);
      const double kw = WaterIonProduct(t);
      for (double p = 1.0; p <= 13.0 + 1e-9; p += 0.25) {
        const double h = std::pow(10.0, -p);
        Composition c{.weak_acid = beta, .strong_acid = 0.1, .salt = 0.0, .base = 0.0};
        c.base = c.strong_acid + kw / h + ka * beta / (ka + h) - h;
        if (c.base < 0.0) continue;  // the buffered acid cannot reach pH 1 without more acid
        const double ref = static_cast<double>(ReferencePh(c, ka, kw));
        for (double guess : {std::nan(""), -5.0, 0.0, 1.0, 7.0, 13.0, 14.5, 30.0}) {
          const SpeciationResult r = SolveSpeciationK(c, ka, kw, {.ph_guess = guess});
          EXPECT_EQ(r.status, SpeciationStatus::kConverged)
              << "T " << t << " pH " << p << " guess " << guess;
          EXPECT_NEAR(r.ph, ref, kPhTol) << "T " << t << " pH " << p << " guess " << guess;
          EXPECT_LT(r.iterations, kIterationCap);
          EXPECT_GT(r.hydrogen, 0.0);
        }
      }
    }
  }
}

TEST(Speciation, ConvergesForPureWaterAndForExtremeCompositions) {
  const double kw = WaterIonProduct(298.0);
  const double ka = DissociationConstant(5000.0, 298.0);
  constexpr double kNeutralTol = 1e-12;  // pH 7 of pure water, rounding only
  const SpeciationResult water = SolveSpeciationK({}, ka, kw);
  EXPECT_EQ(water.status, SpeciationStatus::kConverged);
  EXPECT_NEAR(water.ph, 0.5 * Pkw(298.0), kNeutralTol);
  // 1 M strong acid, 1 M strong base excess, and Ka = 0 (no weak acid dissociation).
  for (const Composition& c : {Composition{.strong_acid = 1.0},
                               Composition{.base = 1.0},
                               Composition{.weak_acid = 0.2, .salt = 0.2}}) {
    for (double k : {0.0, ka, 1.0}) {
      const SpeciationResult r = SolveSpeciationK(c, k, kw);
      EXPECT_EQ(r.status, SpeciationStatus::kConverged);
      EXPECT_NEAR(r.ph, static_cast<double>(ReferencePh(c, k, kw)), kPhTol);
    }
  }
}

TEST(Speciation, StopsAtTheRoundingFloorOfAnUnbufferedMixture) {
  // Found by the random test: strong acid almost exactly neutralised (pH 7.39), buffers of
  // 5e-6 mol/L. F evaluated in double stays at +1.6e-20 (rounding) while dF/dpH ~ 1.7e-7, so
  // a Newton step of ~1e-13 pH, above the 1e-14 tolerance, was taken again and again: p
  // drifted until the 200-iteration cap (kMaxIterations).
  const Composition c{.weak_acid = 0x1.6e9f075b281b9p-18,
                      .strong_acid = 0x1.fceed02e99acp-5,
                      .salt = 0x1.4665070b9442p-18,
                      .base = 0x1.fcfa42c509aa9p-5};
  const double ka = 0x1.070b063873c03p-9;
  const double kw = 0x1.b0708677f3a34p-50;
  constexpr int kIterationCap = 30;  // the random test's worst is 20
  const SpeciationResult r = SolveSpeciationK(c, ka, kw);
  EXPECT_EQ(r.status, SpeciationStatus::kConverged);
  EXPECT_LT(r.iterations, kIterationCap);
  EXPECT_NEAR(r.ph, static_cast<double>(ReferencePh(c, ka, kw)), kPhTol);
}

TEST(Speciation, AppliesTheLastNewtonStepInsteadOfBisecting) {
  // Found by the random test: at pH 11.73 Newton reached the root in 6 steps, but its last
  // (sub-ulp) step fell on the bracket's end, was replaced by a bisection, and 19 more
  // bisections ended 3 ulps away from the root.
  const Composition c{
      .weak_acid = 9.8475e-05, .strong_acid = 3.87166e-06, .salt = 0.0113805, .base = 0.0215822};
  const double ka = 8.17981e-05;
  const double kw = std::pow(10.0, -13.4);
  constexpr int kIterationCap = 10;  // 6 Newton steps and the final one
  const SpeciationResult r = SolveSpeciationK(c, ka, kw);
  EXPECT_EQ(r.status, SpeciationStatus::kConverged);
  EXPECT_LE(r.iterations, kIterationCap);
  const double ulp = std::nextafter(r.ph, 100.0) - r.ph;
  constexpr double kUlps = 1.0;  // the best double pH, within rounding
  EXPECT_LE(std::abs(r.ph - static_cast<double>(ReferencePh(c, ka, kw))), kUlps * ulp);
}

TEST(Speciation, StrongAcidGivesMinusLogOfItsConcentration) {
  // 0.01 M HS alone: [H+] = 0.01 + Kw/[H+], i.e. pH 2 to within Kw/0.01^2 ~ 1e-10.
  constexpr double kTol = 1e-9;
  const SpeciationResult r = SolveSpeciation({.strong_acid = 0.01}, 5000.0, 298.0);
  EXPECT_NEAR(r.ph, 2.0, kTol);
}

TEST(Speciation, WarmStartGivesTheSameRootInFewerIterations) {
  const std::vector<Case> cases = RandomCases(2000, kSeed + 2);
  long cold_iterations = 0;
  long warm_iterations = 0;
  for (const Case& k : cases) {
    const double ref = static_cast<double>(
        ReferencePh(k.c, KaLong(k.dg_cal_per_mol, k.temperature_k), KwLong(k.temperature_k)));
    const SpeciationResult cold = SolveSpeciation(k.c, k.dg_cal_per_mol, k.temperature_k);
    // A guess 0.01 pH off, as the previous sample of a slowly varying stream would give.
    const SpeciationResult warm =
        SolveSpeciation(k.c, k.dg_cal_per_mol, k.temperature_k, {.ph_guess = k.target_ph + 0.01});
    ASSERT_EQ(warm.status, SpeciationStatus::kConverged);
    EXPECT_NEAR(warm.ph, ref, kPhTol);
    EXPECT_NEAR(cold.ph, ref, kPhTol);
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
  }
  std::cout << "[Speciation] mean iterations: cold " << double(cold_iterations) / cases.size()
            << ", warm " << double(warm_iterations) / cases.size() << "\n";
  // Newton from 0.01 pH needs ~3 steps; from pH 7 it needs several more, often bisecting.
  EXPECT_LT(2 * warm_iterations, cold_iterations);
}

TEST(Speciation, ThrowsOnNegativeOrNonFiniteInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Composition ok{.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.01};
  EXPECT_NO_THROW((void)SolveSpeciation(ok, 5000.0, 298.0));
  for (double bad : {-1e-9, nan, inf}) {
    Composition c = ok;
    c.weak_acid = bad;
    EXPECT_THROW((void)SolveSpeciation(c, 5000.0, 298.0), std::invalid_argument);
    c = ok;
    c.strong_acid = bad;
    EXPECT_THROW((void)SolveSpeciation(c, 5000.0, 298.0), std::invalid_argument);
    c = ok;
    c.salt = bad;
    EXPECT_THROW((void)SolveSpeciation(c, 5000.0, 298.0), std::invalid_argument);
    c = ok;
    c.base = bad;
    EXPECT_THROW((void)SolveSpeciation(c, 5000.0, 298.0), std::invalid_argument);
    EXPECT_THROW((void)SolveSpeciationK(ok, bad, 1e-14), std::invalid_argument);
  }
  for (double bad_kw : {0.0, -1e-14, nan, inf}) {
    EXPECT_THROW((void)SolveSpeciationK(ok, 1e-4, bad_kw), std::invalid_argument);
  }
  EXPECT_THROW((void)SolveSpeciation(ok, nan, 298.0), std::invalid_argument);
  EXPECT_THROW((void)SolveSpeciation(ok, inf, 298.0), std::invalid_argument);
  for (double bad_t : {0.0, -298.0, nan, inf}) {
    EXPECT_THROW((void)SolveSpeciation(ok, 5000.0, bad_t), std::invalid_argument);
  }
}

TEST(Speciation, RefusesInputWhoseChargeBalanceOverflows) {
  // Found by make fuzz (tests/fuzz/regressions/equilibrium/crash-d4fcfe8c...): Ka beta = 8e389
  // overflows, F is -inf at every pH of the (finite) bracket, and the solver returned a NaN pH.
  const double big = 8.908746793437033e+194;
  const Composition c{.weak_acid = big, .strong_acid = big, .salt = big, .base = big};
  try {
    (void)SolveSpeciationK(c, big, 8.755884315063377e-42);
    ADD_FAILURE() << "no std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the charge balance overflows"), std::string::npos)
        << e.what();
  }
}

TEST(ChargeBalance, VanishesAtTheSolutionAndIncreasesWithHydrogen) {
  const Composition c{.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.06};
  const double ka = DissociationConstant(5000.0, 298.0);
  const double kw = WaterIonProduct(298.0);
  const SpeciationResult r = SolveSpeciationK(c, ka, kw);
  // mol/L: the rounding error of F's evaluation, 4 u (eps + alpha + Kw/h + x + h) ~ 6e-17.
  constexpr double kRootTol = 4.0 * std::numeric_limits<double>::epsilon() * 0.07;
  EXPECT_NEAR(ChargeBalance(c, ka, kw, r.hydrogen), 0.0, kRootTol);
  double previous = -std::numeric_limits<double>::infinity();
  for (double p = 14.0; p >= 0.0; p -= 0.1) {
    const double h = std::pow(10.0, -p);
    const double f = ChargeBalance(c, ka, kw, h);
    EXPECT_GT(f, previous);
    previous = f;
    // The analytic slope matches a central difference of F in h.
    const double dh = 1e-6 * h;
    const double fd =
        (ChargeBalance(c, ka, kw, h + dh) - ChargeBalance(c, ka, kw, h - dh)) / (2.0 * dh);
    const double slope = ChargeBalanceSlope(c, ka, kw, h);
    EXPECT_GE(slope, 1.0);
    // Central difference: truncation ~(dh/h)^2 = 1e-12, cancellation ~ u |F terms| / dh.
    const double fd_tol = 1e-6 * slope + 1e-16 * (c.base + c.strong_acid + kw / h) / dh;
    EXPECT_NEAR(fd, slope, fd_tol) << "pH " << p;
  }
}

}  // namespace
}  // namespace pmbc::model
