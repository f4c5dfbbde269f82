// The Ceres estimator of the fictitious acid: exact recovery, agreement with AdaptPar on
// the thesis's residual, standard errors against a Monte Carlo spread, every outcome.
#include "estimation/estimator_ceres.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <vector>

#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "estimation/residuals.hpp"
#include "model/random.hpp"
#include "model/units.hpp"
#include "model/water.hpp"

namespace pmbc::estimation {
namespace {

// Noise-free readings of a wastewater that is exactly the fictitious acid `truth`, at one
// temperature (the fit's), with the listing's dilution and the steady-state base e_i.
EstimationData ConsistentData(const FictitiousAcid& truth,
                              double af_lpm = 2.0,
                              double bf_lpm = 0.9,
                              double split = 0.6,
                              double t_k = 298.0) {
  EstimationData d;
  d.wastewater_flow_lpm = af_lpm;
  d.base_flow_lpm = bf_lpm;
  d.split = split;
  d.influent_temperature_k = t_k;
  d.effluent_temperature_k = t_k;
  const auto diluted = DilutedAf(truth.af, af_lpm, bf_lpm, split);
  d.base = {
      0.0, 0.1 * split * bf_lpm / (af_lpm + split * bf_lpm), 0.1 * bf_lpm / (af_lpm + bf_lpm)};
  for (std::size_t j = 0; j < kNumPoints; ++j) {
    d.ph[j] = ModelPh({.af = diluted[j], .dgf = truth.dgf}, d.base[j], t_k);
  }
  return d;
}

// Gaussian numbers by Box-Muller over PCG64 (fixed seed): deterministic on every platform.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = 0.0;
    while (u1 <= 0.0) u1 = rng_.Uniform();
    const double u2 = rng_.Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  model::Pcg64Random rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// The listing's start (afic, gfic) and a base flow near the 60/40 steady state.
const FictitiousAcid kTruth{.af = 0.048, .dgf = 5300.0};

struct Case {
  FictitiousAcid truth;
  double bf_lpm;
};

// Readable test names under ctest (gtest_discover_tests prints the parameter).
void PrintTo(const Case& c, std::ostream* os) {
  *os << "af" << c.truth.af << "_dgf" << c.truth.dgf << "_bf" << c.bf_lpm;
}

class ExactRecovery : public ::testing::TestWithParam<Case> {};

TEST_P(ExactRecovery, InvertedResidualRecoversKnownParameters) {
  const Case c = GetParam();
  const EstimationData d = ConsistentData(c.truth, 2.0, c.bf_lpm);
  const EstimationResult r = Estimate(d, EstimatorOptions{});
  ASSERT_EQ(r.status, EstimationStatus::kConverged) << r.message;
  constexpr double kRelTol = 1e-8;  // noise-free data: only rounding remains (issue 7)
  EXPECT_NEAR(r.acid.af / c.truth.af, 1.0, kRelTol);
  EXPECT_NEAR(r.acid.dgf / c.truth.dgf, 1.0, kRelTol);
  EXPECT_TRUE(r.closed_form_start);
}

TEST_P(ExactRecovery, PhResidualRecoversKnownParametersFromAFarStart) {
  const Case c = GetParam();
  const EstimationData d = ConsistentData(c.truth, 2.0, c.bf_lpm);
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  o.start = StartKind::kGiven;
  // 30 % below in Af, 25 % above in dGf
  const FictitiousAcid start{.af = 0.7 * c.truth.af, .dgf = 1.25 * c.truth.dgf};
  const EstimationResult r = Estimate(d, o, start);
  ASSERT_EQ(r.status, EstimationStatus::kConverged) << r.message;
  constexpr double kRelTol = 1e-8;  // noise-free data: only rounding remains (issue 7)
  EXPECT_NEAR(r.acid.af / c.truth.af, 1.0, kRelTol);
  EXPECT_NEAR(r.acid.dgf / c.truth.dgf, 1.0, kRelTol);
  EXPECT_FALSE(r.closed_form_start);
  std::cout << "pH residual, far start: " << r.message << ", effluent pH " << d.ph[2] << "\n";
}

TEST_P(ExactRecovery, ClosedFormStartIsTheInvertedMinimiser) {
  const Case c = GetParam();
  const EstimationData d = ConsistentData(c.truth, 2.0, c.bf_lpm);
  const auto s = ClosedFormStart(d, {1.0, 1.0, 1.0});
  ASSERT_TRUE(s.has_value());
  constexpr double kRelTol = 1e-8;
  const double exgrt = std::exp(c.truth.dgf / (model::kGasConstant * 298.0));
  EXPECT_NEAR(s->af / c.truth.af, 1.0, kRelTol);
  EXPECT_NEAR(s->exgrt / exgrt, 1.0, kRelTol);
}

INSTANTIATE_TEST_SUITE_P(
    FictitiousAcids,
    ExactRecovery,
    ::testing::Values(Case{kTruth, 0.9},
                      Case{{.af = 0.0555, .dgf = 4750.0}, 1.11},  // the listing's start
                      Case{{.af = 0.03, .dgf = 7000.0}, 0.6},     // section 6.2's second phase
                      Case{{.af = 0.06, .dgf = 6000.0}, 1.2}));   // ... its third

TEST(EstimatorCeres, DifferentWeightScalesGiveTheSameFit) {
  // Weights are normalised to mean 1: 1/3 each (the listing) and 1 each are the same fit.
  EstimationData d = ConsistentData(kTruth);
  d.ph[1] += 0.05;  // inconsistent data, so the weights matter
  EstimatorOptions a;
  a.weights = {0.333333, 0.333333, 0.333333};
  EstimatorOptions b;
  b.weights = {1.0, 1.0, 1.0};
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    a.residual = b.residual = kind;
    const EstimationResult ra = Estimate(d, a);
    const EstimationResult rb = Estimate(d, b);
    ASSERT_EQ(ra.status, EstimationStatus::kConverged) << ra.message;
    ASSERT_EQ(rb.status, EstimationStatus::kConverged) << rb.message;
    constexpr double kRelTol = 1e-10;  // the same problem up to rounding of the weights
    EXPECT_NEAR(ra.acid.af / rb.acid.af, 1.0, kRelTol) << ToString(kind);
    EXPECT_NEAR(ra.acid.dgf / rb.acid.dgf, 1.0, kRelTol) << ToString(kind);
  }
}

TEST(EstimatorCeres, RepeatedFitsAreBitIdentical) {
  EstimationData d = ConsistentData(kTruth);
  d.ph = {d.ph[0] + 0.03, d.ph[1] - 0.07, d.ph[2] + 0.11};
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  const EstimationResult a = Estimate(d, o);
  const EstimationResult b = Estimate(d, o);
  EXPECT_EQ(a.acid.af, b.acid.af);
  EXPECT_EQ(a.acid.dgf, b.acid.dgf);
  EXPECT_EQ(a.covariance.covariance, b.covariance.covariance);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(EstimatorCeres, CeresMinimisesTheThesisResidualNoWorseThanAdaptPar) {
  // On inconsistent data, Ceres's S at its solution is below S at AdaptPar's (whose
  // stationarity equations are not exactly dS = 0). Ceres's cost is 0.5 sum (sqrt(w') r)^2.
  EstimationData d = ConsistentData({.af = 0.0555, .dgf = 4750.0}, 2.0, 1.11);
  d.ph = {d.ph[0] - 0.2, d.ph[1] + 0.3, 7.0};
  const ThesisEstimatorResult t = AdaptPar(FictitiousAcid{}, d);
  ASSERT_TRUE(t.converged);
  EstimatorOptions o;
  const EstimationResult c = Estimate(d, o);
  ASSERT_EQ(c.status, EstimationStatus::kConverged) << c.message;
  EstimatorOptions at_thesis = o;
  at_thesis.start = StartKind::kGiven;
  at_thesis.max_iterations = 0;  // evaluate only
  const EstimationResult s = Estimate(d, at_thesis, t.acid);
  EXPECT_LE(c.cost, s.initial_cost);
  EXPECT_LT(c.cost, s.initial_cost * (1.0 + 1e-12));
}

// --- Standard errors against a Monte Carlo spread ------------------------------------------

struct McCase {
  FictitiousAcid truth;
  double bf_lpm;
  ResidualKind residual = ResidualKind::kPh;
  std::array<double, kNumPoints> weights = {1.0, 1.0, 1.0};
};

void PrintTo(const McCase& c, std::ostream* os) {
  *os << ToString(c.residual) << "_af" << c.truth.af << "_dgf" << c.truth.dgf << "_bf" << c.bf_lpm
      << "_w" << c.weights[0] << "_" << c.weights[1] << "_" << c.weights[2];
}

class StandardErrors : public ::testing::TestWithParam<McCase> {};

// The spread of the fits to kMcFits noisy copies of the readings [the estimates' units].
constexpr int kMcFits = 2000;
// The noise: a tenth of the filtered readings' sd, so that the titration curve is linear on
// its scale and the first-order covariance must match the spread to the sampling error. (At
// the full sd the curvature makes Af's SE 5-12 % below its spread at these points, for every
// residual and weight set; dGf's 0-3 %. The estimator study's coverage measures that.)
constexpr double kNoiseScale = 0.1;
// |SE at the truth / MC spread - 1| allowed: the sd of kMcFits Gaussian draws has a relative
// sampling error of 1/sqrt(2 (n - 1)) = 1.6 %; 4 of them, 6.3 %. Measured: within 2.7 %. A
// covariance that treats the weights as precisions (raw, (J'WJ)^-1) is 15-18 % off for Af with
// 0.1/0.4/0.5; the raw covariance of the inverted residual (the default before issue 21) is
// 90 to 230 times too small.
constexpr double kSeRelTol = 0.063;

TEST_P(StandardErrors, DefaultCovarianceMatchesMonteCarlo) {
  // Readings with Gaussian noise of sd EstimatorOptions::ph_sd, fitted with the library's
  // default covariance (kPropagated) and the case's residual and weights: the standard errors
  // at the truth against the spread of the fits.
  const McCase c = GetParam();
  const EstimationData d0 = ConsistentData(c.truth, 2.0, c.bf_lpm);
  EstimatorOptions o;
  o.residual = c.residual;
  o.weights = c.weights;
  o.ph_sd = kNoiseScale * kFilteredPhSd;
  const CovarianceResult at_truth = EstimateCovariance(d0, o, c.truth);
  ASSERT_TRUE(at_truth.computed);

  Gaussian noise(20240607);
  std::vector<double> af, dgf;
  for (int k = 0; k < kMcFits; ++k) {
    EstimationData d = d0;
    for (double& ph : d.ph) ph += o.ph_sd * noise.Next();
    const EstimationResult r = Estimate(d, o);
    ASSERT_EQ(r.status, EstimationStatus::kConverged) << "fit " << k << ": " << r.message;
    af.push_back(r.acid.af);
    dgf.push_back(r.acid.dgf);
  }
  const auto spread = [](const std::vector<double>& v) {
    double mean = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
  };
  const double af_ratio = at_truth.af_standard_error / spread(af);
  const double dgf_ratio = at_truth.dgf_standard_error / spread(dgf);
  std::cout << "effluent pH " << d0.ph[2] << ": SE/MC Af " << af_ratio << " (SE "
            << at_truth.af_standard_error << ", MC " << spread(af) << " mol/L), dGf " << dgf_ratio
            << " (SE " << at_truth.dgf_standard_error << ", MC " << spread(dgf) << " cal/mol)\n";
  EXPECT_NEAR(af_ratio, 1.0, kSeRelTol);
  EXPECT_NEAR(dgf_ratio, 1.0, kSeRelTol);
}

constexpr std::array<double, kNumPoints> kUnequal = {0.1, 0.4, 0.5};
INSTANTIATE_TEST_SUITE_P(
    OperatingPoints,
    StandardErrors,
    ::testing::Values(McCase{kTruth, 0.9},                               // pH 5.1
                      McCase{{.af = 0.0555, .dgf = 4750.0}, 1.11},       // 8.0
                      McCase{{.af = 0.03, .dgf = 7000.0}, 0.6},          // 8.7
                      McCase{kTruth, 0.9, ResidualKind::kPh, kUnequal},  //
                      McCase{{.af = 0.03, .dgf = 7000.0}, 0.6, ResidualKind::kPh, kUnequal},
                      McCase{kTruth, 0.9, ResidualKind::kInvertedEquilibrium},  //
                      McCase{
                          {.af = 0.0555, .dgf = 4750.0}, 1.11, ResidualKind::kInvertedEquilibrium},
                      McCase{kTruth, 0.9, ResidualKind::kInvertedEquilibrium, kUnequal}));

TEST(StandardErrors, PropagatedIsRawForThePhResidualWithEqualWeights) {
  // v_i = w_i' = 1: B J'J B = B. With unequal weights they differ; the sandwich of exact data
  // (r_i = 0) is zero.
  const EstimationData d = ConsistentData(kTruth);
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  ASSERT_EQ(o.covariance_scaling, CovarianceScaling::kPropagated);  // the default
  const CovarianceResult propagated = EstimateCovariance(d, o, kTruth);
  o.covariance_scaling = CovarianceScaling::kRaw;
  const CovarianceResult raw = EstimateCovariance(d, o, kTruth);
  ASSERT_TRUE(propagated.computed);
  ASSERT_TRUE(raw.computed);
  EXPECT_NEAR(propagated.af_standard_error, raw.af_standard_error, 1e-10 * raw.af_standard_error);
  EXPECT_NEAR(
      propagated.dgf_standard_error, raw.dgf_standard_error, 1e-10 * raw.dgf_standard_error);
  o.weights = {0.1, 0.4, 0.5};
  const CovarianceResult raw_unequal = EstimateCovariance(d, o, kTruth);
  o.covariance_scaling = CovarianceScaling::kPropagated;
  const CovarianceResult propagated_unequal = EstimateCovariance(d, o, kTruth);
  EXPECT_GT(std::abs(propagated_unequal.af_standard_error / raw_unequal.af_standard_error - 1.0),
            0.05);
  o.covariance_scaling = CovarianceScaling::kSandwich;
  const CovarianceResult sandwich = EstimateCovariance(d, o, kTruth);
  ASSERT_TRUE(sandwich.computed);
  EXPECT_LT(sandwich.af_standard_error, 1e-6 * raw.af_standard_error);
}

TEST(StandardErrors, ResidualVarianceScalingIsZeroOnExactDataAndRawIsNot) {
  // The two conventions: s^2 = 2 cost / (m - 2) vanishes on exact data.
  const EstimationData d = ConsistentData(kTruth);
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  const CovarianceResult raw = EstimateCovariance(d, o, kTruth);
  o.covariance_scaling = CovarianceScaling::kResidualVariance;
  const CovarianceResult scaled = EstimateCovariance(d, o, kTruth);
  ASSERT_TRUE(raw.computed);
  ASSERT_TRUE(scaled.computed);
  EXPECT_EQ(raw.residual_variance, 1.0);
  EXPECT_LT(scaled.residual_variance, 1e-20);
  EXPECT_LT(scaled.af_standard_error, 1e-10 * raw.af_standard_error);
}

TEST(StandardErrors, CeresCovarianceMatchesTheInverseOfJtJ) {
  // (J'J)^-1 by hand from the residual functor's Jacobian (Jets), mapped to (Af, dGf).
  EstimationData d = ConsistentData(kTruth);
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  const CovarianceResult c = EstimateCovariance(d, o, kTruth);
  ASSERT_TRUE(c.computed);
  const double t = 298.0;
  const double kw = model::WaterIonProduct(t);
  const auto dil = DilutedAf(1.0, d.wastewater_flow_lpm, d.base_flow_lpm, d.split);
  const double x[2] = {std::log10(kTruth.af),
                       kTruth.dgf / (model::kGasConstant * t * model::kLn10)};
  Eigen::Matrix<double, 3, 2> jac;
  using Jet = ceres::Jet<double, 2>;
  const Jet xj[2] = {Jet(x[0], 0), Jet(x[1], 1)};
  for (int i = 0; i < 3; ++i) {
    const PhResidual r({.ph = d.ph[i], .base = d.base[i], .dilution = dil[i], .kw = kw}, o.ph_sd);
    Jet out;
    ASSERT_TRUE(r(xj, &out));
    jac.row(i) = out.v.transpose();
  }
  const Eigen::Matrix2d inv = (jac.transpose() * jac).inverse();
  const Eigen::Vector2d tr(kTruth.af * model::kLn10, model::kGasConstant * t * model::kLn10);
  const Eigen::Matrix2d expect = tr.asDiagonal() * inv * tr.asDiagonal();
  constexpr double kRelTol = 1e-9;  // two routes to the same 2x2 inverse
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(c.covariance(i, j) / expect(i, j), 1.0, kRelTol) << i << "," << j;
    }
  }
}

