// The estimator studies: the statistics and their Monte Carlo standard errors on samples with
// a known answer, the noise draws, the true readings, a Monte Carlo study whose answer is
// known (the model is right, the noise small: no bias, the spread of the Cramer-Rao bound),
// coverage near 95 % where the model is right, and the replay's pieces.
#include "estimation/estimator_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <vector>

#include "estimation/estimator_monte_carlo.hpp"
#include "estimation/estimator_replay.hpp"
#include "estimation/fictitious_acid.hpp"
#include "model/random.hpp"

namespace pmbc::estimation {
namespace {

// A wastewater that is one weak acid: the fictitious-acid model is right.
TrueWastewater SingleWeakAcid() {
  TrueWastewater w;
  w.composition = {.weak_acid = 0.05, .strong_acid = 0.0, .salt = 0.0};
  w.dg_cal_per_mol = 5000.0;
  return w;
}

// Base flow for an effluent near pH 8.1 with that acid (1.11 L/min overshoots to pH 11.5).
OperatingPoint ModelRightPoint() {
  OperatingPoint op;
  op.base_flow_lpm = 1.0;
  return op;
}

TEST(Summarize, GivesTheTextbookFormulasOnASmallSample) {
  constexpr double kTol = 1e-14;  // a few roundings of numbers of order 1
  const std::vector<double> x = {1.0, 2.0, 3.0, 4.0, 5.0};
  const EstimatorAccuracy s = Summarize(x, 2.0);
  EXPECT_EQ(s.n, 5);
  EXPECT_NEAR(s.mean, 3.0, kTol);
  EXPECT_NEAR(s.bias, 1.0, kTol);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), kTol);
  EXPECT_NEAR(s.bias_mcse, std::sqrt(2.5 / 5.0), kTol);
  // m4 = mean (x - 3)^4 = (16 + 1 + 0 + 1 + 16) / 5 = 6.8;
  // Var(s^2) = (m4 - s^4 (n - 3)/(n - 1)) / n = (6.8 - 6.25 * 0.5) / 5 = 0.735
  EXPECT_NEAR(s.sd_mcse, std::sqrt(0.735) / (2.0 * std::sqrt(2.5)), kTol);
  // MSE = (1 + 0 + 1 + 4 + 9) / 5 = 3; sum ((x - 2)^2 - 3)^2 = 4 + 9 + 4 + 1 + 36 = 54
  EXPECT_NEAR(s.rmse, std::sqrt(3.0), kTol);
  EXPECT_NEAR(s.rmse_mcse, std::sqrt(54.0 / 20.0) / (2.0 * std::sqrt(3.0)), kTol);
}

TEST(Summarize, SdMcseIsSdOverSqrt2nForGaussianSamples) {
  // For Gaussian data Var(s^2) -> 2 sigma^4 / n, so MCSE(sd) -> sigma / sqrt(2 n).
  constexpr int kN = 20000;
  constexpr double kRelTol = 0.05;  // m4 from 20000 draws: about 2 % sampling error
  model::Pcg64Random rng(7);
  ReadingNoise noise(
      {.kind = NoiseKind::kBoxMuller, .readings = ReadingKind::kRaw, .meter_sd = 1.0}, rng);
  std::vector<double> x(kN);
  for (double& v : x) v = noise.Next();
  const EstimatorAccuracy s = Summarize(x, 0.0);
  EXPECT_NEAR(s.sd_mcse, s.sd / std::sqrt(2.0 * kN), kRelTol * s.sd / std::sqrt(2.0 * kN));
}

TEST(MakeProportion, HasTheBinomialStandardError) {
  const Proportion p = MakeProportion(950, 1000);
  EXPECT_DOUBLE_EQ(p.p, 0.95);
  EXPECT_DOUBLE_EQ(p.mcse, std::sqrt(0.95 * 0.05 / 1000.0));
  EXPECT_EQ(MakeProportion(0, 0).n, 0);
  EXPECT_TRUE(std::isnan(MakeProportion(0, 0).p));
}

