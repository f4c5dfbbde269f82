// The controller's per-step fit: ceres::TinySolver on the residual functors, inside the
// box, with Estimate as the fallback. [docs/estimation.md section 5]
#include "estimation/estimator_step.hpp"

#include <ceres/jet.h>
#include <ceres/tiny_solver.h>
#include <ceres/types.h>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "estimation/ceres_fit_problem.hpp"
#include "estimation/estimator_covariance.hpp"
#include "estimation/residuals.hpp"

namespace pmbc::estimation {
namespace {

using detail::BoundSides;
using detail::Box;
using detail::Finite;
using detail::Prepare;
using detail::Prepared;

constexpr int kPoints = static_cast<int>(kNumPoints);

//! TinySolver's step test, |dx| <= tol (|x| + tol), at least this: below it the pH residual's
//! cost is flat to rounding (measured over the step runs: answers within 8.2e-9 of the
//! minimiser either way), and Estimate's 1e-12 only adds three refused steps (8 iterations
//! instead of 5 at bm_estimator's readings).
constexpr double kStepParameterTolerance = 1e-10;

// The three points' functors as one TinySolver function (column-major Jacobian, Jets of
// size 2 as Ceres's AutoDiffCostFunction forms them). A point without weight gives a zero
// residual and a zero row. A refused evaluation gives NaN residuals, so that TinySolver
// rejects the trial step (it does not test the return value), and is remembered; so is
// every point evaluated outside the box.
//
// Every evaluation is made with Jets and kept: TinySolver evaluates a trial point without
// the Jacobian, and when it accepts the step evaluates it again with the Jacobian; the kept
// one serves, so that an accepted step costs one model-pH solve per point, not two (the
// solve, not the Jet arithmetic, is the cost of the pH residual).
template <typename Residual>
class StepFunction {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = kPoints, NUM_PARAMETERS = 2 };

  StepFunction(const std::array<std::optional<Residual>, kNumPoints>& residuals, const Box& box)
      : residuals_(residuals), box_(box) {}

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const std::array<double, 2> at = {x[0], x[1]};
    if (!(last_.has && last_.x == at)) Evaluate(at);
    if (!last_.ok) {
      // TinySolver ignores the return value: the Jacobian is NaN too, so that its normal
      // equations are NaN (never uninitialised) and the fit falls back.
      for (int i = 0; i < kPoints; ++i) residuals[i] = std::numeric_limits<double>::quiet_NaN();
      if (jacobian != nullptr) {
        for (int i = 0; i < 2 * kPoints; ++i)
          jacobian[i] = std::numeric_limits<double>::quiet_NaN();
      }
      return false;
    }
    for (int i = 0; i < kPoints; ++i) {
      residuals[i] = last_.residuals(i);
      if (jacobian != nullptr) {
        jacobian[i] = last_.jacobian(i, 0);
        jacobian[kPoints + i] = last_.jacobian(i, 1);
      }
    }
    return true;
  }

  //! The residuals and Jacobian at `x` (the kept evaluation when it is there).
  bool At(const std::array<double, 2>& x,
          Eigen::Matrix<double, kPoints, 1>* residuals,
          Eigen::Matrix<double, kPoints, 2>* jacobian) const {
    return (*this)(x.data(), residuals->data(), jacobian->data());
  }

  bool failed() const { return failed_; }
  bool left_box() const { return left_box_; }

 private:
  const std::array<std::optional<Residual>, kNumPoints>& residuals_;
  Box box_;
  mutable bool failed_ = false;
  mutable bool left_box_ = false;
  struct Evaluation {
    bool has = false;
    bool ok = false;
    std::array<double, 2> x{};
    Eigen::Matrix<double, kPoints, 1> residuals = Eigen::Matrix<double, kPoints, 1>::Zero();
    Eigen::Matrix<double, kPoints, 2> jacobian = Eigen::Matrix<double, kPoints, 2>::Zero();
  };
  mutable Evaluation last_;

