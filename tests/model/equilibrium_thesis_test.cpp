// Tests of the thesis's own 2x2 Newton (ThesisSpeciation) against the robust solver.
// [W89 App. B; PMBC.BAS DataGen; SPEC 1.1, 1.7]
//
// The thesis Newton is kept faithful, including its stopping rule (stop as soon as |dx| OR
// |ddelta| is below 1e-14 mol/L) and its restarts, so it is not accurate to 1e-9 pH: it
// is tested tightly only where DataGen uses it well (warm starts up to pH 11) and otherwise
// only for sanity, with the error distribution printed.
#include "model/equilibrium_thesis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "model/equilibrium.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {
namespace {

//! Uniform on [0, 1) from the top 53 bits of mt19937_64 (the standard fixes its output;
//! std::uniform_real_distribution's mapping is implementation-defined).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double UniformIn(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}
double LogUniformIn(std::mt19937_64& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, Uniform01(rng));
}

//! Base [mol/L] that brings composition `c` (its base ignored) to pH `ph` with Ka, Kw:
//! h + eps = alpha + Kw/h + x(h),  x(h) = (Ka beta - h gamma) / (Ka + h).  [W89 Eq. 3.4.1]
double BaseForPh(const Composition& c, double ka, double kw, double ph) {
  const double h = std::pow(10.0, -ph);
  return c.strong_acid + kw / h + (ka * c.weak_acid - h * c.salt) / (ka + h) - h;
}

