// The covariance of a fit of (Af, dGf) (internal to src/estimation): the scale-free rank test
// of the column-scaled Jacobian, then Ceres Covariance (DENSE_SVD) in (log10 Af, pKa_f),
// mapped to (Af, dGf) and scaled as the options ask. [docs/estimation.md]
#pragma once

#include "estimation/ceres_fit_problem.hpp"

namespace pmbc::estimation::detail {

//! The covariance at f.x of the problem built from `p`; `cost` is the problem's cost there.
CovarianceResult ComputeCovariance(FitProblem& f,
                                   const Prepared& p,
                                   const EstimatorOptions& o,
                                   double cost);

}  // namespace pmbc::estimation::detail
