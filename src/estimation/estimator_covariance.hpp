// The covariance of a fit of (Af, dGf) (internal to src/estimation): the scale-free rank test
// of the column-scaled Jacobian, then Ceres Covariance (DENSE_SVD) in (log10 Af, pKa_f),
// mapped to (Af, dGf) and scaled as the options ask. [docs/estimation.md]
#pragma once

#include <string>

#include "estimation/ceres_fit_problem.hpp"

namespace pmbc::estimation::detail {

//! The covariance at f.x of the problem built from `p`; `cost` is the problem's cost there.
CovarianceResult ComputeCovariance(FitProblem& f,
                                   const Prepared& p,
                                   const EstimatorOptions& o,
                                   double cost);

//! What a fit's message adds when its covariance was asked for, the Jacobian has full rank and
//! no finite covariance came out: s^2 with no degrees of freedom (kResidualVariance), or a
//! propagated or sandwich matrix that is not finite.
std::string UncomputedCovarianceNote(const EstimatorOptions& o, int points);

}  // namespace pmbc::estimation::detail
