// The per-step fit (EstimateStep: TinySolver inside the box, Estimate as the fallback):
// the same outcome as Estimate in every case of Outcomes.*, and why it fell back.
#include "estimation/estimator_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "estimation/estimator_ceres.hpp"

namespace pmbc::estimation {
namespace {

// The readings the base-case controller fitted at t = 84.2 s, seed 747 (bm_estimator.cpp).
EstimationData OperatingPoint() {
  return EstimationData{.ph = {2.65798577, 3.929910745, 6.789350871},
                        .base = {0.0, 0.02497428002, 0.03568414478},
                        .influent_temperature_k = 298.0,
                        .effluent_temperature_k = 298.0,
                        .wastewater_flow_lpm = 2.0,
                        .base_flow_lpm = 1.11,
                        .split = 0.6};
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

struct Outcome {
  EstimationResult step, full;
  StepFallback why = StepFallback::kNone;
};

Outcome Both(const EstimationData& d, const EstimatorOptions& o, const FictitiousAcid& start) {
  Outcome out;
  out.step = EstimateStep(d, o, start, &out.why);
  out.full = Estimate(d, o, start);
  return out;
}

TEST(EstimateStep, InsideTheBoxTinySolverGivesTheFullSolversAnswer) {
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    EstimatorOptions o;
    o.residual = kind;
    o.compute_covariance = false;
    const Outcome b = Both(OperatingPoint(), o, kInitialAcid);
    EXPECT_EQ(b.why, StepFallback::kNone) << ToString(kind);
    EXPECT_EQ(b.step.status, EstimationStatus::kConverged) << b.step.message;
    EXPECT_EQ(b.step.termination, "CONVERGENCE");
    EXPECT_EQ(b.step.closed_form_start, b.full.closed_form_start);
    EXPECT_EQ(b.step.start.af, b.full.start.af);
    EXPECT_LE(Rel(b.step.acid.af, b.full.acid.af), 1e-9) << ToString(kind);
    EXPECT_LE(Rel(b.step.acid.dgf, b.full.acid.dgf), 1e-9) << ToString(kind);
    EXPECT_LE(b.step.cost, b.full.cost * (1.0 + 1e-12));
    EXPECT_LE(Rel(b.step.covariance.singular_value_ratio, b.full.covariance.singular_value_ratio),
              1e-6);
    EXPECT_FALSE(b.step.covariance.computed);
  }
}

TEST(EstimateStep, TheCovarianceWhenAskedIsEstimatesAtTheSolution) {
  EstimatorOptions o;
  o.residual = ResidualKind::kInvertedEquilibrium;
  o.compute_covariance = true;
  const Outcome b = Both(OperatingPoint(), o, kInitialAcid);
  EXPECT_EQ(b.why, StepFallback::kNone);
  ASSERT_TRUE(b.step.covariance.computed);
  EXPECT_LE(Rel(b.step.covariance.af_standard_error, b.full.covariance.af_standard_error), 1e-8);
  EXPECT_LE(Rel(b.step.covariance.dgf_standard_error, b.full.covariance.dgf_standard_error), 1e-8);
}

TEST(EstimateStep, ABoundMetFallsBackToTheFullSolver) {
  // Strongly acid readings without base want dGf < 0 (Outcomes.ReadingsThatCallFor...).
  EstimationData d;
  d.ph = {0.5, 0.6, 0.7};
  d.base = {0.0, 0.0, 0.0};
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    EstimatorOptions o;
    o.residual = kind;
    const Outcome b = Both(d, o, kInitialAcid);
    EXPECT_TRUE(b.why == StepFallback::kLeftBox || b.why == StepFallback::kOnBound)
        << ToString(kind) << ": " << ToString(b.why);
    EXPECT_EQ(b.step.status, EstimationStatus::kOnBound) << b.step.message;
    EXPECT_EQ(b.step.acid.dgf, b.full.acid.dgf);
    EXPECT_EQ(b.step.message, b.full.message);
  }
}

TEST(EstimateStep, OtherOutcomesAreEstimates) {
  const EstimationData good = OperatingPoint();
  {
    EstimatorOptions o;  // one point with weight: rank-deficient
    o.weights = {0.0, 0.0, 1.0};
    const Outcome b = Both(good, o, kInitialAcid);
    EXPECT_EQ(b.step.status, EstimationStatus::kRankDeficient) << b.step.message;
    EXPECT_EQ(b.step.status, b.full.status);
  }
  {
    EstimationData d = good;  // invalid data
    d.ph[1] = std::numeric_limits<double>::quiet_NaN();
    const Outcome b = Both(d, EstimatorOptions{}, kInitialAcid);
    EXPECT_EQ(b.why, StepFallback::kInvalidData);
    EXPECT_EQ(b.step.status, EstimationStatus::kFailed);
    EXPECT_EQ(b.step.message, b.full.message);
  }
  {
    EstimatorOptions o;  // a robust loss: TinySolver has none
    o.loss = LossKind::kHuber;
    const Outcome b = Both(good, o, kInitialAcid);
    EXPECT_EQ(b.why, StepFallback::kRobustLoss);
    EXPECT_EQ(b.step.acid.af, b.full.acid.af);
  }
  {
    EstimatorOptions o;  // the iteration cap
    o.residual = ResidualKind::kPh;
    o.start = StartKind::kGiven;
    o.max_iterations = 1;
    const Outcome b = Both(good, o, FictitiousAcid{.af = 0.03, .dgf = 7000.0});
    EXPECT_EQ(b.why, StepFallback::kNotConverged);
    EXPECT_EQ(b.step.status, b.full.status);
    EXPECT_EQ(b.step.termination, b.full.termination);
  }
  EstimatorOptions bad;
  bad.ph_sd = -1.0;
  EXPECT_THROW((void)EstimateStep(good, bad), std::invalid_argument);
}

}  // namespace
}  // namespace pmbc::estimation