// --- Every outcome -----------------------------------------------------------------------

TEST(Outcomes, ConvergedInsideTheBoxIsConverged) {
  const EstimationResult r = Estimate(ConsistentData(kTruth), EstimatorOptions{});
  EXPECT_EQ(r.status, EstimationStatus::kConverged);
  EXPECT_TRUE(r.usable());
  EXPECT_FALSE(r.bounds.Any());
  EXPECT_EQ(r.termination, "CONVERGENCE");
}

TEST(Outcomes, ReadingsThatCallForKaAboveOneEndOnTheDgfLowerBound) {
  // Strongly acid readings without base: exp(dGf/RT) < 1 would fit (AdaptPar clamps it to
  // 1); Ceres reports CONVERGENCE at dGf = 0, with a large cost: the result says on_bound.
  EstimationData d;
  d.ph = {0.5, 0.6, 0.7};
  d.base = {0.0, 0.0, 0.0};
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    EstimatorOptions o;
    o.residual = kind;
    const EstimationResult r = Estimate(d, o);
    EXPECT_EQ(r.status, EstimationStatus::kOnBound) << ToString(kind) << ": " << r.message;
    EXPECT_EQ(r.termination, "CONVERGENCE");
    EXPECT_TRUE(r.bounds.dgf_lower) << ToString(r.bounds);
    EXPECT_EQ(r.acid.dgf, 0.0);
    EXPECT_FALSE(r.usable());
    std::cout << ToString(kind) << ": " << r.message << "\n";
  }
}