struct NoiseCase {
  NoiseKind kind;
  ReadingKind readings;
  double sd_factor;  // sd of the draws / ReadingSd
};

void PrintTo(const NoiseCase& c, std::ostream* os) {
  *os << ToString(c.kind) << "_" << ToString(c.readings);
}

class Noise : public ::testing::TestWithParam<NoiseCase> {};

TEST_P(Noise, DrawsHaveTheNominalSd) {
  constexpr int kN = 40000;
  constexpr double kRelTol = 0.012;  // sd from 40000 draws: 0.35 % sampling error, 3.4 sigma
  const NoiseCase c = GetParam();
  const NoiseOptions o{.kind = c.kind, .readings = c.readings, .meter_sd = 0.12};
  model::Pcg64Random rng(11);
  ReadingNoise noise(o, rng);
  std::vector<double> x(kN);
  for (double& v : x) v = noise.Next();
  const EstimatorAccuracy s = Summarize(x, 0.0);
  EXPECT_NEAR(s.sd, c.sd_factor * ReadingSd(o), kRelTol * ReadingSd(o));
  EXPECT_NEAR(s.mean, 0.0, 4.0 * s.bias_mcse);
}

// Rhinehart's formula has sd 0.99875 of the nominal (numerical integral over u); through the
// filter the sd factor is the same.
INSTANTIATE_TEST_SUITE_P(
    Kinds,
    Noise,
    ::testing::Values(NoiseCase{NoiseKind::kBoxMuller, ReadingKind::kRaw, 1.0},
                      NoiseCase{NoiseKind::kBoxMuller, ReadingKind::kFiltered, 1.0},
                      NoiseCase{NoiseKind::kRhinehart, ReadingKind::kRaw, 0.99875},
                      NoiseCase{NoiseKind::kRhinehart, ReadingKind::kFiltered, 0.99875}),
    [](const auto& info) {
      return ToString(info.param.kind) == "rhinehart"
                 ? "Rhinehart" +
                       std::string(info.param.readings == ReadingKind::kRaw ? "Raw" : "Filtered")
                 : "BoxMuller" +
                       std::string(info.param.readings == ReadingKind::kRaw ? "Raw" : "Filtered");
    });

TEST(ReadingSd, IsTheFilteredSdOfTheDocs) {
  EXPECT_NEAR(ReadingSd({.readings = ReadingKind::kFiltered, .meter_sd = 0.12}), 0.0785584, 1e-7);
  EXPECT_DOUBLE_EQ(ReadingSd({.readings = ReadingKind::kRaw, .meter_sd = 0.12}), 0.12);
}

TEST(BaseFlowForPh, InvertsMixedPh) {
  constexpr double kPhTol = 1e-9;  // bisection to one ulp of the flow; steep near pH 7
  const TrueWastewater w;
  const OperatingPoint op;
  for (double ph : {3.0, 5.0, 7.0, 9.0, 11.5}) {
    const std::optional<double> f = BaseFlowForPh(w, op, ph);
    ASSERT_TRUE(f.has_value()) << ph;
    EXPECT_NEAR(MixedPh(w, op, *f), ph, kPhTol);
  }
  EXPECT_FALSE(BaseFlowForPh(w, op, 1.0).has_value());   // below the influent
  EXPECT_FALSE(BaseFlowForPh(w, op, 13.5).has_value());  // above 0.1 M base
}

TEST(TrueReadings, OfASingleWeakAcidAreFittedExactly) {
  // The model is right: every residual vanishes at the truth. Ceres meets it to 1e-8;
  // AdaptPar stops on |dAf| < 1e-12, which leaves dGf 3e-8 off here.
  const EstimationData d = TrueReadings(SingleWeakAcid(), ModelRightPoint());
  for (StudyForm form : {StudyForm::kThesis, StudyForm::kInverted, StudyForm::kPh}) {
    const double kRelTol = form == StudyForm::kThesis ? 1e-7 : 1e-8;
    const StudyFit f = FitForStudy(d, {.form = form}, {}, FictitiousAcid{});
    ASSERT_TRUE(f.usable) << ToString(form);
    EXPECT_NEAR(f.acid.af, 0.05, kRelTol * 0.05) << ToString(form);
    EXPECT_NEAR(f.acid.dgf, 5000.0, kRelTol * 5000.0) << ToString(form);
  }
}

