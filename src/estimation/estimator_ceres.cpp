// The Ceres estimator of the fictitious acid: options' validation, the closed-form start,
// the fit with its active-set step on a bound, the fit with one parameter held, and the
// names of its choices. [docs/estimation.md]
#include "estimation/estimator_ceres.hpp"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "estimation/ceres_fit_problem.hpp"
#include "estimation/estimator_covariance.hpp"
#include "estimation/residuals.hpp"

namespace pmbc::estimation {
namespace {

using detail::BoundSides;
using detail::BoundWatch;
using detail::Box;
using detail::Build;
using detail::CheckObservations;
using detail::Clamp;
using detail::ComputeCovariance;
using detail::Finite;
using detail::FitProblem;
using detail::kNaN;
using detail::Prepare;
using detail::Prepared;
using detail::PrepareReadings;
using detail::ReferenceTemperature;
using detail::RunSolver;
using detail::Solved;
using detail::StartFrom;
using detail::ToInternal;
using detail::ToNatural;

//! Below this sigma_min / sigma_max (scaled columns) the 2x2 start system is singular.
constexpr double kStartSingularRatio = 1e-12;

std::optional<LinearStart> SolveLinearStart(const Prepared& p) {
  if (!p.error.empty() || p.m < 2) return std::nullopt;
  // Rows sqrt(w_i') [-b_i, 1] [Af, E]' = sqrt(w_i') (-10^pH_i)
  Eigen::MatrixX2d a(p.m, 2);
  Eigen::VectorXd y(p.m);
  int row = 0;
  // With readings at other temperatures than T_ref, E_i = E^(T_ref/T_i) is taken as E:
  // the start is then approximate, and Ceres iterates from it.
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    if (!p.active[k]) continue;
    const InvertedEquilibriumResidual r(p.points[k]);
    const double sw = p.points[k].sqrt_weight;
    a(row, 0) = -sw * r.slope();
    a(row, 1) = sw;
    y(row) = -sw * r.offset();
    ++row;
  }
  if (!a.allFinite() || !y.allFinite()) return std::nullopt;
  const Eigen::Array2d scale = a.cwiseAbs().colwise().maxCoeff().transpose().array();
  if (!(scale(0) > 0.0) || !(scale(1) > 0.0)) return std::nullopt;
  // A dynamic column count: Eigen's thin U and V need one (with MatrixX2d they assert in a
  // build with assertions on, such as Debug).
  const Eigen::MatrixXd as = a * scale.inverse().matrix().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(as, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector2d sv = svd.singularValues();
  if (!(sv(1) >= kStartSingularRatio * sv(0))) return std::nullopt;
  const Eigen::Vector2d zs = svd.solve(y);
  const LinearStart s{.af = zs(0) / scale(0), .exgrt = zs(1) / scale(1)};
  if (!Finite(s.af) || !Finite(s.exgrt)) return std::nullopt;
  return s;
}

}  // namespace

std::array<double, 2> detail::InitialPoint(const Prepared& p,
                                           const EstimatorOptions& o,
                                           const FictitiousAcid& given_start,
                                           const Box& box,
                                           bool* closed_form) {
  std::array<double, 2> x = StartFrom(given_start, p.temperature_k, box);
  *closed_form = false;
  if (o.start == StartKind::kClosedForm) {
    if (const std::optional<LinearStart> s = SolveLinearStart(p)) {
      // E <= 0 or Af <= 0 has no logarithm: that coordinate goes to its lower bound.
      x[0] = s->af > 0.0 ? std::log10(s->af) : box.lower[0];
      x[1] = s->exgrt > 0.0 ? std::log10(s->exgrt) : box.lower[1];
      x = Clamp(x, box);
      *closed_form = true;
    }
  }
  return x;
}

std::optional<std::string> Validate(const EstimatorOptions& o) {
  std::ostringstream os;
  double sum = 0.0;
  for (double w : o.weights) {
    if (!(w >= 0.0) || !Finite(w)) {
      os << "estimator weight " << w << " must be finite and >= 0";
      return os.str();
    }
    sum += w;
  }
  if (!(sum > 0.0)) return "at least one estimator weight must be > 0";
  const ParameterBounds& b = o.bounds;
  if (!(b.af_min > 0.0) || !(b.af_min < b.af_max) || !Finite(b.af_max)) {
    os << "Af bounds [" << b.af_min << ", " << b.af_max
       << "] mol/L need 0 < min < max < infinity (the parameter is log10 Af)";
    return os.str();
  }
  if (!(b.dgf_min < b.dgf_max) || !Finite(b.dgf_min) || !Finite(b.dgf_max)) {
    os << "dGf bounds [" << b.dgf_min << ", " << b.dgf_max << "] cal/mol need finite min < max";
    return os.str();
  }
  if (!(o.ph_sd > 0.0) || !Finite(o.ph_sd)) {
    os << "pH sd " << o.ph_sd << " pH must be > 0 (" << model::kPhMeterSd << " raw readings, "
       << std::setprecision(3) << kFilteredPhSd << " filtered)";
    return os.str();
  }
  if (!(o.loss_scale > 0.0) || !Finite(o.loss_scale)) {
    os << "loss scale " << o.loss_scale << " must be finite and > 0 (residual units)";
    return os.str();
  }
  if (o.max_iterations < 0) return "estimator max_iterations must be >= 0";
  if (!(o.function_tolerance >= 0.0) || !(o.gradient_tolerance >= 0.0) ||
      !(o.parameter_tolerance >= 0.0) || !(o.bound_tolerance >= 0.0)) {
    return "estimator tolerances must be >= 0";
  }
  if (!(o.min_reciprocal_condition_number > 0.0 && o.min_reciprocal_condition_number < 1.0)) {
    return "min_reciprocal_condition_number must lie in (0, 1)";
  }
  return std::nullopt;
}

std::optional<LinearStart> ClosedFormStart(const EstimationData& data,
                                           const std::array<double, kNumPoints>& weights) {
  double sum = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !Finite(w)) return std::nullopt;
    sum += w;
  }
  if (!(sum > 0.0)) return std::nullopt;
  return SolveLinearStart(Prepare(data, weights));
}