TEST(Outcomes, ATightAfBoxEndsOnTheAfLowerBound) {
  EstimatorOptions o;
  o.bounds.af_min = 0.05;  // the truth is 0.048
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    o.residual = kind;
    const EstimationResult r = Estimate(ConsistentData(kTruth), o);
    EXPECT_EQ(r.status, EstimationStatus::kOnBound) << r.message;
    EXPECT_EQ(ToString(r.bounds), "af_lower") << ToString(kind);
    EXPECT_DOUBLE_EQ(r.acid.af, 0.05);
  }
}

TEST(Outcomes, AfBelowTheBaseInTheEffluentEndsInACorner) {
  // Af held at 0.04 (truth 0.048) leaves less acid than base at the effluent: the fit then
  // wants Ka_f > 1 too, and both bounds are reported.
  EstimatorOptions o;
  o.bounds.af_max = 0.04;
  const EstimationResult r = Estimate(ConsistentData(kTruth), o);
  EXPECT_EQ(r.status, EstimationStatus::kOnBound) << r.message;
  EXPECT_EQ(ToString(r.bounds), "af_upper,dgf_lower");
}

TEST(Outcomes, OnePointWithWeightIsRankDeficient) {
  EstimatorOptions o;
  o.weights = {0.0, 0.0, 1.0};
  const EstimationResult r = Estimate(ConsistentData(kTruth), o, kTruth);
  EXPECT_EQ(r.status, EstimationStatus::kRankDeficient) << r.message;
  EXPECT_EQ(r.points, 1);
  EXPECT_FALSE(r.closed_form_start);  // the 2x2 start is singular: the given start is used
  EXPECT_FALSE(r.covariance.computed);
}