//! Median and maximum of a sample (copied; the sample is small).
struct Distribution {
  std::size_t n = 0;
  double median = 0.0;
  double max = 0.0;
};
Distribution Summarize(std::vector<double> v) {
  Distribution d;
  d.n = v.size();
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  d.median = v[v.size() / 2];
  d.max = v.back();
  return d;
}
std::string Describe(const Distribution& d) {
  std::ostringstream os;
  os << "n " << d.n << ", median " << d.median << ", max " << d.max;
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// DataGen-like sequences: a slowly varying composition, each solve warm-started from the
// previous solve's (x, delta), the first from PMBC.BAS's x1 = 1e-5, del1 = 0.
// ---------------------------------------------------------------------------------------------

//! The second-order drift of SPEC 1.4: drift = b3 drift + (1 - b3)(0.5 - u);
//! value += b2 drift, with b3 = 0.997. [W89 App. D, PMBC.BAS DFT]
struct Drift {
  double b2 = 0.0;
  double drift = 0.0;
  double Step(std::mt19937_64& rng) {
    constexpr double kB3 = 0.997;
    drift = kB3 * drift + (1.0 - kB3) * (0.5 - Uniform01(rng));
    return b2 * drift;
  }
};

//! |pH_thesis - pH_robust| of the converged solves, by band of the robust pH, and counts.
struct Errors {
  std::vector<double> below_11;  //!< robust pH < 11
  std::vector<double> from_11;   //!< 11 <= robust pH < 12
  std::vector<double> from_12;   //!< 12 <= robust pH <= 13
  long negative_restarts = 0;
  long singular_restarts = 0;
  long solves = 0;
  long not_converged = 0;              //!< solves that reached max_passes (flagged)
  long converged_not_finite = 0;       //!< converged, but pH NaN or infinite (silent)
  double min_not_converged_ph = 99.0;  //!< lowest robust pH of a non-converged solve
};

//! Runs `sequences` DataGen-like sequences of `steps` solves each. The pH follows a smooth
//! path from the wastewater's own pH up to `ph_top` and back, ph_top in [ph_top_min,
//! ph_top_max]; the wastewater composition, dG and T drift as SPEC 1.4's disturbances do.
//! Each solve's base is the base that puts the drifted composition on the path.
Errors RunWarmSequences(
    int sequences, int steps, double ph_top_min, double ph_top_max, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Errors e;
  for (int s = 0; s < sequences; ++s) {
    // A wastewater of the thesis's scenarios (SPEC 1.5 spans these ranges).
    Composition ww{.weak_acid = UniformIn(rng, 0.02, 0.08),
                   .strong_acid = UniformIn(rng, 0.002, 0.012),
                   .salt = LogUniformIn(rng, 5e-5, 0.0075),
                   .base = 0.0};
    double dg = UniformIn(rng, 5000.0, 7000.0);
    double t = UniformIn(rng, 285.0, 320.0);
    const double ph_top = UniformIn(rng, ph_top_min, ph_top_max);
    Drift d_wa{.b2 = 4e-5}, d_sa{.b2 = 9e-6}, d_salt{.b2 = 2e-5}, d_dg{.b2 = 10.0}, d_t{.b2 = 0.5};
    ThesisNewtonState state;  // x = 1e-5, delta = 0 as PMBC.BAS starts
    const double ph0 = SolveSpeciation(ww, dg, t).ph;
    for (int k = 0; k < steps; ++k) {
      ww.weak_acid = std::max(1e-3, ww.weak_acid + d_wa.Step(rng));
      ww.strong_acid = std::max(0.0, ww.strong_acid + d_sa.Step(rng));
      ww.salt = std::max(0.0, ww.salt + d_salt.Step(rng));
      dg += d_dg.Step(rng);
      t = std::clamp(t + d_t.Step(rng), 273.0, 333.0);
      const double ka = DissociationConstant(dg, t);
      const double kw = WaterIonProduct(t);
      // Up and back down: 0 -> 1 -> 0 along a raised cosine.
      constexpr double kPi = 3.14159265358979323846;
      const double w = 0.5 * (1.0 - std::cos(2.0 * kPi * k / (steps - 1)));
      Composition c = ww;
      c.base = std::max(0.0, BaseForPh(ww, ka, kw, ph0 + (ph_top - ph0) * w));
      const SpeciationResult robust = SolveSpeciationK(c, ka, kw);
      const ThesisSpeciationResult thesis = ThesisSpeciation(c, ka, kw, state);
      const double err = std::abs(thesis.ph - robust.ph);
      ++e.solves;
      e.negative_restarts += thesis.negative_restarts;
      e.singular_restarts += thesis.singular_restarts;
      if (!thesis.converged) {
        // The next solve starts from what this one left, as DataGen would.
        ++e.not_converged;
        e.min_not_converged_ph = std::min(e.min_not_converged_ph, robust.ph);
        continue;
      }
      if (!std::isfinite(err)) ++e.converged_not_finite;
      if (k == 0) continue;  // the first pass is a cold start: ColdStarts... covers those
      if (robust.ph < 11.0) {
        e.below_11.push_back(err);
      } else if (robust.ph < 12.0) {
        e.from_11.push_back(err);
      } else {
        e.from_12.push_back(err);
      }
    }
  }
  return e;
}

// Warm-started as DataGen does, the thesis Newton is within 1e-6 pH of the root up to pH 11
// [SPEC 1.1 brief]: its error grows ~10x per pH unit (the OR stopping rule leaves part of a
// Newton step undone), to ~8e-7 at pH 10-11 on these sequences. The rule can also stop after
// a single step: exploring 20 seeds and 4x longer paths found, in ~10^6 solves, 1.1e-6
// near pH 11 and once 9e-6 at pH 8.4. The assertion is for the stated seed.
constexpr double kWarmPhTol = 1e-6;
// Above pH 11 and from cold starts only a sanity bound: a faithful version reaches ~2e-6
// (pH 11-12), ~2e-5 (pH 12-13) and ~2e-4 (cold starts); an unfaithful or broken one is off
// by whole pH units. [SPEC 1.1 brief]
constexpr double kSanityPhTol = 1e-3;

std::string DescribeRestarts(const Errors& e) {
  std::ostringstream os;
  os << "restarts h<0 " << e.negative_restarts << ", det=0 " << e.singular_restarts
     << ", not converged " << e.not_converged << " over " << e.solves << " solves";
  if (e.not_converged > 0) os << " (lowest pH of one " << e.min_not_converged_ph << ")";
  return os.str();
}

TEST(ThesisSpeciation, WarmStartsAlongDataGenSequencesMatchRobustSolverUpToPh11) {
  constexpr int kSequences = 40;
  constexpr int kSteps = 2000;  // raised-cosine path: at most ~0.01 pH per solve
  const Errors e = RunWarmSequences(kSequences, kSteps, 10.0, 11.0, 31);
  EXPECT_EQ(e.not_converged, 0);
  EXPECT_EQ(e.converged_not_finite, 0);
  ASSERT_EQ(e.from_11.size() + e.from_12.size(), 0u) << "the paths stay below pH 11";
  for (double err : e.below_11) ASSERT_LE(err, kWarmPhTol);
  const Distribution d = Summarize(e.below_11);
  std::cout << "[ThesisSpeciation] warm starts, pH < 11: " << Describe(d) << "; "
            << DescribeRestarts(e) << "\n";
  RecordProperty("warm_below_11", Describe(d));
}

TEST(ThesisSpeciation, WarmStartsFromPh11To12StaySaneAndAreReported) {
  constexpr int kSequences = 40;
  constexpr int kSteps = 2000;
  const Errors e = RunWarmSequences(kSequences, kSteps, 11.5, 12.0, 32);
  EXPECT_EQ(e.not_converged, 0);
  EXPECT_EQ(e.converged_not_finite, 0);
  for (double err : e.below_11) ASSERT_LE(err, kSanityPhTol);
  ASSERT_FALSE(e.from_11.empty());
  const Distribution d11 = Summarize(e.from_11);
  EXPECT_LT(d11.max, kSanityPhTol);
  std::cout << "[ThesisSpeciation] warm starts, pH 11-12: " << Describe(d11) << "; "
            << DescribeRestarts(e) << "\n";
  RecordProperty("warm_11_12", Describe(d11));
}

TEST(ThesisSpeciation, WarmStartsFromPh12To13StaySaneOrSayTheyFailed) {
  // Above pH ~12.1 the faithful Newton sometimes falls into a cycle of restarts (see
  // WarmStartNearPh13CanCycleThroughRestartsAndIsFlagged): QuickBASIC would hang there.
  // Such solves must be flagged (converged = false); every converged one must be sane.
  constexpr int kSequences = 40;
  constexpr int kSteps = 2000;
  const Errors e = RunWarmSequences(kSequences, kSteps, 12.5, 13.0, 33);
  EXPECT_EQ(e.converged_not_finite, 0);
  for (double err : e.below_11) ASSERT_LE(err, kSanityPhTol);
  ASSERT_FALSE(e.from_11.empty());
  ASSERT_FALSE(e.from_12.empty());
  const Distribution d11 = Summarize(e.from_11);
  const Distribution d12 = Summarize(e.from_12);
  EXPECT_LT(d11.max, kSanityPhTol);
  EXPECT_LT(d12.max, kSanityPhTol);
  // The cycles belong to [H+] ~ 1e-12 and below (lowest seen in exploration: pH 12.11); a
  // failure further down would be a new defect. Once a solve fails, the next ones start from
  // its state and often fail too, so the count is reported, not bounded.
  constexpr double kCyclesOnlyAbovePh = 12.0;
  EXPECT_GE(e.min_not_converged_ph, kCyclesOnlyAbovePh);
  std::cout << "[ThesisSpeciation] warm starts, pH 11-12: " << Describe(d11) << "\n"
            << "[ThesisSpeciation] warm starts, pH 12-13: " << Describe(d12) << "; "
            << DescribeRestarts(e) << "\n";
  RecordProperty("warm_12_13", Describe(d12));
  RecordProperty("warm_12_13_not_converged", std::to_string(e.not_converged));
}

TEST(ThesisSpeciation, WarmStartNearPh13CanCycleThroughRestartsAndIsFlagged) {
  // Found by the warm sequences: pH 12.90, the previous pass's solution as the start. At
  // [H+] ~ 1e-13 the Jacobian is nearly singular (det ~ Ka [OH-]) and h = alpha + x + delta
  // cancels two numbers of ~0.03: the first step lands on h < 0, the restart (x *= 1.5,
  // delta *= 0.03) then leads, three steps later, to h < 0 again, for ever (a period-4
  // cycle with x ~ 0.03 above beta = 0.027). The faithful solver is left as it is.
  const Composition c{.weak_acid = 0x1.c1a45df7762f8p-6,
                      .strong_acid = 0x1.a16f2bfd4361cp-8,
                      .salt = 0x1.14c05cebb4ce3p-9,
                      .base = 0x1.07aae2e8a330fp-3};
  const double ka = 0x1.532d3b97bdeb1p-16;
  const double kw = 0x1.b2ef5a356e23ap-47;
  ThesisNewtonState state{.x = 0x1.c1a5847415825p-6, .delta = -0x1.15008866d39d9p-5};
  constexpr int kPasses = 1000;
  const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, state, {.max_passes = kPasses});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.negative_restarts, kPasses / 4);  // one restart in every four passes
  EXPECT_EQ(SolveSpeciationK(c, ka, kw).status, SpeciationStatus::kConverged);
}