namespace {

EstimationResult EstimatePrepared(const Prepared& p,
                                  const EstimatorOptions& o,
                                  const FictitiousAcid& given_start) {
  EstimationResult r;
  r.termination = "not run";
  r.temperature_k = p.temperature_k;
  r.points = p.m;
  if (!p.error.empty()) {
    r.status = EstimationStatus::kFailed;
    r.acid = given_start;
    r.start = given_start;
    r.message = p.error;
    return r;
  }
  const Box box = ToInternal(o.bounds, p.temperature_k);

  FitProblem f;
  f.x = detail::InitialPoint(p, o, given_start, box, &r.closed_form_start);
  r.start = ToNatural(f.x, p.temperature_k);
  Build(f, p, o, box);
  // A start the functors refuse would make Ceres fail with an unconditional LOG(ERROR).
  double start_cost = 0.0;
  if (!f.problem.Evaluate(
          ceres::Problem::EvaluateOptions(), &start_cost, nullptr, nullptr, nullptr) ||
      !Finite(start_cost)) {
    r.status = EstimationStatus::kFailed;
    r.acid = r.start;
    r.message =
        "the residuals cannot be evaluated at the start (a reading with C + e = 0, "
        "or a model pH the solver cannot give)";
    return r;
  }

  // Phase 1: the whole box, stopped early once a bound has been active for a while.
  BoundWatch watch(f.x, box, o.bound_tolerance);
  ceres::Solver::Summary summary = RunSolver(f, o, &watch);
  r.initial_cost = summary.initial_cost;
  r.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  std::array<int, 2> side = BoundSides(f.x, box, o.bound_tolerance);
  const bool phase1_usable = Solved(summary) || summary.termination_type == ceres::NO_CONVERGENCE;
  if (phase1_usable && (side[0] != 0 || side[1] != 0)) {
    // Phase 2: hold the coordinates on their bounds, solve for the rest (nothing is left to
    // solve for in a corner).
    const bool corner = side[0] != 0 && side[1] != 0;
    if (!corner) {
      const int held = side[0] != 0 ? 0 : 1;
      f.hold = std::make_unique<ceres::SubsetManifold>(2, std::vector<int>{held});
      f.problem.SetManifold(f.x.data(), f.hold.get());
      summary = RunSolver(f, o, nullptr);
      r.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
      f.problem.SetManifold(f.x.data(), nullptr);
    }
    // KKT: at a lower bound the cost must rise inward (g_j >= 0), at an upper g_j <= 0.
    std::vector<double> g;
    double c = 0.0;
    const bool evaluated =
        f.problem.Evaluate(ceres::Problem::EvaluateOptions(), &c, nullptr, &g, nullptr);
    bool kkt = evaluated;
    for (std::size_t j = 0; evaluated && j < 2; ++j) {
      if ((side[j] < 0 && g[j] < 0.0) || (side[j] > 0 && g[j] > 0.0)) kkt = false;
    }
    const bool held_solved = corner || Solved(summary);
    if (evaluated && !kkt && held_solved) {
      // Phase 3: the bound was passed through, not held: the whole box again.
      summary = RunSolver(f, o, nullptr);
      r.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    } else if (evaluated && kkt && held_solved) {
      summary.termination_type = ceres::CONVERGENCE;  // a KKT point on the bound
      summary.final_cost = c;
    }
  }

  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.cost = summary.final_cost;
  r.acid = ToNatural(f.x, p.temperature_k);
  const bool solved = Solved(summary) && Finite(f.x[0]) && Finite(f.x[1]) && Finite(r.cost);
  std::ostringstream msg;
  if (!solved) {
    r.status = EstimationStatus::kFailed;
    r.message = "Ceres " + r.termination + ": " + summary.message;
    return r;
  }
  side = BoundSides(f.x, box, o.bound_tolerance);
  r.bounds = ActiveBounds{.af_lower = side[0]<0, .af_upper = side[0]> 0,
                          .dgf_lower = side[1]<0, .dgf_upper = side[1]> 0};
  r.covariance = ComputeCovariance(f, p, o, r.cost);

  if (r.covariance.rank_deficient) {
    r.status = EstimationStatus::kRankDeficient;
    msg << "Ceres converged but the Jacobian is rank-deficient (sigma_min/sigma_max "
        << r.covariance.singular_value_ratio << ", " << p.m
        << " points with positive weight): (Af, dGf) is not identifiable from these data";
  } else if (r.bounds.Any()) {
    r.status = EstimationStatus::kOnBound;
    msg << "Ceres converged on a bound (" << ToString(r.bounds) << "), cost " << r.cost;
  } else {
    r.status = EstimationStatus::kConverged;
    msg << "converged in " << r.iterations << " iterations, cost " << r.cost;
  }
  if (o.compute_covariance && !r.covariance.rank_deficient && !r.covariance.computed) {
    msg << detail::UncomputedCovarianceNote(o, p.m);
  }
  r.message = msg.str();
  return r;
}

}  // namespace