TEST(Outcomes, ThreeIdenticalReadingsWithoutDilutionAreRankDeficient) {
  // No base flow: no dilution and e = 0 everywhere; identical readings give parallel rows.
  EstimationData d;
  d.ph = {2.5, 2.5, 2.5};
  d.base = {0.0, 0.0, 0.0};
  d.base_flow_lpm = 0.0;
  for (ResidualKind kind : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    EstimatorOptions o;
    o.residual = kind;
    const EstimationResult r = Estimate(d, o);
    EXPECT_EQ(r.status, EstimationStatus::kRankDeficient) << ToString(kind) << ": " << r.message;
  }
}

TEST(Outcomes, IterationCapIsFailed) {
  EstimationData d = ConsistentData(kTruth);
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  o.start = StartKind::kGiven;
  o.max_iterations = 1;
  const EstimationResult r = Estimate(d, o, FictitiousAcid{.af = 0.03, .dgf = 7000.0});
  EXPECT_EQ(r.status, EstimationStatus::kFailed) << r.message;
  EXPECT_EQ(r.termination, "NO_CONVERGENCE");
}

TEST(Outcomes, InvalidDataIsFailedWithoutRunningCeres) {
  EstimationData d = ConsistentData(kTruth);
  d.ph[1] = std::numeric_limits<double>::quiet_NaN();
  const FictitiousAcid previous{.af = 0.05, .dgf = 5000.0};
  const EstimationResult r = Estimate(d, EstimatorOptions{}, previous);
  EXPECT_EQ(r.status, EstimationStatus::kFailed);
  EXPECT_EQ(r.termination, "not run");
  EXPECT_EQ(r.acid.af, previous.af);
  EXPECT_NE(r.message.find("invalid data"), std::string::npos) << r.message;
}