TEST(TrueReadings, AreTheThesisStartingPoint) {
  // The listing's e_2, e_3 (BaseEstimates) are the 60/40 steady state at BF 1.11 L/min.
  const EstimationData d = TrueReadings(TrueWastewater{}, OperatingPoint{});
  EXPECT_DOUBLE_EQ(d.base[1], 0.02498124531132783);
  EXPECT_NEAR(d.base[2], 0.03569131832797428, 1e-16);
  EXPECT_NEAR(d.ph[0], 2.4435827, 1e-6);  // the influent of pmbc speciate's example
}

TEST(SetPointAt, GradientMatchesCentralDifferences) {
  constexpr double kRelTol = 1e-6;  // central differences, steps 1e-6 relative
  const EstimationData d = TrueReadings(TrueWastewater{}, OperatingPoint{});
  const FictitiousAcid a{.af = 0.0555, .dgf = 4975.0};
  const StudyFitOptions o;
  const SetPoint s = SetPointAt(a, d, o);
  const double ha = 1e-6 * a.af, hd = 1e-6 * a.dgf;
  const double ga =
      (SetPointAt({a.af + ha, a.dgf}, d, o).bf_lpm - SetPointAt({a.af - ha, a.dgf}, d, o).bf_lpm) /
      (2.0 * ha);
  const double gd =
      (SetPointAt({a.af, a.dgf + hd}, d, o).bf_lpm - SetPointAt({a.af, a.dgf - hd}, d, o).bf_lpm) /
      (2.0 * hd);
  EXPECT_NEAR(s.gradient(0), ga, kRelTol * std::abs(ga));
  EXPECT_NEAR(s.gradient(1), gd, kRelTol * std::abs(gd));
}

// With the model right and the noise small, the pH residual's estimates are unbiased, their
// spread is the Cramer-Rao bound (the SE at the truth), and the 95 % intervals cover 95 %.
TEST(MonteCarlo, KnownAnswerWhenTheModelIsRightAndTheNoiseSmall) {
  MonteCarloOptions o;
  o.wastewater = SingleWeakAcid();
  o.operating_point = ModelRightPoint();
  o.noise = {.kind = NoiseKind::kBoxMuller, .readings = ReadingKind::kRaw, .meter_sd = 0.005};
  o.configs = {{.form = StudyForm::kPh, .weights = {1.0, 1.0, 1.0}}};
  o.replicates = 800;
  o.seed = 2024;
  const MonteCarloResult r = RunMonteCarlo(o);
  ASSERT_EQ(r.configs.size(), 1u);
  const ConfigStudy& c = r.configs[0];
  EXPECT_EQ(c.used, o.replicates);
  EXPECT_NEAR(c.reference.acid.af, 0.05, 1e-10);
  EXPECT_NEAR(c.reference.acid.dgf, 5000.0, 1e-6);
  constexpr double kSigmas = 3.5;  // bounds in Monte Carlo standard errors
  for (const auto* q : {&c.af, &c.dgf, &c.bf_sp}) {
    EXPECT_NEAR(q->stats.bias, 0.0, kSigmas * q->stats.bias_mcse);
    // The SE at the truth (reported = delta here: equal weights, whitened) is the sd.
    EXPECT_NEAR(q->stats.sd, q->rms_se_reported, kSigmas * q->stats.sd_mcse);
    EXPECT_NEAR(q->rms_se_delta, q->rms_se_reported, 1e-3 * q->rms_se_reported);
    EXPECT_NEAR(q->coverage_reported.p, 0.95, kSigmas * q->coverage_reported.mcse);
    // RMSE^2 = bias^2 + sd^2 (n - 1)/n
    const double n = q->stats.n;
    EXPECT_NEAR(q->stats.rmse * q->stats.rmse,
                q->stats.bias * q->stats.bias + q->stats.sd * q->stats.sd * (n - 1) / n,
                1e-9 * q->stats.rmse * q->stats.rmse);
  }
}

