#include "estimation/estimator_ceres.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/SVD>
#include <ceres/ceres.h>

#include "estimation/residuals.hpp"
#include "model/units.hpp"
#include "model/water.hpp"

namespace pmbc::estimation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
//! Below this sigma_min / sigma_max (scaled columns) the 2x2 start system is singular.
constexpr double kStartSingularRatio = 1e-12;
//! Refused trial steps in a row before Ceres gives up (each one shrinks the trust region).
constexpr int kMaxConsecutiveInvalidSteps = 40;

// The readings in the form the residuals take, at the fit's reference temperature.
struct Prepared {
  double temperature_k = 298.0;       // T_ref: the parameter is pKa_f at this temperature
  std::vector<PointReading> points;   // one per reading
  std::vector<bool> active;           // positive weight
  int m = 0;                          // active readings
  std::string error;                  // non-empty: the data cannot be fitted
};

bool Finite(double x) { return std::isfinite(x); }

// `os` may already hold an error about the data as a whole (it is then the one reported);
// `noun` names a reading in messages ("point" for the controller's three).
Prepared PrepareReadings(std::span<const Observation> obs,
                         double t_ref,
                         std::ostringstream& os,
                         const char* noun) {
  Prepared p;
  p.temperature_k = t_ref;
  double sum_w = 0.0;
  for (const Observation& r : obs) sum_w += r.weight;
  const double n = static_cast<double>(obs.size());
  p.points.resize(obs.size());
  p.active.resize(obs.size());
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const Observation& r = obs[k];
    p.active[k] = r.weight > 0.0;
    if (!p.active[k]) continue;
    ++p.m;
    if (os.tellp() == 0 && (!Finite(r.ph) || !Finite(r.base) || r.base < 0.0)) {
      os << "invalid data: " << noun << " " << k + 1 << " pH " << r.ph << ", base " << r.base
         << " mol/L";
    }
    if (os.tellp() == 0 && (!(r.temperature_k > 0.0) || !Finite(r.temperature_k))) {
      os << "invalid data: " << noun << " " << k + 1 << " temperature " << r.temperature_k
         << " K";
    }
    if (os.tellp() == 0 && (!(r.dilution > 0.0) || !Finite(r.dilution))) {
      os << "invalid data: " << noun << " " << k + 1 << " dilution " << r.dilution
         << " must be > 0";
    }
    // w_i' = n w_i / sum_j w_j, applied as sqrt(w_i') r_i
    p.points[k] = PointReading{.ph = r.ph,
                               .base = r.base,
                               .dilution = r.dilution,
                               .kw = model::WaterIonProduct(r.temperature_k),
                               .sqrt_weight = std::sqrt(n * r.weight / sum_w),
                               .pka_scale = t_ref / r.temperature_k};
  }
  p.error = os.str();
  return p;
}

// The controller's three readings: one temperature, the mean of influent and effluent, as
// AdaptPar [PMBC.BAS AdaptPar]; dilution from the flows.
Prepared Prepare(const EstimationData& d, const std::array<double, kNumPoints>& weights) {
  std::ostringstream os;
  const double t = (d.influent_temperature_k + d.effluent_temperature_k) / 2.0;
  if (!(t > 0.0) || !Finite(t)) {
    os << "invalid data: mean temperature " << t << " K";
  } else if (!(d.wastewater_flow_lpm > 0.0) || !Finite(d.wastewater_flow_lpm)) {
    os << "invalid data: wastewater flow " << d.wastewater_flow_lpm << " L/min must be > 0";
  } else if (!(d.base_flow_lpm >= 0.0) || !Finite(d.base_flow_lpm)) {
    os << "invalid data: base flow " << d.base_flow_lpm << " L/min must be >= 0";
  } else if (!(d.split >= 0.0 && d.split <= 1.0)) {
    os << "invalid data: split " << d.split << " outside [0, 1]";
  }
  const std::array<Observation, kNumPoints> obs = Observations(d, weights);
  return PrepareReadings(obs, t, os, "point");
}

// T_ref of a batch: the midrange of its temperatures (exactly T when they are all T).
double ReferenceTemperature(std::span<const Observation> obs) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Observation& r : obs) {
    if (!(r.weight > 0.0) || !(r.temperature_k > 0.0) || !Finite(r.temperature_k)) continue;
    lo = std::min(lo, r.temperature_k);
    hi = std::max(hi, r.temperature_k);
  }
  return lo <= hi ? lo + 0.5 * (hi - lo) : kNaN;
}

