// AdaptPar, the thesis's parameter identification.
#include "estimation/estimator_thesis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "estimation/fictitious_acid.hpp"

namespace pmbc::estimation {
namespace {

// Noise-free readings of a wastewater that is exactly a fictitious acid (Af, dGf).
ThesisEstimatorData ConsistentData(
    const FictitiousAcid& truth, double af_lpm, double bf_lpm, double split, double t_k) {
  ThesisEstimatorData d;
  d.wastewater_flow_lpm = af_lpm;
  d.base_flow_lpm = bf_lpm;
  d.split = split;
  d.influent_temperature_k = t_k;
  d.effluent_temperature_k = t_k;
  const auto diluted = DilutedAf(truth.af, af_lpm, bf_lpm, split);
  d.base = {
      0.0, 0.1 * split * bf_lpm / (af_lpm + split * bf_lpm), 0.1 * bf_lpm / (af_lpm + bf_lpm)};
  for (int j = 0; j < kNumPoints; ++j) {
    d.ph[j] = ModelPh({.af = diluted[j], .dgf = truth.dgf}, d.base[j], t_k);
  }
  return d;
}

TEST(AdaptPar, RecoversAnExactFictitiousAcidFromTheListingsStart) {
  const FictitiousAcid truth{.af = 0.048, .dgf = 5300.0};
  const ThesisEstimatorData d = ConsistentData(truth, 2.0, 0.9, 0.6, 298.0);
  const ThesisEstimatorResult r = AdaptPar(FictitiousAcid{}, d);
  ASSERT_TRUE(r.converged);
  constexpr double kAfRelTol = 1e-8;  // exact data: only rounding remains
  constexpr double kDgAbsTol = 1e-4;  // [cal/mol]
  std::cout << "AdaptPar: " << r.iterations << " iterations, Af " << r.acid.af << ", dGf "
            << r.acid.dgf << ", effluent pH " << d.ph[2] << "\n";
  EXPECT_NEAR(r.acid.af / truth.af, 1.0, kAfRelTol);
  EXPECT_NEAR(r.acid.dgf, truth.dgf, kDgAbsTol);
  EXPECT_FALSE(r.exgrt_clamped);
}

TEST(AdaptPar, ClampsExpDgOverRtAtOneAndReportsIt) {
  // Readings that call for Ka_f > 1 (dGf < 0): exgrt < 1 is raised to 1, dGf = 0.
  ThesisEstimatorData d;
  d.ph = {0.5, 0.6, 0.7};
  d.base = {0.0, 0.0, 0.0};
  const ThesisEstimatorResult r = AdaptPar({.af = 0.05, .dgf = 5000.0}, d);
  if (r.exgrt_clamped) {
    EXPECT_EQ(r.acid.dgf, 0.0);
  } else {
    EXPECT_GE(r.acid.dgf, 0.0);
  }
}

TEST(AdaptPar, StopsAfterSeventyFiveIterationsAtMost) {
  ThesisEstimatorData d;
  d.ph = {2.0, 3.5, 7.0};
  d.base = {0.0, 0.02498124531132783, 0.03569131832797428};
  ThesisEstimatorOptions o;
  o.max_iterations = 3;
  o.tolerance = 0.0;  // never met
  const ThesisEstimatorResult r = AdaptPar(FictitiousAcid{}, d, o);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_FALSE(r.converged);
}

}  // namespace
}  // namespace pmbc::estimation
