// The controller's per-step Ceres fit (estimation::EstimateStep, TinySolver) against the full
// ceres::Problem (estimation::Estimate): every fit of the four base-case step runs replayed
// through both, and the runs' IAE against the full solver's (recorded before the per-step
// path existed).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>

#include "control/closed_loop.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_step.hpp"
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

struct StepCase {
  std::int64_t seed;
  estimation::ResidualKind residual;
  //! The run's IAE with the full solver in the loop (`pmbc run --estimator ceres --residual R
  //! --seed S --summary F` at b006a8f, before the per-step path), as printed in F.
  double full_solver_iae;
};

void PrintTo(const StepCase& c, std::ostream* os) {
  *os << c.seed << "_" << estimation::ToString(c.residual);
}

class CeresStepPath : public ::testing::TestWithParam<StepCase> {};

double RelativeDifference(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Each fit of the run is rebuilt from its pass record and solved both ways, from the model
// in force before it. The run's own model after the fit must be the per-step answer
// (the reconstruction is checked), and both must reach the same outcome. The answers: on
// the inverted residual within 1e-9 relative of the full solver's (issue 21). On the pH
// residual the full solver stops on its function tolerance (1e-12 of the cost) up to
// 3.4e-7 relative from the minimiser while TinySolver goes on to the step or gradient test:
// the two agree within 1e-6 relative as configured, and within 2e-8 of the full solver run
// to the minimiser (function and gradient tolerances 0, parameter tolerance 1e-15), where
// the cost is flat to rounding (measured: at most 8.2e-9; TinySolver's trial costs come from
// the Jets, whose division rounds differently from the doubles', and it stops on a step of
// 1e-10 relative).
TEST_P(CeresStepPath, EveryFitOfTheStepRunEqualsTheFullSolversAndTheIaeIsUnchanged) {
  constexpr double kIaeRelTol = 1e-6;  // [-] issue 21
  const StepCase c = GetParam();
  const bool ph = c.residual == estimation::ResidualKind::kPh;
  const double tol = ph ? 1e-6 : 1e-9;       // [-] on Af and dGf, against the full solver
  constexpr double kMinimiserRelTol = 2e-8;  // [-] pH, against the full solver to the minimiser
  const ClosedLoopOptions o = CeresOptions(c.residual);
  model::QBasicRandom rng(static_cast<double>(c.seed));
  estimation::FictitiousAcid previous = o.controller.initial_acid;
  int fits = 0, compared = 0, reproduced = 0, same_status = 0;
  std::array<int, 7> fallbacks{};
  double max_af = 0.0, max_dgf = 0.0, max_minimiser = 0.0;
  estimation::EstimatorOptions tight = o.controller.ceres;
  tight.function_tolerance = 0.0;
  tight.gradient_tolerance = 0.0;
  tight.parameter_tolerance = 1e-15;
  const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
    if (r.adapted) {
      ++fits;
      const estimation::EstimationData d{.ph = r.ph_filtered,
                                         .base = {0.0, r.e_mid_est, r.e_out_est},
                                         .influent_temperature_k = r.influent.temperature_k,
                                         .effluent_temperature_k = r.t_out_k,
                                         .wastewater_flow_lpm = r.wastewater_flow_filt_lpm,
                                         .base_flow_lpm = r.base_flow_filt_lpm,
                                         .split = r.split};
      estimation::StepFallback why = estimation::StepFallback::kNone;
      const estimation::EstimationResult step =
          estimation::EstimateStep(d, o.controller.ceres, previous, &why);
      const estimation::EstimationResult full =
          estimation::Estimate(d, o.controller.ceres, previous);
      ++fallbacks[static_cast<std::size_t>(why)];
      const estimation::FictitiousAcid used = step.usable() ? step.acid : previous;
      if (used.af == r.af_fict && used.dgf == r.dg_fict) ++reproduced;
      if (step.status == full.status) ++same_status;
      if (step.usable() && full.usable()) {
        max_af = std::max(max_af, RelativeDifference(step.acid.af, full.acid.af));
        max_dgf = std::max(max_dgf, RelativeDifference(step.acid.dgf, full.acid.dgf));
        ++compared;
        if (ph) {
          const estimation::EstimationResult t = estimation::Estimate(d, tight, previous);
          max_minimiser = std::max({max_minimiser,
                                    RelativeDifference(step.acid.af, t.acid.af),
                                    RelativeDifference(step.acid.dgf, t.acid.dgf)});
        }
      }
    }
    previous = {.af = r.af_fict, .dgf = r.dg_fict};
  });
  std::cout << c.seed << " " << estimation::ToString(c.residual) << ": " << fits << " fits, "
            << compared << " compared, max relative difference Af " << max_af << ", dGf " << max_dgf
            << ", against the minimiser " << max_minimiser << "; IAE " << s.iae << " (full solver "
            << c.full_solver_iae << ", relative difference "
            << RelativeDifference(s.iae, c.full_solver_iae) << "); fallbacks:";
  for (std::size_t k = 1; k < fallbacks.size(); ++k) {
    std::cout << " " << estimation::ToString(static_cast<estimation::StepFallback>(k)) << " "
              << fallbacks[k];
  }
  std::cout << "\n";
  EXPECT_GT(fits, 1000);
  EXPECT_EQ(reproduced, fits) << "the run's models are not the per-step fits";
  EXPECT_EQ(same_status, fits);
  EXPECT_EQ(compared, fits);  // every fit of these runs converges (docs/estimation.md 9)
  EXPECT_LE(max_af, tol);
  EXPECT_LE(max_dgf, tol);
  EXPECT_LE(max_minimiser, kMinimiserRelTol);
  EXPECT_GT(fallbacks[0], fits * 9 / 10) << "TinySolver gave too few of the fits";
  EXPECT_LE(RelativeDifference(s.iae, c.full_solver_iae), kIaeRelTol);
}

INSTANTIATE_TEST_SUITE_P(
    ThesisSeeds,
    CeresStepPath,
    ::testing::Values(
        StepCase{137, estimation::ResidualKind::kInvertedEquilibrium, 501.3893534125301},
        StepCase{747, estimation::ResidualKind::kInvertedEquilibrium, 596.8985954797307},
        StepCase{274, estimation::ResidualKind::kInvertedEquilibrium, 661.369008636006},
        StepCase{3117, estimation::ResidualKind::kInvertedEquilibrium, 450.6374295363255},
        StepCase{137, estimation::ResidualKind::kPh, 523.8777592479798},
        StepCase{747, estimation::ResidualKind::kPh, 594.9693746337368},
        StepCase{274, estimation::ResidualKind::kPh, 595.2377792828269},
        StepCase{3117, estimation::ResidualKind::kPh, 436.81956101657363}));

}  // namespace
}  // namespace pmbc::control
