// Identifiability: profile-likelihood intervals against Wald intervals where the problem is
// nearly linear, readings on one plateau of the curve are not identifiable, and the map's
// cells (reachable positions, the operating point solved for).
#include "estimation/identifiability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/estimator_study.hpp"
#include "estimation/fictitious_acid.hpp"

namespace pmbc::estimation {
namespace {

// Exact readings of one weak acid (Af 0.05 mol/L, dGf 5000 cal/mol) titrated with 0.1 M base
// from e_min to e_max [mol/L], the acid diluted by 1 - e/0.1.
std::vector<Observation> Titration(double e_min, double e_max, int n) {
  std::vector<Observation> obs;
  for (int i = 0; i < n; ++i) {
    const double e = n > 1 ? e_min + (e_max - e_min) * i / (n - 1) : e_min;
    const double dil = 1.0 - e / 0.1;
    obs.push_back({.ph = ModelPh({.af = 0.05 * dil, .dgf = 5000.0}, e, 298.0),
                   .base = e,
                   .dilution = dil,
                   .temperature_k = 298.0});
  }
  return obs;
}

TEST(Profile, MatchesTheWaldIntervalThroughTheBuffer) {
  // Twelve readings through the buffer region (pH 2.5-5): the deviance is nearly quadratic,
  // so the profile interval is +-1.96 SE (measured: 0.06 % wider for dGf, 2.4 % for Af).
  constexpr double kWidthRelTol = 0.05;
  const std::vector<Observation> obs = Titration(0.0, 0.045, 12);
  const Identifiability id = AssessIdentifiability(obs, 0.0785584);
  ASSERT_TRUE(id.identifiable) << id.reason;
  const double se = id.fit.covariance.dgf_standard_error;
  EXPECT_NEAR(id.dgf.upper - id.dgf.lower, 2.0 * kZ95 * se, kWidthRelTol * 2.0 * kZ95 * se);
  EXPECT_LT(id.dgf.lower, 5000.0);
  EXPECT_GT(id.dgf.upper, 5000.0);
  const double se_af = id.fit.covariance.af_standard_error;
  EXPECT_NEAR(id.af.upper - id.af.lower, 2.0 * kZ95 * se_af, kWidthRelTol * 2.0 * kZ95 * se_af);
  EXPECT_LT(id.af.lower, 0.05);
  EXPECT_GT(id.af.upper, 0.05);
}

TEST(Identifiability, ReadingsOnTheAcidPlateauAreNotIdentifiable) {
  // pH 2.5-2.8: the lower portion of the curve only (W89 6.2). The data do not bound Af.
  const Identifiability id = AssessIdentifiability(Titration(0.0, 0.004, 6), 0.0785584);
  EXPECT_FALSE(id.identifiable);
  EXPECT_TRUE(id.af.upper_at_bound || id.dgf.lower_at_bound || id.dgf.upper_at_bound);
  EXPECT_NE(id.reason.find("reaches the box"), std::string::npos) << id.reason;
}

TEST(Identifiability, ReadingsOnTheBasePlateauAreNotIdentifiable) {
  // pH 12-12.4, base in excess: Af is fixed by the base balance, dGf by nothing.
  const Identifiability id = AssessIdentifiability(Titration(0.06, 0.08, 6), 0.0785584);
  EXPECT_FALSE(id.identifiable);
  EXPECT_NE(id.reason.find("dGf"), std::string::npos) << id.reason;
}

TEST(Identifiability, OneReadingIsNotIdentifiable) {
  const Identifiability id = AssessIdentifiability(Titration(0.02, 0.02, 1), 0.0785584);
  EXPECT_FALSE(id.identifiable);
  EXPECT_FALSE(id.reason.empty());
}

TEST(Profile, NeedsThePhResidual) {
  const std::vector<Observation> obs = Titration(0.0, 0.045, 5);
  EstimatorOptions o;
  const EstimationResult r = EstimateObservations(obs, o);
  EXPECT_THROW((void)ProfileLikelihoodInterval(obs, o, r, FitParameter::kDgf),
               std::invalid_argument);
}

TEST(IdentifiabilityMap, SolvesTheOperatingPointAndSkipsUnreachableCells) {
  constexpr double kPhTol = 1e-9;
  IdentifiabilityOptions o;
  o.mid_ph = {2.5, 4.0, 8.0};
  o.out_ph = {3.0, 7.0};
  const std::vector<IdentifiabilityCell> cells = IdentifiabilityMap(o);
  ASSERT_EQ(cells.size(), 6u);
  // Order: effluent position, then midpoint.
  const IdentifiabilityCell& plateau = cells[0];  // mid 2.5, out 3
  const IdentifiabilityCell& thesis = cells[4];   // mid 4, out 7
  const IdentifiabilityCell& above = cells[2];    // mid 8 > out 3
  EXPECT_FALSE(above.reachable);
  ASSERT_TRUE(thesis.reachable);
  EXPECT_NEAR(thesis.readings.ph[1], 4.0, kPhTol);
  EXPECT_NEAR(thesis.readings.ph[2], 7.0, kPhTol);
  EXPECT_TRUE(thesis.assessment.identifiable) << thesis.assessment.reason;
  // The set point from readings around pH 7 is the true one to 1e-5 relative; from the acid
  // plateau the model extrapolates and misses it by 35 %.
  EXPECT_LT(std::abs(thesis.bf_sp_error_lpm / thesis.true_bf_lpm), 1e-5);
  ASSERT_TRUE(plateau.reachable);
  EXPECT_FALSE(plateau.assessment.identifiable);
  EXPECT_GT(std::abs(plateau.bf_sp_error_lpm / plateau.true_bf_lpm), 0.2);
}

}  // namespace
}  // namespace pmbc::estimation
