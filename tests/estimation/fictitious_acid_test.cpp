// Tests of the controller's fictitious-acid model and its inverse (SSINV).
// [W89 Fig. 3.2, Eq. 3.4.11, section 5.2; PMBC.BAS SSINV, AdaptPar; SPEC 2.1]
#include "estimation/fictitious_acid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iostream>
#include <limits>

#include "model/equilibrium.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::estimation {
namespace {

// The fictitious acid PMBC.BAS starts from: afic = 0.0555, gfic = 4750.
constexpr FictitiousAcid kThesisAcid{.af = 0.0555, .dgf = 4750.0};

// ModelPh(SSINV(p)) = p is limited only by the conditioning of the single-acid charge
// balance: rounding of e and Af_3 (a few u * Af) over dF/dpH >= ln(10) h Af / Ka (the
// buffer, when the acid is nearly all dissociated) gives ~4 u Ka / h <= 4e-11 pH on this
// grid (Ka <= 0.01, pH >= 7 where the buffer is thinnest).
constexpr double kInversePhTol = 1e-10;

TEST(SteadyStateBaseFlow, CorrectDenominatorIsTheExactInverseOfModelPh) {
  int tested = 0;
  double worst = 0.0;
  double worst_ph = 0.0;
  for (double af : {1e-3, 0.0555, 0.2}) {
    for (double dgf : {3000.0, 4750.0, 7000.0, 9000.0}) {
      for (double flow : {1.0, 2.0, 3.0}) {
        for (double t : {278.0, 298.0, 328.0}) {
          const SsinvInputs in{.wastewater_flow_lpm = flow,
                               .temperature_k = t,
                               .base_concentration = 0.1,
                               .denominator = SsinvDenominator::kCorrect};
          for (double target = 2.0; target <= 12.0 + 1e-9; target += 0.5) {
            const FictitiousAcid acid{.af = af, .dgf = dgf};
            const double bf = SteadyStateBaseFlow(target, acid, in);
            if (!(bf > 0.0)) continue;  // the acid alone is above the target pH
            const double e = EffluentBase(bf, in);
            // The split does not enter Af_3.
            const double af3 = DilutedAf(af, flow, bf, 0.6)[static_cast<int>(Point::kEffluent)];
            const double ph = ModelPh({.af = af3, .dgf = dgf}, e, t);
            const double err = std::abs(ph - target);
            EXPECT_LE(err, kInversePhTol) << "Af " << af << " dGf " << dgf << " AF " << flow
                                          << " T " << t << " target " << target << " BF " << bf;
            if (err > worst) {
              worst = err;
              worst_ph = target;
            }
            ++tested;
          }
        }
      }
    }
  }
  // 3 x 4 x 3 x 3 x 21 = 2268 combinations, most with BF > 0.
  constexpr int kMinTested = 1500;
  EXPECT_GT(tested, kMinTested);
  std::cout << "[SteadyStateBaseFlow] kCorrect: worst |ModelPh(SSINV(p)) - p| = " << worst
            << " (at p = " << worst_ph << ") over " << tested << " cases\n";
}

TEST(SteadyStateBaseFlow, IsNegativeBelowTheAcidsOwnPhAndLeftUnclipped) {
  const SsinvInputs in{.denominator = SsinvDenominator::kCorrect};
  const double own_ph = ModelPh(kThesisAcid, 0.0, in.temperature_k);
  EXPECT_LT(SteadyStateBaseFlow(own_ph - 0.3, kThesisAcid, in), 0.0);
  EXPECT_GT(SteadyStateBaseFlow(own_ph + 0.3, kThesisAcid, in), 0.0);
  // At the acid's own pH no base is needed. Tolerance: the numerator cancels terms of size
  // AF Af ~ 0.1 L/min mol/L to ~u of them; divided by bc = 0.1 mol/L.
  constexpr double kZeroFlowTol = 1e-13;  // L/min
  EXPECT_NEAR(SteadyStateBaseFlow(own_ph, kThesisAcid, in), 0.0, kZeroFlowTol);
}

TEST(SteadyStateBaseFlow, ListingDenominatorIsNegligibleAtPh7ButNotAtPh11) {
  // PMBC.BAS's SSINV has an undefined `kw` (= 0) in its denominator [SPEC 2.1]: the base
  // flow is off by the factor (bc + 10^-p) / (bc + 10^-p - Kw 10^p), i.e. 1e-6 at pH 7 and
  // 1e-2 at pH 11, and the effluent then misses the target by the corresponding pH.
  const SsinvInputs correct{.denominator = SsinvDenominator::kCorrect};
  const SsinvInputs listing{.denominator = SsinvDenominator::kListing};
  const double t = correct.temperature_k;
  double dph[2] = {0.0, 0.0};
  double dbf_rel[2] = {0.0, 0.0};
  const double targets[2] = {7.0, 11.0};
  for (int i = 0; i < 2; ++i) {
    const double bf_correct = SteadyStateBaseFlow(targets[i], kThesisAcid, correct);
    const double bf_listing = SteadyStateBaseFlow(targets[i], kThesisAcid, listing);
    dbf_rel[i] = (bf_listing - bf_correct) / bf_correct;
    const double af3 = DilutedAf(kThesisAcid.af,
                                 listing.wastewater_flow_lpm,
                                 bf_listing,
                                 0.6)[static_cast<int>(Point::kEffluent)];
    dph[i] = ModelPh({.af = af3, .dgf = kThesisAcid.dgf}, EffluentBase(bf_listing, listing), t) -
             targets[i];
  }
  std::cout << "[SteadyStateBaseFlow] kListing: pH 7: BF " << dbf_rel[0] << " relative, pH "
            << dph[0] << "; pH 11: BF " << dbf_rel[1] << " relative, pH " << dph[1] << "\n";
  // The factor exactly: Kw 10^p / (bc + 10^-p - Kw 10^p).
  const double kw = model::WaterIonProduct(t);
  for (int i = 0; i < 2; ++i) {
    const double up = std::pow(10.0, targets[i]);
    const double dn = std::pow(10.0, -targets[i]);
    const double expected = -kw * up / (0.1 + dn);
    // bf_listing - bf_correct cancels ~6 digits at pH 7 (a 1e-6 difference of two ~1.1
    // L/min flows), leaving ~1e-10 of the factor.
    constexpr double kFactorRelTol = 1e-8;
    EXPECT_NEAR(dbf_rel[i], expected, kFactorRelTol * std::abs(expected));
  }
  // Negligible at pH 7: far below the pH meter's noise (sd 0.12 pH [SPEC 1.3]).
  constexpr double kNegligiblePh = 0.01;
  constexpr double kNegligibleFlowRel = 1e-5;  // Kw 10^7 / bc = 1e-6 expected
  EXPECT_LT(std::abs(dph[0]), kNegligiblePh);
  EXPECT_LT(std::abs(dbf_rel[0]), kNegligibleFlowRel);
  // Not negligible at pH 11: the listing under-doses base, the effluent stays below target.
  constexpr double kSignificantPh = 0.05;
  constexpr double kSignificantFlowRel = 1e-3;  // Kw 10^11 / bc = 1e-2 expected
  EXPECT_LT(dph[1], -kSignificantPh);
  EXPECT_LT(dbf_rel[1], -kSignificantFlowRel);
  EXPECT_GT(std::abs(dph[1]), 10.0 * std::abs(dph[0]));
}

TEST(SteadyStateBaseFlow, ListingMatchesTheSsinvFormulaWithKwZeroInTheDenominator) {
  const SsinvInputs in{.wastewater_flow_lpm = 2.0,
                       .temperature_k = 310.0,
                       .base_concentration = 0.1,
                       .denominator = SsinvDenominator::kListing};
  const double ka = model::DissociationConstant(kThesisAcid.dgf, in.temperature_k);
  const double kw = model::WaterIonProduct(in.temperature_k);
  for (double p : {4.0, 7.0, 9.5, 11.0}) {
    const double up = std::pow(10.0, p);
    const double dn = std::pow(10.0, -p);
    // BF = AF [Af Ka 10^p / (Ka 10^p + 1) + Kw 10^p - 10^-p] / (10^-p + bc)  [SPEC 2.1]
    const double expected = in.wastewater_flow_lpm *
                            (kThesisAcid.af * ka * up / (ka * up + 1.0) + kw * up - dn) /
                            (dn + in.base_concentration);
    constexpr double kRelTol = 1e-14;  // another order of the same operations
    EXPECT_NEAR(SteadyStateBaseFlow(p, kThesisAcid, in) / expected, 1.0, kRelTol) << "pH " << p;
  }
}

TEST(FictitiousKa, RoundTripThroughModelPhGivesBackKa) {
  // Ka_f = h (C + e) / (Af - C - e) [W89 Eq. 3.4.11] evaluated at the pH the model predicts
  // must return Ka = exp(-dGf / (R T)). Its rounding: h to ~1e-15 from the pH, and the
  // denominator Af - C - e cancels at most a factor ~10 on this grid (e <= 0.9 Af).
  constexpr double kKaRelTol = 1e-12;
  double worst = 0.0;
  for (double af : {0.01, 0.0555, 0.2}) {
    for (double dgf : {3000.0, 4750.0, 7000.0, 9000.0}) {
      for (double t : {278.0, 298.0, 328.0}) {
        for (double fraction : {0.0, 0.1, 0.5, 0.9}) {
          const double e = fraction * af;
          const double ph = ModelPh({.af = af, .dgf = dgf}, e, t);
          const double ka = model::DissociationConstant(dgf, t);
          const double rel = std::abs(FictitiousKa(ph, e, af, t) / ka - 1.0);
          EXPECT_LE(rel, kKaRelTol) << "Af " << af << " dGf " << dgf << " T " << t << " e " << e;
          worst = std::max(worst, rel);
        }
      }
    }
  }
  std::cout << "[FictitiousKa] worst relative error of the round trip " << worst << "\n";
}

TEST(ModelPh, IsTheRigorousEquilibriumOfOneWeakAcidWithBase) {
  // No strong acid and no salt: Eq. 3.4.11 is f1, f2 of SPEC 1.1 with alpha = gamma = 0.
  for (double e : {0.0, 0.01, 0.05, 0.06, 0.1}) {
    const model::Composition c{.weak_acid = kThesisAcid.af, .base = e};
    EXPECT_EQ(ModelPh(kThesisAcid, e, 298.0), model::SolveSpeciation(c, kThesisAcid.dgf, 298.0).ph);
  }
  // More base, higher pH.
  EXPECT_LT(ModelPh(kThesisAcid, 0.05, 298.0), ModelPh(kThesisAcid, 0.06, 298.0));
}

TEST(DilutedAf, DilutesByTheFlowsAtEachPoint) {
  // Af_1 = Af, Af_2 = Af AF / (AF + split BF), Af_3 = Af AF / (AF + BF)  [SPEC 2.1]
  const auto af = DilutedAf(0.0555, 2.0, 1.11, 0.6);
  EXPECT_DOUBLE_EQ(af[static_cast<int>(Point::kInfluent)], 0.0555);
  EXPECT_DOUBLE_EQ(af[static_cast<int>(Point::kMidpoint)], 0.0555 * 2.0 / (2.0 + 0.6 * 1.11));
  EXPECT_DOUBLE_EQ(af[static_cast<int>(Point::kEffluent)], 0.0555 * 2.0 / 3.11);
  // By hand: 0.0555 * 2 / 2.666 = 0.04163540885..., 0.0555 * 2 / 3.11 = 0.03569131833...
  constexpr double kPrintedDigitsTol = 1e-11;  // the 11 printed digits
  EXPECT_NEAR(af[1], 0.04163540885, kPrintedDigitsTol);
  EXPECT_NEAR(af[2], 0.03569131833, kPrintedDigitsTol);
}

TEST(DilutedAf, NoBaseFlowLeavesAfAndTheSplitSelectsMidpointDilution) {
  const auto none = DilutedAf(0.0555, 2.0, 0.0, 0.6);
  for (double v : none) EXPECT_EQ(v, 0.0555);
  const auto all_in_mixer_1 = DilutedAf(0.0555, 2.0, 1.0, 1.0);
  EXPECT_EQ(all_in_mixer_1[1], all_in_mixer_1[2]);
  const auto all_in_mixer_2 = DilutedAf(0.0555, 2.0, 1.0, 0.0);
  EXPECT_EQ(all_in_mixer_2[1], 0.0555);
}

TEST(EffluentBase, IsBaseConcentrationTimesFlowFraction) {
  const SsinvInputs in{.wastewater_flow_lpm = 2.0, .base_concentration = 0.1};
  EXPECT_DOUBLE_EQ(EffluentBase(1.11, in), 0.1 * 1.11 / 3.11);
  EXPECT_EQ(EffluentBase(0.0, in), 0.0);
  // PMBC.BAS's initial ebase3 = 0.03569131832797428 is this with BF = 1.11, AF = 2.0.
  constexpr double kListingDigitsTol = 1e-16;
  EXPECT_NEAR(EffluentBase(1.11, in), 0.03569131832797428, kListingDigitsTol);
}

}  // namespace
}  // namespace pmbc::estimation
