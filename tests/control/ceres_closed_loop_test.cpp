// The closed loop with the Ceres estimator: the section 6.2 story over the thesis's seeds,
// the fit counts, the previous model kept on a failed fit, and agreement with AdaptPar on
// the data the controller really fits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "closed_loop_test_util.hpp"
#include "control/closed_loop.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "model/random.hpp"

namespace pmbc::control {
namespace {

ClosedLoopOptions CeresOptions(estimation::ResidualKind residual) {
  ClosedLoopOptions o;
  o.controller.estimator_kind = EstimatorKind::kCeres;
  o.controller.ceres.residual = residual;
  o.controller.ceres.weights = o.controller.estimator.weights;
  return o;
}

using closed_loop_test::RegainedAt;
using closed_loop_test::RunTrace;
using closed_loop_test::Trace;

struct StoryCase {
  std::int64_t seed;
  estimation::ResidualKind residual;
};

// Readable test names under ctest (gtest_discover_tests prints the parameter).
void PrintTo(const StoryCase& c, std::ostream* os) {
  *os << c.seed << "_" << estimation::ToString(c.residual);
}

class CeresStepStory : public ::testing::TestWithParam<StoryCase> {};

TEST_P(CeresStepStory, UpsetsAt400sAnd1200sAreRegainedAsWithTheThesisEstimator) {
  const StoryCase c = GetParam();
  const Trace t = RunTrace(c.seed, CeresOptions(c.residual));
  ASSERT_EQ(t.time.size(), 8999u);
  double peak = 0.0, peak_time = 0.0, low = 14.0, low_time = 0.0;
  for (std::size_t i = 0; i < t.time.size(); ++i) {
    if (t.time[i] >= 400.0 && t.time[i] <= 600.0 && t.ph_out[i] > peak) {
      peak = t.ph_out[i];
      peak_time = t.time[i];
    }
    if (t.time[i] >= 1200.0 && t.time[i] <= 1450.0 && t.ph_out[i] < low) {
      low = t.ph_out[i];
      low_time = t.time[i];
    }
  }
  const std::string what =
      "seed " + std::to_string(c.seed) + ", " + estimation::ToString(c.residual);
  EXPECT_GT(peak, 11.0) << what;
  EXPECT_TRUE(RegainedAt(t, peak_time, 600.0).has_value()) << what << ": not regained before 600 s";
  EXPECT_LT(low, 5.2) << what;
  EXPECT_TRUE(RegainedAt(t, low_time, 1450.0).has_value())
      << what << ": not regained before 1450 s";
  const FitCounts& f = t.summary.fits;
  std::cout << what << ": IAE " << t.summary.iae << ", fits " << f.Total() << " (" << f.converged
            << " converged, " << f.on_bound << " on bound, " << f.rank_deficient
            << " rank-deficient, " << f.failed << " failed)\n";
  EXPECT_EQ(t.summary.adaptpar_calls, 0);
}

INSTANTIATE_TEST_SUITE_P(
    ThesisSeeds,
    CeresStepStory,
    ::testing::Values(StoryCase{137, estimation::ResidualKind::kInvertedEquilibrium},
                      StoryCase{747, estimation::ResidualKind::kInvertedEquilibrium},
                      StoryCase{274, estimation::ResidualKind::kInvertedEquilibrium},
                      StoryCase{3117, estimation::ResidualKind::kInvertedEquilibrium},
                      StoryCase{137, estimation::ResidualKind::kPh},
                      StoryCase{747, estimation::ResidualKind::kPh},
                      StoryCase{274, estimation::ResidualKind::kPh},
                      StoryCase{3117, estimation::ResidualKind::kPh}));

TEST(CeresClosedLoop, FitCountsAddUpToTheParameterizations) {
  const Trace t = RunTrace(747, CeresOptions(estimation::ResidualKind::kInvertedEquilibrium));
  const auto adapted = std::count(t.adapted.begin(), t.adapted.end(), true);
  const FitCounts& f = t.summary.fits;
  EXPECT_EQ(f.Total(), adapted);
  EXPECT_GT(f.Total(), 1000);  // trigger 1 fires at most control instants of a steady state
  EXPECT_EQ(f.kept_previous, f.on_bound + f.rank_deficient + f.failed);
}

TEST(CeresClosedLoop, ThesisEstimatorCountsItsOwnOutcomes) {
  const Trace t = RunTrace(137, ClosedLoopOptions{});
  const FitCounts& f = t.summary.fits;
  EXPECT_EQ(f.Total(), t.summary.adaptpar_calls);
  EXPECT_EQ(f.failed, t.summary.adaptpar_not_converged);
  EXPECT_EQ(f.kept_previous, 0);  // the listing uses every AdaptPar result
}

TEST(CeresClosedLoop, FitsThatEndOnABoundKeepThePreviousModel) {
  // An Af box below any acid the readings imply: every fit ends on a bound, none is used,
  // and the model stays at the listing's start (afic, gfic) for the whole run.
  ClosedLoopOptions o = CeresOptions(estimation::ResidualKind::kInvertedEquilibrium);
  o.controller.ceres.bounds.af_max = 0.01;  // [mol/L]
  const Trace t = RunTrace(747, o);
  const FitCounts& f = t.summary.fits;
  EXPECT_GT(f.Total(), 0);
  EXPECT_EQ(f.converged, 0);
  EXPECT_EQ(f.kept_previous, f.Total());
  EXPECT_GT(f.on_bound, 0);
  const estimation::FictitiousAcid start = o.controller.initial_acid;
  EXPECT_TRUE(std::all_of(t.af.begin(), t.af.end(), [&](double a) { return a == start.af; }));
  EXPECT_TRUE(std::all_of(t.dgf.begin(), t.dgf.end(), [&](double g) { return g == start.dgf; }));
}

TEST(CeresClosedLoop, RunsQuietlyAndDeterministically) {
  const ClosedLoopOptions o = CeresOptions(estimation::ResidualKind::kPh);
  testing::internal::CaptureStderr();
  const Trace a = RunTrace(274, o);
  const Trace b = RunTrace(274, o);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(a.af, b.af);
  EXPECT_EQ(a.dgf, b.dgf);
  EXPECT_EQ(a.ph_out, b.ph_out);
}

// Ceres on the thesis residual against AdaptPar, on the readings the base-case controller
// fits in the first 400 s (first composition) of the thesis's seeds: effluent near pH 7,
// midpoint near 4, so D_2/D_3 ~ 1e-4 .. 1e-3 with D_j = 1/(h_j (C_j + e_j)), and the
// effluent dominates both the thesis's Eq. (iv) (unweighted, no dilution) and the true
// dS/dAf = 0. The data of each call are rebuilt from the pass record, and AdaptPar on them
// must reproduce the run's model exactly (the reconstruction is checked).
TEST(CeresClosedLoop, AgreesWithAdaptParOnTheThesisResidualWhereTheEffluentDominates) {
  constexpr double kAfRelTol = 1e-6;  // issue 7
  constexpr double kDgfAbsTol = 0.1;  // [cal/mol] issue 7
  constexpr double kFirstPhaseEnd_s = 400.0;
  double max_daf = 0.0, max_ddgf = 0.0;
  int compared = 0;
  for (std::int64_t seed : {137, 747, 274, 3117}) {
    model::QBasicRandom rng(static_cast<double>(seed));
    estimation::FictitiousAcid previous = ClosedLoopOptions{}.controller.initial_acid;
    bool reconstructed = true;
    RunClosedLoop({}, rng, [&](const PassRecord& r) {
      if (r.adapted && r.time_s < kFirstPhaseEnd_s) {
        const estimation::EstimationData d{.ph = r.ph_filtered,
                                           .base = {0.0, r.e_mid_est, r.e_out_est},
                                           .influent_temperature_k = r.influent.temperature_k,
                                           .effluent_temperature_k = r.t_out_k,
                                           .wastewater_flow_lpm = r.wastewater_flow_filt_lpm,
                                           .base_flow_lpm = r.base_flow_filt_lpm,
                                           .split = r.split};
        const estimation::ThesisEstimatorResult t = estimation::AdaptPar(previous, d);
        if (t.acid.af != r.af_fict || t.acid.dgf != r.dg_fict) reconstructed = false;
        estimation::EstimatorOptions o;
        o.weights = estimation::ThesisEstimatorOptions{}.weights;
        const estimation::EstimationResult c = estimation::Estimate(d, o, previous);
        if (t.converged && !t.exgrt_clamped) {
          EXPECT_EQ(c.status, estimation::EstimationStatus::kConverged) << c.message;
          max_daf = std::max(max_daf, std::abs(c.acid.af - t.acid.af) / t.acid.af);
          max_ddgf = std::max(max_ddgf, std::abs(c.acid.dgf - t.acid.dgf));
          ++compared;
        }
      }
      previous = {.af = r.af_fict, .dgf = r.dg_fict};
    });
    EXPECT_TRUE(reconstructed) << "seed " << seed << ": AdaptPar's data not rebuilt exactly";
  }
  std::cout << compared << " fits compared: max |dAf|/Af " << max_daf << ", max |ddGf| " << max_ddgf
            << " cal/mol\n";
  EXPECT_GT(compared, 1000);
  EXPECT_LE(max_daf, kAfRelTol);
  EXPECT_LE(max_ddgf, kDgfAbsTol);
}

}  // namespace
}  // namespace pmbc::control