void CheckObservations(std::span<const Observation> obs) {
  if (obs.empty()) throw std::invalid_argument("no readings to fit: give at least one");
  double sum = 0.0;
  for (const Observation& r : obs) {
    if (!(r.weight >= 0.0) || !Finite(r.weight)) {
      throw std::invalid_argument("reading weight " + std::to_string(r.weight) +
                                  " must be finite and >= 0");
    }
    sum += r.weight;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("at least one reading weight must be > 0");
}

// The parameter box in (log10 Af, pKa_f) at temperature T.
struct Box {
  std::array<double, 2> lower{};
  std::array<double, 2> upper{};
};

double PkaPerDgf(double temperature_k) {
  return 1.0 / (model::kGasConstant * temperature_k * model::kLn10);
}

Box ToInternal(const ParameterBounds& b, double temperature_k) {
  const double s = PkaPerDgf(temperature_k);
  return Box{.lower = {std::log10(b.af_min), b.dgf_min * s},
             .upper = {std::log10(b.af_max), b.dgf_max * s}};
}

FictitiousAcid ToNatural(const std::array<double, 2>& x, double temperature_k) {
  return FictitiousAcid{.af = std::pow(10.0, x[0]), .dgf = x[1] / PkaPerDgf(temperature_k)};
}

std::array<double, 2> Clamp(std::array<double, 2> x, const Box& box) {
  for (std::size_t j = 0; j < 2; ++j) x[j] = std::clamp(x[j], box.lower[j], box.upper[j]);
  return x;
}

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

// A Ceres problem that does not own its cost and loss functions: the unique_ptrs do, and
// are destroyed after the Problem (declared last, destroyed first). Not movable, since the
// Problem holds the address of x.
struct FitProblem {
  FitProblem() = default;
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

  std::array<double, 2> x{};  // log10 Af, pKa_f
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<std::unique_ptr<ceres::LossFunction>> losses;
  std::unique_ptr<ceres::Manifold> hold;  // SubsetManifold holding a coordinate on its bound
  std::vector<ceres::ResidualBlockId> blocks;
  ceres::Problem problem{ProblemOptions()};
};

// -1 on the lower bound, +1 on the upper, 0 inside, per coordinate.
std::array<int, 2> BoundSides(const std::array<double, 2>& x, const Box& box, double tol) {
  std::array<int, 2> side{};
  for (std::size_t j = 0; j < 2; ++j) {
    if (x[j] <= box.lower[j] + tol) {
      side[j] = -1;
    } else if (x[j] >= box.upper[j] - tol) {
      side[j] = 1;
    }
  }
  return side;
}

// Ceres handles bounds by projecting its trust-region steps onto the box; with a bound
// active the projected steps are poor and convergence becomes linear (ratio about 0.5 per
// iteration: 50 iterations without meeting the tolerances). This callback stops the solve
// once a coordinate has sat on a bound for kPatience accepted iterations; Estimate then
// holds it there and solves for the other one (an active-set step), and checks the sign of
// the gradient (KKT).
class BoundWatch final : public ceres::IterationCallback {
 public:
  BoundWatch(const std::array<double, 2>& x, const Box& box, double tol)
      : x_(x), box_(box), tol_(tol) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration > 0 && !s.step_is_successful) return ceres::SOLVER_CONTINUE;
    const std::array<int, 2> side = BoundSides(x_, box_, tol_);
    run_ = (side[0] != 0 || side[1] != 0) ? run_ + 1 : 0;
    return run_ >= kPatience ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  static constexpr int kPatience = 3;
  const std::array<double, 2>& x_;  // the state Ceres updates every iteration
  Box box_;
  double tol_ = 0.0;
  int run_ = 0;
};

ceres::Solver::Summary RunSolver(FitProblem& f,
                                 const EstimatorOptions& o,
                                 ceres::IterationCallback* watch) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  // A trial step the functors refuse (10^x overflows) halves the trust region; Ceres's
  // default of 5 such steps in a row ends the solve with FAILURE (and an unconditional
  // LOG(ERROR)) before the region is small enough when the box is wide.
  so.max_num_consecutive_invalid_steps = kMaxConsecutiveInvalidSteps;
  if (watch != nullptr) {
    so.callbacks.push_back(watch);
    so.update_state_every_iteration = true;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, &f.problem, &summary);
  return summary;
}

bool Solved(const ceres::Solver::Summary& s) {
  return s.termination_type == ceres::CONVERGENCE || s.termination_type == ceres::USER_SUCCESS;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const EstimatorOptions& o) {
  switch (o.loss) {
    case LossKind::kTrivial:
      return nullptr;
    case LossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(o.loss_scale);
    case LossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
  }
  return nullptr;
}

void Build(FitProblem& f, const Prepared& p, const EstimatorOptions& o, const Box& box) {
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    if (!p.active[k]) continue;
    std::unique_ptr<ceres::CostFunction> cost;
    if (o.residual == ResidualKind::kInvertedEquilibrium) {
      // AutoDiffCostFunction owns the functor (Ceres 2.1 takes it by pointer).
      cost = std::make_unique<ceres::AutoDiffCostFunction<InvertedEquilibriumResidual, 1, 2>>(
          new InvertedEquilibriumResidual(p.points[k]));
    } else {
      cost = std::make_unique<ceres::AutoDiffCostFunction<PhResidual, 1, 2>>(
          new PhResidual(p.points[k], o.ph_sd));
    }
    std::unique_ptr<ceres::LossFunction> loss = MakeLoss(o);
    f.blocks.push_back(f.problem.AddResidualBlock(cost.get(), loss.get(), f.x.data()));
    f.costs.push_back(std::move(cost));
    if (loss) f.losses.push_back(std::move(loss));
  }
  for (int j = 0; j < 2; ++j) {
    const auto k = static_cast<std::size_t>(j);
    f.problem.SetParameterLowerBound(f.x.data(), j, box.lower[k]);
    f.problem.SetParameterUpperBound(f.x.data(), j, box.upper[k]);
  }
}