TEST(Outcomes, ResidualThatCannotBeEvaluatedAtTheStartIsFailed) {
  // A reading with C + e = 0 exactly makes the inverted residual infinite for every
  // parameter: the functor refuses it, and Estimate stops before Ceres (whose own failure
  // at the initial point would be logged).
  EstimationData d = ConsistentData({.af = 0.0555, .dgf = 4750.0}, 2.0, 1.11);
  ASSERT_GT(d.ph[2], 7.0);  // so that e = Kw/h - h > 0
  const double kw = model::WaterIonProduct(298.0);
  const double h = std::pow(10.0, -d.ph[2]);
  d.base[2] = kw / h - h;  // (h - Kw/h) + (Kw/h - h) is exactly 0 in floating point
  EstimatorOptions o;
  testing::internal::CaptureStderr();
  const EstimationResult r = Estimate(d, o, kTruth);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(r.status, EstimationStatus::kFailed) << r.message;
  EXPECT_FALSE(r.closed_form_start);  // its 2x2 system is not finite either
  EXPECT_EQ(r.termination, "not run");
}

// --- Functors --------------------------------------------------------------------------

TEST(Residuals, FunctorsRefuseTrialStepsThatOverflow) {
  const PointReading p{.ph = 7.0, .base = 0.0357, .dilution = 0.64, .kw = 1e-14};
  const InvertedEquilibriumResidual inv(p);
  const PhResidual ph(p, 0.0785584);
  using Jet = ceres::Jet<double, 2>;
  double r = 0.0;
  Jet rj;
  const double huge_pka[2] = {-1.3, 400.0};  // 10^400 overflows
  const double huge_af[2] = {400.0, 3.7};
  const double tiny_pka[2] = {-1.3, -400.0};  // Ka = 10^400
  EXPECT_FALSE(inv(huge_pka, &r));
  EXPECT_FALSE(inv(huge_af, &r));
  EXPECT_FALSE(ph(huge_af, &r));
  EXPECT_FALSE(ph(tiny_pka, &r));
  const Jet jet_huge[2] = {Jet(-1.3, 0), Jet(400.0, 1)};
  EXPECT_FALSE(inv(jet_huge, &rj));
  const double fine[2] = {-1.3, 3.7};
  EXPECT_TRUE(inv(fine, &r));
  EXPECT_TRUE(ph(fine, &r));
}

