// The controller's per-step fit of the fictitious acid: Estimate's answer by
// ceres::TinySolver (Levenberg-Marquardt, fixed-size, no allocation) on the same functors,
// with the full ceres::Problem of Estimate as the fallback whenever the light path cannot
// give the answer Estimate would (a robust loss, invalid data, a bound met, no convergence).
// Offline fits (losses, covariances, batch regression) keep Estimate. [docs/estimation.md 5]
#pragma once

#include <string>

#include "common/name_table.hpp"
#include "estimation/estimator_ceres.hpp"

namespace pmbc::estimation {

//! Why EstimateStep handed a fit to Estimate (kNone: TinySolver gave it).
enum class StepFallback {
  kNone,               //!< TinySolver converged inside the box
  kRobustLoss,         //!< a loss other than trivial (TinySolver has none)
  kInvalidData,        //!< the data cannot be fitted (Estimate says why)
  kEvaluationFailure,  //!< a functor refused a point (the start or a trial step)
  kLeftBox,            //!< a trial point lay outside the bounds (Ceres would project it)
  kOnBound,            //!< the solution lies within bound_tolerance of a bound
  kNotConverged,       //!< TinySolver used its iterations
};
inline constexpr NameTable<StepFallback> kStepFallbackNames{
    {{StepFallback::kNone, "none"},
     {StepFallback::kRobustLoss, "robust_loss"},
     {StepFallback::kInvalidData, "invalid_data"},
     {StepFallback::kEvaluationFailure, "evaluation_failure"},
     {StepFallback::kLeftBox, "left_box"},
     {StepFallback::kOnBound, "on_bound"},
     {StepFallback::kNotConverged, "not_converged"}}};
inline std::string ToString(StepFallback f) { return std::string(kStepFallbackNames.Name(f)); }

//! Estimate(data, options, given_start), the controller's per-step path: the same start
//! (closed form or given, in the box), the same functors, the same rank test and outcome
//! rules. Its stopping tests are TinySolver's: gradient_tolerance on TinySolver's scaled
//! gradient, parameter_tolerance raised to at least 1e-10, no function test (so it stops at
//! the minimum, where Estimate's function test may stop up to 3.4e-7 short of it on the pH
//! residual; docs/estimation.md 5). TinySolver has no bounds: its answer is taken only when every
//! point it evaluated lay inside the box and the solution is farther than bound_tolerance from
//! every bound, where the box constrains nothing and Estimate's projected steps meet the same
//! interior minimum; otherwise the fit is Estimate's (`fallback`, when given, says why).
//! The covariance, when options.compute_covariance, is Estimate's at the solution. Throws
//! std::invalid_argument when the options are invalid; quiet and deterministic.
EstimationResult EstimateStep(const EstimationData& data,
                              const EstimatorOptions& options,
                              const FictitiousAcid& given_start = {},
                              StepFallback* fallback = nullptr);

}  // namespace pmbc::estimation