// The thesis's meter noise (0.12 pH, filtered), exactly Gaussian, a single weak acid: the pH
// residual's intervals cover near 95 %. (Measured over 4000 replicates, seed 1: Af 96.8, dGf
// 95.3, BF_sp 94.5, joint 95.8 %, MCSE 0.3-0.4 %; docs/estimation.md section 11.2.)
TEST(MonteCarlo, CoverageNear95PercentWhereTheModelIsRight) {
  // 1000 replicates: MCSE 0.7 %; the tolerance allows 3.5 MCSE plus 1 % for the curvature of
  // the titration curve over +-2 sd (Af's coverage runs 1.8 % high with 4000 replicates).
  constexpr double kCoverageTol = 0.035;
  MonteCarloOptions o;
  o.wastewater = SingleWeakAcid();
  o.operating_point = ModelRightPoint();
  o.noise = {.kind = NoiseKind::kBoxMuller, .readings = ReadingKind::kFiltered, .meter_sd = 0.12};
  o.configs = {{.form = StudyForm::kPh, .weights = {0.333333, 0.333333, 0.333333}}};
  o.replicates = 1000;
  const MonteCarloResult r = RunMonteCarlo(o);
  const ConfigStudy& c = r.configs[0];
  EXPECT_EQ(c.used, o.replicates);
  EXPECT_NEAR(c.af.coverage_reported.p, 0.95, kCoverageTol);
  EXPECT_NEAR(c.dgf.coverage_reported.p, 0.95, kCoverageTol);
  EXPECT_NEAR(c.bf_sp.coverage_reported.p, 0.95, kCoverageTol);
  EXPECT_NEAR(c.joint_reported.p, 0.95, kCoverageTol);
  EXPECT_NEAR(c.dgf.coverage_delta.p, 0.95, kCoverageTol);
}

// At the study's default design point (the thesis's start, multicomponent wastewater), the
// Ceres forms' reported (default, propagated) 95 % intervals cover as the delta method's do for
// every weight set: the same first-order covariance, computed from the fit's Jacobian instead of
// by refits. (`pmbc estimator-study --mode monte-carlo`, 2000 replicates: 95.0-97.1 % for all 24,
// docs/estimation.md section 11.1.)
TEST(MonteCarlo, ReportedCoverageIsTheDeltaMethodsForEveryWeightSet) {
  MonteCarloOptions o;
  o.configs.clear();
  for (const StudyConfig& c : ThesisStudyConfigs()) {
    if (c.form != StudyForm::kThesis) o.configs.push_back(c);
  }
  o.replicates = 2000;
  const MonteCarloResult r = RunMonteCarlo(o);
  // Both intervals are judged on the same replicates: they differ only where one covers and
  // the other does not. Measured over 2000 replicates: no difference at all. The covariances
  // reported before issue 21 differed by up to 5.0 %: the pH residual's raw one, which treats
  // the weights as precisions (Af, 0.1/0.4/0.5: 91.1 against 96.2 %), and the inverted
  // residual's s^2-scaled one with t(1) (Af, 0.1/0.4/0.5: 91.25 against 96.3 %).
  constexpr double kPairedTol = 0.01;
  // The aim 93-97 %, widened by 3 binomial MCSE of 2000 replicates at 95 % (1.5 %): both
  // sides can fail (the t(1) intervals of the inverted residual's old scaling covered 99.3-99.8 %
  // at the upset; with 500 replicates the upper side, 100.4 %, could not).
  const double band = 3.0 * std::sqrt(0.95 * 0.05 / o.replicates);
  for (const ConfigStudy& c : r.configs) {
    SCOPED_TRACE(ToString(c.config.form) + " " + WeightsLabel(c.config.weights));
    EXPECT_EQ(c.used, o.replicates);
    for (const auto* q : {&c.af, &c.dgf, &c.bf_sp}) {
      EXPECT_NEAR(q->coverage_reported.p, q->coverage_delta.p, kPairedTol);
      EXPECT_GE(q->coverage_reported.p, 0.93 - band);
      EXPECT_LE(q->coverage_reported.p, 0.97 + band);
    }
    EXPECT_NEAR(c.joint_reported.p, c.joint_delta.p, kPairedTol);
  }
}