TEST(ThesisSpeciation, ColdStartsStaySaneAndAreReported) {
  // Random compositions as the robust solver's test draws them (pH uniform on 1-13, T
  // 273-333 K, dG 3000-9000 cal/mol, strong acid and salt log-uniform 1e-6..0.2 mol/L), but
  // with at least 1e-4 mol/L of weak acid: the thesis Newton starts at x = 1e-5, and with
  // less weak acid than that at high pH its restarts can cycle for ever (see
  // RestartsCanCycleWhenThereIsLessWeakAcidThanTheStartingGuess).
  constexpr int kCases = 20000;
  std::mt19937_64 rng(33);
  std::vector<double> all;
  std::vector<double> by_band[3];  // pH < 11, 11-12, >= 12
  long negative_restarts = 0;
  long singular_restarts = 0;
  long iterations = 0;
  for (int i = 0; i < kCases; ++i) {
    const double target = UniformIn(rng, 1.0, 13.0);
    for (;;) {
      Composition c{.weak_acid = LogUniformIn(rng, 1e-4, 0.2),
                    .strong_acid = LogUniformIn(rng, 1e-6, 0.2),
                    .salt = LogUniformIn(rng, 1e-6, 0.2),
                    .base = 0.0};
      const double t = UniformIn(rng, 273.0, 333.0);
      const double dg = UniformIn(rng, 3000.0, 9000.0);
      const double ka = DissociationConstant(dg, t);
      const double kw = WaterIonProduct(t);
      c.base = BaseForPh(c, ka, kw, target);
      if (c.base < 0.0) continue;  // the acids alone are above the target pH: redraw
      const SpeciationResult robust = SolveSpeciationK(c, ka, kw);
      ThesisNewtonState cold;  // x = 1e-5, delta = 0
      const ThesisSpeciationResult thesis = ThesisSpeciation(c, ka, kw, cold);
      ASSERT_TRUE(thesis.converged) << "pH " << robust.ph;
      const double err = std::abs(thesis.ph - robust.ph);
      ASSERT_TRUE(std::isfinite(err)) << "pH " << robust.ph;
      all.push_back(err);
      by_band[robust.ph < 11.0 ? 0 : (robust.ph < 12.0 ? 1 : 2)].push_back(err);
      negative_restarts += thesis.negative_restarts;
      singular_restarts += thesis.singular_restarts;
      iterations += thesis.iterations;
      break;
    }
  }
  const Distribution d = Summarize(all);
  // The bulk of cold starts is far better than the worst: a loose bound on the median.
  constexpr double kColdMedianTol = 1e-5;  // SPEC: median near 5e-7 over its own draws
  EXPECT_LT(d.max, kSanityPhTol);
  EXPECT_LT(d.median, kColdMedianTol);
  std::cout << "[ThesisSpeciation] cold starts, all: " << Describe(d) << "\n"
            << "[ThesisSpeciation] cold starts, pH < 11: " << Describe(Summarize(by_band[0]))
            << "\n[ThesisSpeciation] cold starts, pH 11-12: " << Describe(Summarize(by_band[1]))
            << "\n[ThesisSpeciation] cold starts, pH 12-13: " << Describe(Summarize(by_band[2]))
            << "\n[ThesisSpeciation] cold starts: restarts h<0 " << negative_restarts << ", det=0 "
            << singular_restarts << ", mean accepted steps "
            << static_cast<double>(iterations) / kCases << "\n";
  RecordProperty("cold", Describe(d));
  RecordProperty("cold_negative_restarts", std::to_string(negative_restarts));
}