TEST(Residuals, PhResidualDerivativesMatchCentralDifferences) {
  // A point where the model pH responds to both parameters (Af_i above the base), so that
  // central differences are accurate to 1e-9.
  const PointReading p{.ph = 6.8, .base = 0.0357, .dilution = 0.643, .kw = 1.0e-14};
  const PhResidual ph(p, 0.0785584);
  using Jet = ceres::Jet<double, 2>;
  const double x[2] = {-1.22, 3.5};
  const Jet xj[2] = {Jet(x[0], 0), Jet(x[1], 1)};
  Jet rj;
  ASSERT_TRUE(ph(xj, &rj));
  constexpr double kStep = 1e-6;
  constexpr double kRelTol = 1e-6;  // central differences: O(step^2) + rounding/step
  for (int j = 0; j < 2; ++j) {
    double xp[2] = {x[0], x[1]};
    double xm[2] = {x[0], x[1]};
    xp[j] += kStep;
    xm[j] -= kStep;
    double rp = 0.0, rm = 0.0;
    ASSERT_TRUE(ph(xp, &rp));
    ASSERT_TRUE(ph(xm, &rm));
    const double fd = (rp - rm) / (2.0 * kStep);
    EXPECT_NEAR(rj.v(j) / fd, 1.0, kRelTol) << "parameter " << j;
  }
}