TEST(MonteCarlo, IsReproducibleAndReplicatesDoNotDependOnTheirNumber) {
  MonteCarloOptions o;
  o.configs = {{.form = StudyForm::kInverted}};
  o.replicates = 30;
  o.fit.delta_method = false;
  std::vector<double> a, b;
  (void)RunMonteCarlo(o, [&a](const ReplicateFit& f) { a.push_back(f.fit.acid.dgf); });
  o.replicates = 20;
  (void)RunMonteCarlo(o, [&b](const ReplicateFit& f) { b.push_back(f.fit.acid.dgf); });
  ASSERT_EQ(b.size(), 20u);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
}

TEST(MonteCarlo, RejectsInvalidOptions) {
  MonteCarloOptions o;
  o.replicates = 1;
  EXPECT_THROW((void)RunMonteCarlo(o), std::invalid_argument);
  o.replicates = 10;
  o.operating_point.split = 1.5;
  EXPECT_THROW((void)RunMonteCarlo(o), std::invalid_argument);
  o.operating_point.split = 0.6;
  o.configs = {{.form = StudyForm::kPh, .weights = {0.0, 0.0, 0.0}}};
  EXPECT_THROW((void)RunMonteCarlo(o), std::invalid_argument);
}

TEST(NoiseFreeReadings, AreTheSteadyStateOfTheFlows) {
  const EstimationData d = NoiseFreeReadings({2.4, 4.0, 7.0}, 2.0, 1.11, 0.6, 0.1, 298.0, 299.0);
  EXPECT_DOUBLE_EQ(d.base[0], 0.0);
  EXPECT_DOUBLE_EQ(d.base[1], 0.1 * 0.666 / 2.666);
  EXPECT_DOUBLE_EQ(d.base[2], 0.1 * 1.11 / 3.11);
  EXPECT_DOUBLE_EQ(d.effluent_temperature_k, 299.0);
  EXPECT_DOUBLE_EQ(d.split, 0.6);
}

TEST(Replay, ReadingsInStepGiveTheNoiseFreeFitAndASummaryOfZeros) {
  ReplayInstant in;
  in.noise_free = TrueReadings(TrueWastewater{}, OperatingPoint{});
  in.controller = in.noise_free;
  in.true_ph = in.noise_free;
  in.true_flows = in.noise_free;
  const std::vector<StudyConfig> configs = {{.form = StudyForm::kThesis}, {.form = StudyForm::kPh}};
  StudyFitOptions o;
  o.delta_method = false;
  std::vector<std::vector<ReplayFit>> fits(1);
  for (const StudyConfig& c : configs) fits[0].push_back(FitReplayInstant(in, c, o));
  const std::vector<ReplaySummary> s = SummarizeReplay(configs, {in}, fits, 0.2);
  ASSERT_EQ(s.size(), 2u);
  for (const ReplaySummary& r : s) {
    EXPECT_EQ(r.both_usable, 1);
    EXPECT_EQ(r.in_step, 1);
    EXPECT_DOUBLE_EQ(r.rms_dbf, 0.0);
    EXPECT_DOUBLE_EQ(r.rms_ddgf, 0.0);
  }
  EXPECT_EQ(s[1].covered_dgf.hits, 1);  // the pH form reports a covariance
  EXPECT_EQ(s[0].covered_dgf.n, 0);     // AdaptPar does not
  EXPECT_DOUBLE_EQ(OutOfStep(in), 0.0);
}

}  // namespace
}  // namespace pmbc::estimation
