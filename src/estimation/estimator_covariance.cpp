// The covariance of a fit of (Af, dGf): the rank test, Ceres Covariance, and
// EstimateCovariance (the covariance at a given model). [docs/estimation.md]
#include "estimation/estimator_covariance.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/units.hpp"

namespace pmbc::estimation {
namespace detail {
namespace {

//! dr_i/dpH_i: how point i's weighted residual moves with its reading, at Af [mol/L].
//!   pH residual:  r_i = sqrt(w_i) (pH_model - pH_i) / sd           -> -sqrt(w_i) / sd
//!   inverted:     r_i = sqrt(w_i) (E - b_i Af + 10^pH_i),  b_i = dil_i / D_i,
//!                 D_i = h_i (C_i + e_i) = h_i^2 - Kw + h_i e_i,  dh_i/dpH_i = -ln10 h_i
//!                 -> sqrt(w_i) ln10 (10^pH_i - Af dil_i h_i (2 h_i + e_i) / D_i^2)
//! [W89 Eq. 3.4.11, App. F]
double ReadingDerivative(const PointReading& q, const EstimatorOptions& o, double af) {
  if (o.residual == ResidualKind::kPh) return -q.sqrt_weight / o.ph_sd;
  const double h = std::pow(10.0, -q.ph);
  const double d = h * h - q.kw + h * q.base;
  return q.sqrt_weight * model::kLn10 *
         (1.0 / h - af * q.dilution * h * (2.0 * h + q.base) / (d * d));
}

}  // namespace

CovarianceResult ComputeCovariance(FitProblem& f,
                                   const Prepared& p,
                                   const EstimatorOptions& o,
                                   double cost) {
  CovarianceResult c;
  // Jacobian of the (loss-corrected) residuals in (log10 Af, pKa_f), as Ceres Covariance
  // sees it, to test the rank first (Covariance::Compute logs an error when it fails).
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> jac(p.m, 2);
  Eigen::VectorXd res(p.m);
  for (int i = 0; i < p.m; ++i) {
    double ci = 0.0;
    double* jrow[1] = {jac.data() + 2 * i};
    if (!f.problem.EvaluateResidualBlock(
            f.blocks[static_cast<std::size_t>(i)], true, &ci, &res(i), jrow)) {
      c.rank_deficient = true;  // not evaluable: no rank to speak of
      return c;
    }
  }
  // Scale-free rank test: sigma_min/sigma_max of J diag(1/|J_:,j|) against sqrt(rcond_min),
  // DENSE_SVD's criterion [Ceres covariance.h] on unit-norm columns. Unscaled, the columns
  // differ by up to ~1e8 (the effluent pins Af far better than dGf) and the test would
  // reject well-determined fits.
  if (p.m >= 2 && jac.allFinite()) {
    const Eigen::Array2d norms = jac.colwise().norm().transpose().array();
    if (norms(0) > 0.0 && norms(1) > 0.0) {
      const Eigen::MatrixX2d js = jac * norms.inverse().matrix().asDiagonal();
      const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::MatrixX2d>(js).singularValues();
      c.singular_value_ratio = sv(0) > 0.0 ? sv(1) / sv(0) : 0.0;
    }
  }
  if (!(c.singular_value_ratio >= std::sqrt(o.min_reciprocal_condition_number))) {
    c.rank_deficient = true;
    return c;
  }
  if (!o.compute_covariance) return c;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  // The rank was decided above, scale-free; Ceres's own (unscaled) test gets the smallest
  // positive floor, so that it refuses only an exactly singular J. Its SVD (column-pivoted
  // QR, then Jacobi) keeps its accuracy under column scaling.
  co.min_reciprocal_condition_number = std::numeric_limits<double>::min();
  co.null_space_rank = 0;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {{f.x.data(), f.x.data()}};
  double cx[4] = {kNaN, kNaN, kNaN, kNaN};
  if (!cov.Compute(blocks, &f.problem) || !cov.GetCovarianceBlock(f.x.data(), f.x.data(), cx)) {
    c.rank_deficient = true;
    return c;
  }
  if (o.covariance_scaling == CovarianceScaling::kResidualVariance) {
    // s^2 = 2 cost / (m - n), n = 2 parameters
    c.residual_variance = p.m > 2 ? 2.0 * cost / (p.m - 2) : kNaN;
    if (!Finite(c.residual_variance)) return c;  // no degrees of freedom to scale with
  }
  const double af = std::pow(10.0, f.x[0]);
  Eigen::Matrix2d cint = Eigen::Map<const Eigen::Matrix2d>(cx);
  if (o.covariance_scaling == CovarianceScaling::kPropagated ||
      o.covariance_scaling == CovarianceScaling::kSandwich) {
    // Sandwich B M B with B = (J'J)^-1 from Ceres and the meat M = sum_i v_i J_i' J_i:
    //   kPropagated: v_i = (dr_i/dpH_i)^2 ph_sd^2, the variance the readings' noise gives r_i
    //                (first order; with a robust loss J is the loss-corrected Jacobian, exact
    //                where the loss is quadratic);
    //   kSandwich:   v_i = r_i^2 (HC0).
    Eigen::Matrix2d meat = Eigen::Matrix2d::Zero();
    int row = 0;
    for (std::size_t k = 0; k < p.points.size(); ++k) {
      if (!p.active[k]) continue;
      double v = res(row) * res(row);
      if (o.covariance_scaling == CovarianceScaling::kPropagated) {
        const double g = ReadingDerivative(p.points[k], o, af) * o.ph_sd;
        v = g * g;
      }
      const Eigen::RowVector2d j = jac.row(row);
      meat.noalias() += v * (j.transpose() * j);
      ++row;
    }
    const Eigen::Matrix2d bread = cint;
    cint = bread * meat * bread;
  }
  // C(Af, dGf) = T C(log10 Af, pKa) T' with T = diag(dAf/dlog10Af, ddGf/dpKa)
  //            = diag(Af ln10, R T ln10)
  const Eigen::Vector2d t(af * model::kLn10, 1.0 / PkaPerDgf(p.temperature_k));
  c.covariance = c.residual_variance * (t.asDiagonal() * cint * t.asDiagonal());
  c.af_standard_error = std::sqrt(c.covariance(0, 0));
  c.dgf_standard_error = std::sqrt(c.covariance(1, 1));
  c.computed = c.covariance.allFinite();
  return c;
}

std::string UncomputedCovarianceNote(const EstimatorOptions& o, int points) {
  std::string note = "; covariance not ";
  if (o.covariance_scaling == CovarianceScaling::kResidualVariance) {
    note.append("scaled: no residual degrees of freedom (");
    note.append(std::to_string(points));
    note.append(" points)");
  } else {
    note.append("finite (");
    note.append(ToString(o.covariance_scaling));
    note.append(" scaling)");
  }
  return note;
}

}  // namespace detail

using detail::Box;
using detail::Build;
using detail::ComputeCovariance;
using detail::FitProblem;
using detail::Prepare;
using detail::Prepared;
using detail::StartFrom;
using detail::ToInternal;

CovarianceResult EstimateCovariance(const EstimationData& data,
                                    const EstimatorOptions& options,
                                    const FictitiousAcid& acid) {
  if (auto err = Validate(options)) throw std::invalid_argument(*err);
  const Prepared p = Prepare(data, options.weights);
  if (!p.error.empty()) return CovarianceResult{};
  const Box box = ToInternal(options.bounds, p.temperature_k);
  FitProblem f;
  f.x = StartFrom(acid, p.temperature_k, box);
  Build(f, p, options, box);
  double cost = 0.0;
  if (!f.problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr)) {
    return CovarianceResult{};
  }
  return ComputeCovariance(f, p, options, cost);
}

}  // namespace pmbc::estimation