CovarianceResult ComputeCovariance(FitProblem& f,
                                   const Prepared& p,
                                   const EstimatorOptions& o,
                                   double cost) {
  CovarianceResult c;
  // Jacobian of the (loss-corrected) residuals in (log10 Af, pKa_f), as Ceres Covariance
  // sees it, to test the rank first (Covariance::Compute logs an error when it fails).
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> jac(p.m, 2);
  for (int i = 0; i < p.m; ++i) {
    double ci = 0.0;
    double ri = 0.0;
    double* jrow[1] = {jac.data() + 2 * i};
    if (!f.problem.EvaluateResidualBlock(
            f.blocks[static_cast<std::size_t>(i)], true, &ci, &ri, jrow)) {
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
  // C(Af, dGf) = T C(log10 Af, pKa) T' with T = diag(dAf/dlog10Af, ddGf/dpKa)
  //            = diag(Af ln10, R T ln10)
  const Eigen::Map<const Eigen::Matrix2d> cint(cx);
  const double af = std::pow(10.0, f.x[0]);
  const Eigen::Vector2d t(af * model::kLn10, 1.0 / PkaPerDgf(p.temperature_k));
  c.covariance = c.residual_variance * (t.asDiagonal() * cint * t.asDiagonal());
  c.af_standard_error = std::sqrt(c.covariance(0, 0));
  c.dgf_standard_error = std::sqrt(c.covariance(1, 1));
  c.computed = c.covariance.allFinite();
  return c;
}

std::array<double, 2> StartFrom(const FictitiousAcid& a, double temperature_k, const Box& box) {
  // An unusable given start (Af <= 0, not finite) goes to the middle of the box.
  const double la =
      a.af > 0.0 && Finite(a.af) ? std::log10(a.af) : 0.5 * (box.lower[0] + box.upper[0]);
  const double pka =
      Finite(a.dgf) ? a.dgf * PkaPerDgf(temperature_k) : 0.5 * (box.lower[1] + box.upper[1]);
  return Clamp({la, pka}, box);
}

}  // namespace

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
    os << "pH sd " << o.ph_sd << " pH must be > 0 (0.12 raw readings, 0.0786 filtered)";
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
  f.x = StartFrom(given_start, p.temperature_k, box);
  if (o.start == StartKind::kClosedForm) {
    if (const std::optional<LinearStart> s = SolveLinearStart(p)) {
      // E <= 0 or Af <= 0 has no logarithm: that coordinate goes to its lower bound.
      f.x[0] = s->af > 0.0 ? std::log10(s->af) : box.lower[0];
      f.x[1] = s->exgrt > 0.0 ? std::log10(s->exgrt) : box.lower[1];
      f.x = Clamp(f.x, box);
      r.closed_form_start = true;
    }
  }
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
    msg << "; covariance not scaled: no residual degrees of freedom (" << p.m << " points)";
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

ResidualKind ParseResidualKind(const std::string& name) {
  if (name == "inverted") return ResidualKind::kInvertedEquilibrium;
  if (name == "ph") return ResidualKind::kPh;
  throw std::invalid_argument("unknown residual '" + name + "'; choose inverted or ph");
}

LossKind ParseLossKind(const std::string& name) {
  if (name == "trivial") return LossKind::kTrivial;
  if (name == "huber") return LossKind::kHuber;
  if (name == "cauchy") return LossKind::kCauchy;
  throw std::invalid_argument("unknown loss '" + name + "'; choose trivial, huber or cauchy");
}

CovarianceScaling ParseCovarianceScaling(const std::string& name) {
  if (name == "raw") return CovarianceScaling::kRaw;
  if (name == "residual-variance") return CovarianceScaling::kResidualVariance;
  throw std::invalid_argument("unknown covariance scaling '" + name +
                              "'; choose raw or residual-variance");
}

std::string ToString(ResidualKind kind) {
  return kind == ResidualKind::kInvertedEquilibrium ? "inverted" : "ph";
}

std::string ToString(LossKind kind) {
  switch (kind) {
    case LossKind::kTrivial:
      return "trivial";
    case LossKind::kHuber:
      return "huber";
    case LossKind::kCauchy:
      return "cauchy";
  }
  return "?";
}

std::string ToString(CovarianceScaling scaling) {
  return scaling == CovarianceScaling::kRaw ? "raw" : "residual-variance";
}

std::string ToString(EstimationStatus status) {
  switch (status) {
    case EstimationStatus::kConverged:
      return "converged";
    case EstimationStatus::kOnBound:
      return "on_bound";
    case EstimationStatus::kRankDeficient:
      return "rank_deficient";
    case EstimationStatus::kFailed:
      return "failed";
  }
  return "?";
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
