// Batch fits (EstimateObservations) and fits with a parameter held (FitWithHeldParameter):
// the same fit as Estimate on the controller's three readings, exact recovery from readings
// at several temperatures, and the profile's anchor at the full fit.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/estimator_ceres.hpp"
#include "estimation/fictitious_acid.hpp"

namespace pmbc::estimation {
namespace {

// Readings of the step scenario's first composition as the controller fitted them at
// t = 84.2 s, seed 747 (the bm_estimator data).
EstimationData ControllerReadings() {
  EstimationData d;
  d.ph = {2.4376, 3.9702, 7.0123};
  d.base = {0.0, 0.0248, 0.0355};
  d.influent_temperature_k = 298.4;
  d.effluent_temperature_k = 298.1;
  d.wastewater_flow_lpm = 2.003;
  d.base_flow_lpm = 1.104;
  d.split = 0.6;
  return d;
}

class SameFit : public ::testing::TestWithParam<ResidualKind> {};

TEST_P(SameFit, ObservationsOfTheThreeReadingsGiveEstimateBitForBit) {
  EstimatorOptions o;
  o.residual = GetParam();
  o.weights = {0.1, 0.4, 0.5};
  const EstimationData d = ControllerReadings();
  const EstimationResult a = Estimate(d, o);
  const auto obs = Observations(d, o.weights);
  const EstimationResult b = EstimateObservations(obs, o);
  ASSERT_EQ(a.status, EstimationStatus::kConverged);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.acid.af, b.acid.af);
  EXPECT_EQ(a.acid.dgf, b.acid.dgf);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.temperature_k, b.temperature_k);
  EXPECT_EQ(a.covariance.af_standard_error, b.covariance.af_standard_error);
  EXPECT_EQ(a.covariance.dgf_standard_error, b.covariance.dgf_standard_error);
}

INSTANTIATE_TEST_SUITE_P(Residuals,
                         SameFit,
                         ::testing::Values(ResidualKind::kInvertedEquilibrium, ResidualKind::kPh),
                         [](const auto& info) { return ToString(info.param); });

// Exact readings of a single weak acid titrated with 0.1 M base (dilution 1 - e/bc), at
// temperatures 290-310 K: the batch fit recovers it with either residual.
TEST(EstimateObservations, RecoversASingleWeakAcidFromReadingsAtSeveralTemperatures) {
  constexpr double kRelTol = 1e-8;  // both residuals are exact at the truth
  const FictitiousAcid truth{.af = 0.04, .dgf = 5600.0};
  std::vector<Observation> obs;
  for (int i = 0; i < 12; ++i) {
    const double e = 0.003 * i;
    const double dilution = 1.0 - e / 0.1;
    const double t = 290.0 + 20.0 * i / 11.0;
    obs.push_back({.ph = ModelPh({.af = truth.af * dilution, .dgf = truth.dgf}, e, t),
                   .base = e,
                   .dilution = dilution,
                   .temperature_k = t});
  }
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    EstimatorOptions o;
    o.residual = kind;
    const EstimationResult r = EstimateObservations(obs, o);
    ASSERT_EQ(r.status, EstimationStatus::kConverged) << ToString(kind) << ": " << r.message;
    EXPECT_NEAR(r.acid.af, truth.af, kRelTol * truth.af) << ToString(kind);
    EXPECT_NEAR(r.acid.dgf, truth.dgf, kRelTol * truth.dgf) << ToString(kind);
    EXPECT_DOUBLE_EQ(r.temperature_k, 300.0);  // the midrange
  }
}

TEST(FitWithHeldParameter, AtTheFullFitsValueGivesTheFullFitsCost) {
  constexpr double kCostTol = 1e-10;  // the held fit restarts at the optimum
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  const auto obs = Observations(ControllerReadings(), o.weights);
  const EstimationResult full = EstimateObservations(obs, o);
  ASSERT_TRUE(full.usable());
  for (FitParameter p : {FitParameter::kAf, FitParameter::kDgf}) {
    FictitiousAcid start = full.acid;
    if (p == FitParameter::kDgf) start.af *= 1.3;  // the free one away from its optimum
    if (p == FitParameter::kAf) start.dgf += 200.0;
    const HeldFit h = FitWithHeldParameter(obs, o, p, start);
    ASSERT_TRUE(h.ok);
    EXPECT_NEAR(h.cost, full.cost, kCostTol);
    // Held elsewhere, the cost is higher.
    FictitiousAcid away = full.acid;
    if (p == FitParameter::kDgf) away.dgf += 300.0;
    if (p == FitParameter::kAf) away.af *= 1.2;
    const HeldFit hw = FitWithHeldParameter(obs, o, p, away);
    ASSERT_TRUE(hw.ok);
    EXPECT_GT(hw.cost, full.cost + 1.0);
  }
}

TEST(EstimateObservations, RejectsNoReadingsAndNegativeWeights) {
  const EstimatorOptions o;
  EXPECT_THROW((void)EstimateObservations({}, o), std::invalid_argument);
  const std::vector<Observation> obs = {{.ph = 3.0, .weight = -1.0}};
  EXPECT_THROW((void)EstimateObservations(obs, o), std::invalid_argument);
}

TEST(EstimateObservations, InvalidReadingIsAFailedFitNamingIt) {
  const std::vector<Observation> obs = {{.ph = 3.0}, {.ph = 5.0, .base = -0.01}};
  const EstimationResult r = EstimateObservations(obs, EstimatorOptions{});
  EXPECT_EQ(r.status, EstimationStatus::kFailed);
  EXPECT_NE(r.message.find("reading 2"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace pmbc::estimation
