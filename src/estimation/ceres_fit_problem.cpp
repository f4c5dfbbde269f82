// The Ceres problem of a fit of the fictitious acid: prepared readings, the parameter box,
// the problem's residual blocks, and the solver run with its bound watch. [docs/estimation.md]
#include "estimation/ceres_fit_problem.hpp"

#include <algorithm>
#include <utility>

#include "model/units.hpp"
#include "model/water.hpp"

namespace pmbc::estimation::detail {
namespace {

//! Refused trial steps in a row before Ceres gives up (each one shrinks the trust region).
constexpr int kMaxConsecutiveInvalidSteps = 40;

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

}  // namespace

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
      os << "invalid data: " << noun << " " << k + 1 << " temperature " << r.temperature_k << " K";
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

std::array<double, 2> StartFrom(const FictitiousAcid& a, double temperature_k, const Box& box) {
  // An unusable given start (Af <= 0, not finite) goes to the middle of the box.
  const double la =
      a.af > 0.0 && Finite(a.af) ? std::log10(a.af) : 0.5 * (box.lower[0] + box.upper[0]);
  const double pka =
      Finite(a.dgf) ? a.dgf * PkaPerDgf(temperature_k) : 0.5 * (box.lower[1] + box.upper[1]);
  return Clamp({la, pka}, box);
}

}  // namespace pmbc::estimation::detail