  void Evaluate(const std::array<double, 2>& x) const {
    for (std::size_t j = 0; j < 2; ++j) {
      if (!(x[j] >= box_.lower[j] && x[j] <= box_.upper[j])) left_box_ = true;
    }
    using Jet = ceres::Jet<double, 2>;
    const Jet xj[2] = {Jet(x[0], 0), Jet(x[1], 1)};
    last_.has = true;
    last_.x = x;
    last_.ok = true;
    for (std::size_t k = 0; k < kNumPoints; ++k) {
      const auto i = static_cast<int>(k);
      last_.residuals(i) = 0.0;
      last_.jacobian.row(i).setZero();
      if (!residuals_[k]) continue;
      Jet rj;
      if (!(*residuals_[k])(xj, &rj)) {
        last_.ok = false;
        failed_ = true;
        return;
      }
      last_.residuals(i) = rj.a;
      last_.jacobian(i, 0) = rj.v[0];
      last_.jacobian(i, 1) = rj.v[1];
    }
  }
};

// The rank test of ComputeCovariance (estimator_covariance.cpp) on the Jacobian rows of the
// points with weight: sigma_min / sigma_max of J with unit-norm columns.
double SingularValueRatio(const Eigen::Matrix<double, kPoints, 2>& jac,
                          const std::array<bool, kNumPoints>& active,
                          int m) {
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> rows(m, 2);  // as ComputeCovariance
  int row = 0;
  for (std::size_t k = 0; k < kNumPoints; ++k) {
    if (!active[k]) continue;
    rows.row(row++) = jac.row(static_cast<int>(k));
  }
  if (m < 2 || !rows.allFinite()) return 0.0;
  const Eigen::Array2d norms = rows.colwise().norm().transpose().array();
  if (!(norms(0) > 0.0) || !(norms(1) > 0.0)) return 0.0;
  const Eigen::MatrixX2d js = rows * norms.inverse().matrix().asDiagonal();
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::MatrixX2d>(js).singularValues();
  return sv(0) > 0.0 ? sv(1) / sv(0) : 0.0;
}

struct LightFit {
  StepFallback fallback = StepFallback::kNone;
  EstimationResult result;
};