TEST(EstimatorCeres, WideBoundsNeverGiveNonFiniteResultsOrLogs) {
  // Wide dGf bounds put 10^pKa beyond double range inside the box; the functors refuse
  // those trial steps, so no fit ends non-finite and Ceres logs nothing (no glog warning
  // about invalid residuals). Readings drawn over pH 1-13, fixed seed.
  EstimatorOptions o;
  o.bounds = {.af_min = 1e-12, .af_max = 1e3, .dgf_min = -1e6, .dgf_max = 1e6};
  o.start = StartKind::kGiven;
  model::Pcg64Random u(7);
  testing::internal::CaptureStderr();
  int finite = 0;
  constexpr int kFits = 200;
  for (int k = 0; k < kFits; ++k) {
    EstimationData d;
    d.ph = {1.0 + 12.0 * u.Uniform(), 1.0 + 12.0 * u.Uniform(), 1.0 + 12.0 * u.Uniform()};
    d.base = {0.0, 0.05 * u.Uniform(), 0.05 * u.Uniform()};
    o.residual = k % 2 == 0 ? ResidualKind::kInvertedEquilibrium : ResidualKind::kPh;
    const FictitiousAcid start{.af = std::pow(10.0, -3.0 * u.Uniform()), .dgf = 2e4 * u.Uniform()};
    const EstimationResult r = Estimate(d, o, start);
    if (std::isfinite(r.acid.af) && std::isfinite(r.acid.dgf) && std::isfinite(r.cost)) ++finite;
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(finite, kFits);
  EXPECT_EQ(log, "");
}

// --- Robust losses -----------------------------------------------------------------------

TEST(EstimatorCeres, RobustLossesChangeNothingOnExactDataAndDownweightAnOutlier) {
  // Three readings and two parameters leave a robust loss little to work with; an influent
  // reading 1 pH (13 sd) low still pulls least squares 600 cal/mol off, Huber and Cauchy
  // (scale 2 sd) much less. Started from the truth (the controller's previous model): with
  // an outlier the pH residual has several minima.
  const EstimationData clean = ConsistentData(kTruth);
  EstimationData outlier = clean;
  outlier.ph[0] -= 1.0;
  EstimatorOptions ls;
  ls.residual = ResidualKind::kPh;
  ls.start = StartKind::kGiven;
  const EstimationResult ls_out = Estimate(outlier, ls, kTruth);
  ASSERT_EQ(ls_out.status, EstimationStatus::kConverged) << ls_out.message;
  for (LossKind loss : {LossKind::kHuber, LossKind::kCauchy}) {
    EstimatorOptions o = ls;
    o.loss = loss;
    o.loss_scale = 2.0;  // [sd]
    const EstimationResult r_clean = Estimate(clean, o, {.af = 0.04, .dgf = 6000.0});
    ASSERT_EQ(r_clean.status, EstimationStatus::kConverged) << r_clean.message;
    constexpr double kRelTol = 1e-8;
    EXPECT_NEAR(r_clean.acid.af / kTruth.af, 1.0, kRelTol) << ToString(loss);
    EXPECT_NEAR(r_clean.acid.dgf / kTruth.dgf, 1.0, kRelTol) << ToString(loss);
    const EstimationResult r_out = Estimate(outlier, o, kTruth);
    ASSERT_EQ(r_out.status, EstimationStatus::kConverged) << r_out.message;
    EXPECT_LT(std::abs(r_out.acid.dgf - kTruth.dgf), 0.25 * std::abs(ls_out.acid.dgf - kTruth.dgf))
        << ToString(loss);
    std::cout << ToString(loss) << ": dGf " << r_out.acid.dgf << " vs least squares "
              << ls_out.acid.dgf << " (truth " << kTruth.dgf << ")\n";
  }
}

// --- Options -----------------------------------------------------------------------------

TEST(EstimatorOptions, DefaultsAreValid) { EXPECT_FALSE(Validate(EstimatorOptions{}).has_value()); }

TEST(EstimatorOptions, InvalidSettingsAreNamed) {
  EstimatorOptions o;
  o.bounds.af_min = 0.0;
  ASSERT_TRUE(Validate(o).has_value());
  EXPECT_NE(Validate(o)->find("Af bounds"), std::string::npos);
  o = {};
  o.weights = {0.0, 0.0, 0.0};
  EXPECT_TRUE(Validate(o).has_value());
  o = {};
  o.ph_sd = 0.0;
  EXPECT_TRUE(Validate(o).has_value());
  o = {};
  o.bounds.dgf_max = -1.0;
  EXPECT_TRUE(Validate(o).has_value());
  EXPECT_THROW((void)Estimate(ConsistentData(kTruth), o), std::invalid_argument);
}

TEST(EstimatorOptions, ParsersRoundTripAndRejectUnknownNames) {
  for (auto k : {ResidualKind::kInvertedEquilibrium, ResidualKind::kPh}) {
    EXPECT_EQ(ParseResidualKind(ToString(k)), k);
  }
  for (auto k : {LossKind::kTrivial, LossKind::kHuber, LossKind::kCauchy}) {
    EXPECT_EQ(ParseLossKind(ToString(k)), k);
  }
  for (auto k : {CovarianceScaling::kRaw,
                 CovarianceScaling::kResidualVariance,
                 CovarianceScaling::kPropagated,
                 CovarianceScaling::kSandwich}) {
    EXPECT_EQ(ParseCovarianceScaling(ToString(k)), k);
  }
  EXPECT_THROW(ParseResidualKind("pH"), std::invalid_argument);
  EXPECT_THROW(ParseLossKind("l1"), std::invalid_argument);
}

}  // namespace
}  // namespace pmbc::estimation