// ---------------------------------------------------------------------------------------------
// An independent transcription of DataGen's label 200, line by line from Appendix I (OCR
// repaired: O.ODO = 0.0D0, dfIdx = df1dx), to check ThesisSpeciation bit for bit.
// ---------------------------------------------------------------------------------------------
struct ListingOutcome {
  double x, del, h, ph;
  int itn, det_zero, h_negative;
  bool capped;
};
ListingOutcome ListingDataGen200(double wa,
                                 double sa,
                                 double salt,
                                 double basek,
                                 double ka,
                                 double kw,
                                 double x,
                                 double del,
                                 int max_passes) {
  ListingOutcome o{};
  double h = sa + x + del;
  double dx = 0.0;
  double ddel = 0.0;
  int itn = 0;
  int passes = 0;
label200:
  if (passes++ == max_passes) {
    o.capped = true;
    o.x = x;
    o.del = del;
    o.itn = itn;
    return o;
  }
  {
    const double f1 = ka * (wa - x) - (sa + x + del) * (x + salt);
    const double f2 = kw - (sa + x + del) * (del + basek);
    const double df1dx = -ka - 2.0 * x - sa - del - salt;
    const double df1ddel = -x - salt;
    const double df2dx = -del - basek;
    const double df2ddel = -sa - x - 2.0 * del - basek;
    const double det = df1dx * df2ddel - df1ddel * df2dx;
    if (det == 0.0) {
      x = x * 0.03;
      del = del * 0.03;
      ++o.det_zero;
      goto label200;
    } else {
      dx = (f2 * df1ddel - f1 * df2ddel) / det;
      ddel = (f1 * df2dx - f2 * df1dx) / det;
      x = x + dx;
      del = del + ddel;
      h = sa + x + del;
    }
    if (h < 0) {
      x = x * 1.5;
      del = del * 0.03;
      ++o.h_negative;
      goto label200;
    } else {
      itn = itn + 1;
    }
    if ((std::abs(dx) > 1e-14) && (std::abs(ddel) > 1e-14)) {
      goto label200;
    } else {
      const double z = std::log(10.0);
      o.ph = -1 * std::log(h) / z;
    }
  }
  o.x = x;
  o.del = del;
  o.h = h;
  o.itn = itn;
  return o;
}