template <typename Residual, typename Make>
LightFit SolveLight(const Prepared& p,
                    const EstimatorOptions& o,
                    const FictitiousAcid& given_start,
                    const Make& make) {
  LightFit out;
  EstimationResult& r = out.result;
  r.termination = "not run";
  r.temperature_k = p.temperature_k;
  r.points = p.m;
  const Box box = detail::ToInternal(o.bounds, p.temperature_k);
  const std::array<double, 2> x0 =
      detail::InitialPoint(p, o, given_start, box, &r.closed_form_start);
  r.start = detail::ToNatural(x0, p.temperature_k);

  std::array<std::optional<Residual>, kNumPoints> residuals;
  std::array<bool, kNumPoints> active{};
  for (std::size_t k = 0; k < kNumPoints; ++k) {
    active[k] = p.active[k];
    if (active[k]) residuals[k].emplace(make(p.points[k]));
  }
  const StepFunction<Residual> function(residuals, box);
  using Solver = ceres::TinySolver<StepFunction<Residual>>;
  typename Solver::Parameters x(x0[0], x0[1]);
  Solver solver;
  // TinySolver counts its first iteration 1 and stops before max_num_iterations.
  solver.options.max_num_iterations = o.max_iterations + 1;
  solver.options.gradient_tolerance = o.gradient_tolerance;
  solver.options.parameter_tolerance = std::max(o.parameter_tolerance, kStepParameterTolerance);
  // TinySolver's function test is absolute (|2 dcost| < tol) and also ends a solve on a
  // refused step: off, so that it stops on the gradient or the step, at full accuracy.
  solver.options.function_tolerance = 0.0;
  solver.options.cost_threshold = 0.0;
  const typename Solver::Summary& s = solver.Solve(function, &x);
  // A start the functors refuse (Estimate: kFailed, "not run"), or a refused trial step.
  if (function.failed() || !Finite(s.initial_cost)) {
    out.fallback = StepFallback::kEvaluationFailure;
  } else if (function.left_box()) {
    out.fallback = StepFallback::kLeftBox;
  } else if (s.status == Solver::HIT_MAX_ITERATIONS) {
    out.fallback = StepFallback::kNotConverged;
  }
  if (out.fallback != StepFallback::kNone) return out;
  const std::array<double, 2> xs = {x(0), x(1)};
  const std::array<int, 2> side = BoundSides(xs, box, o.bound_tolerance);
  if (side[0] != 0 || side[1] != 0) {
    out.fallback = StepFallback::kOnBound;
    return out;
  }

  // The cost and Jacobian at the solution, as Ceres evaluates them.
  Eigen::Matrix<double, kPoints, 1> res;
  Eigen::Matrix<double, kPoints, 2> jac;
  if (!function.At(xs, &res, &jac) || !res.allFinite()) {
    out.fallback = StepFallback::kEvaluationFailure;
    return out;
  }
  r.initial_cost = s.initial_cost;
  r.cost = 0.5 * res.squaredNorm();
  r.iterations = s.iterations;
  r.termination = ceres::TerminationTypeToString(ceres::CONVERGENCE);
  r.acid = detail::ToNatural(xs, p.temperature_k);
  if (o.compute_covariance) {
    detail::FitProblem fp;
    fp.x = xs;
    detail::Build(fp, p, o, box);
    r.covariance = detail::ComputeCovariance(fp, p, o, r.cost);
  } else {
    r.covariance.singular_value_ratio = SingularValueRatio(jac, active, p.m);
    r.covariance.rank_deficient =
        !(r.covariance.singular_value_ratio >= std::sqrt(o.min_reciprocal_condition_number));
  }
  // The outcome and message as Estimate gives them (no bound is active here).
  const bool unscaled =
      o.compute_covariance && !r.covariance.rank_deficient && !r.covariance.computed;
  if (!r.covariance.rank_deficient && !unscaled) {
    // The common case, without a stream (%g is the stream's default format).
    r.status = EstimationStatus::kConverged;
    std::array<char, 96> buf{};
    std::snprintf(
        buf.data(), buf.size(), "converged in %d iterations, cost %g", r.iterations, r.cost);
    r.message = buf.data();
    return out;
  }
  std::ostringstream msg;
  if (r.covariance.rank_deficient) {
    r.status = EstimationStatus::kRankDeficient;
    msg << "Ceres converged but the Jacobian is rank-deficient (sigma_min/sigma_max "
        << r.covariance.singular_value_ratio << ", " << p.m
        << " points with positive weight): (Af, dGf) is not identifiable from these data";
  } else {
    r.status = EstimationStatus::kConverged;
    msg << "converged in " << r.iterations << " iterations, cost " << r.cost;
  }
  if (unscaled) {
    msg << detail::UncomputedCovarianceNote(o, p.m);
  }
  r.message = msg.str();
  return out;
}

}  // namespace

EstimationResult EstimateStep(const EstimationData& data,
                              const EstimatorOptions& o,
                              const FictitiousAcid& given_start,
                              StepFallback* fallback) {
  if (auto err = Validate(o)) throw std::invalid_argument(*err);
  LightFit fit;
  const Prepared p = Prepare(data, o.weights);
  if (o.loss != LossKind::kTrivial) {
    fit.fallback = StepFallback::kRobustLoss;
  } else if (!p.error.empty()) {
    fit.fallback = StepFallback::kInvalidData;
  } else if (o.residual == ResidualKind::kInvertedEquilibrium) {
    fit = SolveLight<InvertedEquilibriumResidual>(
        p, o, given_start, [](const PointReading& q) { return InvertedEquilibriumResidual(q); });
  } else {
    fit = SolveLight<PhResidual>(
        p, o, given_start, [&o](const PointReading& q) { return PhResidual(q, o.ph_sd); });
  }
  if (fallback != nullptr) *fallback = fit.fallback;
  if (fit.fallback != StepFallback::kNone) return Estimate(data, o, given_start);
  return fit.result;
}

}  // namespace pmbc::estimation