std::array<Observation, kNumPoints> Observations(const EstimationData& d,
                                                 const std::array<double, kNumPoints>& weights) {
  const double t = (d.influent_temperature_k + d.effluent_temperature_k) / 2.0;
  const std::array<double, kNumPoints> dil =
      DilutedAf(1.0, d.wastewater_flow_lpm, d.base_flow_lpm, d.split);
  std::array<Observation, kNumPoints> obs{};
  for (std::size_t k = 0; k < kNumPoints; ++k) {
    obs[k] = Observation{.ph = d.ph[k],
                         .base = d.base[k],
                         .dilution = dil[k],
                         .temperature_k = t,
                         .weight = weights[k]};
  }
  return obs;
}

EstimationResult Estimate(const EstimationData& data,
                          const EstimatorOptions& o,
                          const FictitiousAcid& given_start) {
  if (auto err = Validate(o)) throw std::invalid_argument(*err);
  return EstimatePrepared(Prepare(data, o.weights), o, given_start);
}

EstimationResult EstimateObservations(std::span<const Observation> observations,
                                      const EstimatorOptions& o,
                                      const FictitiousAcid& given_start) {
  if (auto err = Validate(o)) throw std::invalid_argument(*err);
  CheckObservations(observations);
  std::ostringstream os;
  return EstimatePrepared(
      PrepareReadings(observations, ReferenceTemperature(observations), os, "reading"),
      o,
      given_start);
}

HeldFit FitWithHeldParameter(std::span<const Observation> observations,
                             const EstimatorOptions& o,
                             FitParameter held,
                             const FictitiousAcid& start) {
  if (auto err = Validate(o)) throw std::invalid_argument(*err);
  CheckObservations(observations);
  std::ostringstream os;
  const Prepared p =
      PrepareReadings(observations, ReferenceTemperature(observations), os, "reading");
  HeldFit h;
  h.acid = start;
  if (!p.error.empty()) return h;
  const Box box = ToInternal(o.bounds, p.temperature_k);
  FitProblem f;
  f.x = StartFrom(start, p.temperature_k, box);
  Build(f, p, o, box);
  double cost = 0.0;
  if (!f.problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr) ||
      !Finite(cost)) {
    return h;
  }
  const int index = held == FitParameter::kAf ? 0 : 1;
  f.hold = std::make_unique<ceres::SubsetManifold>(2, std::vector<int>{index});
  f.problem.SetManifold(f.x.data(), f.hold.get());
  const ceres::Solver::Summary summary = RunSolver(f, o, nullptr);
  h.acid = ToNatural(f.x, p.temperature_k);
  h.cost = summary.final_cost;
  h.ok = Solved(summary) && Finite(f.x[0]) && Finite(f.x[1]) && Finite(h.cost);
  return h;
}

std::string ToString(const ActiveBounds& b) {
  std::string s;
  const auto add = [&s](bool on, const char* name) {
    if (!on) return;
    if (!s.empty()) s += ",";
    s += name;
  };
  add(b.af_lower, "af_lower");
  add(b.af_upper, "af_upper");
  add(b.dgf_lower, "dgf_lower");
  add(b.dgf_upper, "dgf_upper");
  return s.empty() ? "none" : s;
}

}  // namespace pmbc::estimation