TEST(ThesisSpeciation, MatchesALineByLineTranscriptionOfTheListingBitForBit) {
  // Cold starts over the cold-start test's draws and DataGen-like warm sequences (including
  // cycling ones): iterations, restarts, the state left behind and the pH all equal.
  constexpr int kPasses = 2000;
  std::mt19937_64 rng(34);
  long compared = 0;
  long with_restarts = 0;
  for (int i = 0; i < 4000; ++i) {
    Composition c{.weak_acid = LogUniformIn(rng, 1e-6, 0.2),
                  .strong_acid = LogUniformIn(rng, 1e-6, 0.2),
                  .salt = LogUniformIn(rng, 1e-6, 0.2),
                  .base = LogUniformIn(rng, 1e-6, 0.5)};
    const double t = UniformIn(rng, 273.0, 333.0);
    const double ka = DissociationConstant(UniformIn(rng, 3000.0, 9000.0), t);
    const double kw = WaterIonProduct(t);
    // A cold start, then a warm start from it on a slightly different base.
    ThesisNewtonState state;
    for (double base_factor : {1.0, 1.01}) {
      c.base *= base_factor;
      const ThesisNewtonState before = state;
      const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, state, {.max_passes = kPasses});
      const ListingOutcome o = ListingDataGen200(
          c.weak_acid, c.strong_acid, c.salt, c.base, ka, kw, before.x, before.delta, kPasses);
      ASSERT_EQ(r.converged, !o.capped);
      ASSERT_EQ(r.iterations, o.itn);
      ASSERT_EQ(r.singular_restarts, o.det_zero);
      ASSERT_EQ(r.negative_restarts, o.h_negative);
      if (!o.capped) {
        ASSERT_EQ(state.x, o.x);
        ASSERT_EQ(state.delta, o.del);
        ASSERT_EQ(r.hydrogen, o.h);
        ASSERT_EQ(r.ph, o.ph);
      }
      ++compared;
      if (o.det_zero + o.h_negative > 0) ++with_restarts;
    }
  }
  // The draws must exercise the restarts, or the comparison proves little about them.
  EXPECT_GT(with_restarts, 10);
  std::cout << "[ThesisSpeciation] " << compared << " solves equal to the transcription, "
            << with_restarts << " of them with restarts\n";
}

TEST(ThesisSpeciation, ThreeSideBySideEqualThreeCallsBitForBit) {
  // ThesisSpeciation3 (the thesis engine's three points of a pass) against three calls, on
  // draws that converge in different numbers of passes, restart, or reach the cap: every
  // counter, the state left behind, h and the pH (by their bits: a capped h may be < 0).
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  std::mt19937_64 rng(35);
  long capped = 0;
  long restarted = 0;
  for (int i = 0; i < 3000; ++i) {
    std::array<Composition, 3> c{};
    std::array<double, 3> ka{};
    std::array<double, 3> kw{};
    std::array<ThesisNewtonState, 3> one{};
    for (std::size_t k = 0; k < 3; ++k) {
      c[k] = Composition{.weak_acid = LogUniformIn(rng, 1e-6, 0.2),
                         .strong_acid = LogUniformIn(rng, 1e-6, 0.2),
                         .salt = LogUniformIn(rng, 1e-6, 0.2),
                         .base = LogUniformIn(rng, 1e-6, 0.5)};
      const double t = UniformIn(rng, 273.0, 333.0);
      ka[k] = DissociationConstant(UniformIn(rng, 3000.0, 9000.0), t);
      kw[k] = WaterIonProduct(t);
      if (i % 2 == 1) one[k] = {.x = LogUniformIn(rng, 1e-8, 1e-2), .delta = 0.0};
    }
    const ThesisNewtonOptions o{.max_passes = 20 + i % 200};
    std::array<ThesisNewtonState, 3> three = one;
    const std::array<ThesisSpeciationResult, 3> r3 =
        ThesisSpeciation3(c, ka, kw, {&three[0], &three[1], &three[2]}, o);
    for (std::size_t k = 0; k < 3; ++k) {
      const ThesisSpeciationResult r = ThesisSpeciation(c[k], ka[k], kw[k], one[k], o);
      ASSERT_EQ(r3[k].converged, r.converged) << i << " " << k;
      ASSERT_EQ(r3[k].iterations, r.iterations);
      ASSERT_EQ(r3[k].singular_restarts, r.singular_restarts);
      ASSERT_EQ(r3[k].negative_restarts, r.negative_restarts);
      ASSERT_EQ(bits(r3[k].hydrogen), bits(r.hydrogen));
      ASSERT_EQ(bits(r3[k].ph), bits(r.ph));
      ASSERT_EQ(bits(three[k].x), bits(one[k].x));
      ASSERT_EQ(bits(three[k].delta), bits(one[k].delta));
      if (!r.converged) ++capped;
      if (r.singular_restarts + r.negative_restarts > 0) ++restarted;
    }
  }
  // The draws must reach the cap and the restarts, or the lanes' bookkeeping is untested.
  EXPECT_GT(capped, 10);
  EXPECT_GT(restarted, 10);
}

TEST(ThesisSpeciation, NegativeHydrogenRestartIsCounted) {
  // A cold start on a weak acid with a little base and no strong acid: the first Newton step
  // from x = 1e-5, delta = 0 overshoots to [H+] < 0, and the listing's x *= 1.5,
  // delta *= 0.03 restart recovers it.
  const Composition c{.weak_acid = 0.05, .strong_acid = 0.0, .salt = 0.005, .base = 0.01};
  const double ka = DissociationConstant(5000.0, 298.0);
  const double kw = WaterIonProduct(298.0);
  ThesisNewtonState state;
  const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, state);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.negative_restarts, 1);
  EXPECT_EQ(r.singular_restarts, 0);
  EXPECT_GT(r.hydrogen, 0.0);
  EXPECT_NEAR(r.ph, SolveSpeciationK(c, ka, kw).ph, kWarmPhTol);
}

TEST(ThesisSpeciation, SingularJacobianRestartIsCounted) {
  // With alpha = 0 and delta = -eps the Jacobian's second row vanishes exactly:
  //   df2/dx = -delta - eps = 0,  df2/ddelta = -alpha - x - 2 delta - eps = -x + eps = 0
  // (x = eps = 1e-5), so det = 0 and the listing scales x, delta by 0.03 and retries.
  const Composition c{.weak_acid = 0.01, .strong_acid = 0.0, .salt = 0.0, .base = 1e-5};
  const double ka = DissociationConstant(5000.0, 298.0);
  const double kw = WaterIonProduct(298.0);
  ThesisNewtonState state{.x = 1e-5, .delta = -1e-5};
  const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, state);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.singular_restarts, 1);
  const ListingOutcome o =
      ListingDataGen200(c.weak_acid, c.strong_acid, c.salt, c.base, ka, kw, 1e-5, -1e-5, 100);
  EXPECT_EQ(o.det_zero, 1);
  EXPECT_EQ(r.iterations, o.itn);
  EXPECT_EQ(r.negative_restarts, o.h_negative);
  EXPECT_EQ(r.ph, o.ph);
  EXPECT_NEAR(r.ph, SolveSpeciationK(c, ka, kw).ph, kWarmPhTol);
}

TEST(ThesisSpeciation, PassCapIsReportedWhenPureWaterStaysSingular) {
  // Pure water from x = delta = 0: det = 0 and scaling by 0.03 keeps it 0, so QuickBASIC
  // would loop for ever. Every pass is a singular restart and the cap is reported.
  constexpr int kPasses = 50;
  ThesisNewtonState state{.x = 0.0, .delta = 0.0};
  const ThesisSpeciationResult r =
      ThesisSpeciation(Composition{}, 1e-4, WaterIonProduct(298.0), state, {.max_passes = kPasses});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.singular_restarts, kPasses);
  EXPECT_EQ(r.iterations, 0);
}

TEST(ThesisSpeciation, RestartsCanCycleWhenThereIsLessWeakAcidThanTheStartingGuess) {
  // Found by the cold-start draws: 4.8e-6 mol/L of weak acid (below the starting x = 1e-5),
  // excess base (pH 12.8). Each Newton step lands on [H+] < 0 and each restart sends it
  // back: the faithful solver never converges. The cap ends it and says so.
  const Composition c{
      .weak_acid = 4.84e-6, .strong_acid = 2.85e-5, .salt = 2.81e-4, .base = 1.942e-2};
  const double ka = 7.89e-7;
  const double kw = WaterIonProduct(283.0);
  constexpr int kPasses = 1000;
  ThesisNewtonState state;
  const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, state, {.max_passes = kPasses});
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.negative_restarts, kPasses / 4);
  EXPECT_EQ(r.iterations + r.negative_restarts + r.singular_restarts, kPasses);
  // The robust solver has no trouble with it.
  EXPECT_EQ(SolveSpeciationK(c, ka, kw).status, SpeciationStatus::kConverged);
}

TEST(ThesisSpeciation, RestartCountersArePerCall) {
  const Composition c{.weak_acid = 0.05, .strong_acid = 0.0, .salt = 0.005, .base = 0.01};
  const double ka = DissociationConstant(5000.0, 298.0);
  const double kw = WaterIonProduct(298.0);
  ThesisNewtonState state;
  ASSERT_EQ(ThesisSpeciation(c, ka, kw, state).negative_restarts, 1);
  // Warm from the solution: no restart, and the stopping rule ends after one step.
  const ThesisSpeciationResult again = ThesisSpeciation(c, ka, kw, state);
  EXPECT_EQ(again.negative_restarts, 0);
  EXPECT_EQ(again.singular_restarts, 0);
  EXPECT_EQ(again.iterations, 1);
}

TEST(ThesisSpeciation, StateCarriesTheSolutionToTheNextCall) {
  const Composition c{.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.04};
  const double ka = DissociationConstant(5000.0, 298.0);
  const double kw = WaterIonProduct(298.0);
  ThesisNewtonState state;
  const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, state);
  // h = alpha + x + delta from the state left behind, and pH = -log10 h.
  constexpr double kRelTol = 1e-15;  // one rounding of the sum and of the log
  EXPECT_NEAR((c.strong_acid + state.x + state.delta) / r.hydrogen, 1.0, kRelTol);
  EXPECT_NEAR(r.ph, -std::log10(r.hydrogen), kRelTol * r.ph);
  // The state is the equilibrium's (x, delta), as the robust solver finds them.
  const SpeciationResult robust = SolveSpeciationK(c, ka, kw);
  constexpr double kStateRelTol = 1e-6;  // the OR stopping rule, at pH ~4.2
  EXPECT_NEAR(state.x / robust.x, 1.0, kStateRelTol);
}

}  // namespace
}  // namespace pmbc::model
