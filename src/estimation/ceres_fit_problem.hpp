// The Ceres problem of a fit of the fictitious acid (internal to src/estimation): the
// readings prepared for the residuals, the parameter box in (log10 Af, pKa_f), the problem
// with its cost and loss functions, and the solver run with its bound watch. Estimate,
// FitWithHeldParameter and EstimateCovariance build on it. [docs/estimation.md]
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "estimation/estimator_ceres.hpp"
#include "estimation/residuals.hpp"

namespace pmbc::estimation::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline bool Finite(double x) { return std::isfinite(x); }

// The readings in the form the residuals take, at the fit's reference temperature.
struct Prepared {
  double temperature_k = 298.0;      // T_ref: the parameter is pKa_f at this temperature
  std::vector<PointReading> points;  // one per reading
  std::vector<bool> active;          // positive weight
  int m = 0;                         // active readings
  std::string error;                 // non-empty: the data cannot be fitted
};

// `os` may already hold an error about the data as a whole (it is then the one reported);
// `noun` names a reading in messages ("point" for the controller's three).
Prepared PrepareReadings(std::span<const Observation> obs,
                         double t_ref,
                         std::ostringstream& os,
                         const char* noun);

// The controller's three readings: one temperature, the mean of influent and effluent, as
// AdaptPar [PMBC.BAS AdaptPar]; dilution from the flows.
Prepared Prepare(const EstimationData& d, const std::array<double, kNumPoints>& weights);

// T_ref of a batch: the midrange of its temperatures (exactly T when they are all T).
double ReferenceTemperature(std::span<const Observation> obs);

//! Throws std::invalid_argument when there is nothing to fit or a weight is invalid.
void CheckObservations(std::span<const Observation> obs);

// The parameter box in (log10 Af, pKa_f) at temperature T.
struct Box {
  std::array<double, 2> lower{};
  std::array<double, 2> upper{};
};

//! d pKa_f / d dGf at T [1/(cal/mol)]: pKa_f = dGf / (R T ln 10).
double PkaPerDgf(double temperature_k);
Box ToInternal(const ParameterBounds& b, double temperature_k);
FictitiousAcid ToNatural(const std::array<double, 2>& x, double temperature_k);
std::array<double, 2> Clamp(std::array<double, 2> x, const Box& box);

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
std::array<int, 2> BoundSides(const std::array<double, 2>& x, const Box& box, double tol);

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

//! Runs Ceres (DENSE_QR, silent) on `f`; `watch` may be nullptr.
ceres::Solver::Summary RunSolver(FitProblem& f,
                                 const EstimatorOptions& o,
                                 ceres::IterationCallback* watch);

//! Ceres converged or the bound watch stopped it.
bool Solved(const ceres::Solver::Summary& s);

//! Adds one residual block per active reading, with the options' residual and loss.
void Build(FitProblem& f, const Prepared& p, const EstimatorOptions& o, const Box& box);

//! The start in (log10 Af, pKa_f): `a`, clamped into the box (the box's middle when `a` is
//! not usable).
std::array<double, 2> StartFrom(const FictitiousAcid& a, double temperature_k, const Box& box);

//! The start of a fit in (log10 Af, pKa_f), inside the box: the closed form when
//! o.start asks for it and it exists (`closed_form` says so), else StartFrom(given_start).
//! Estimate and EstimateStep start from it. (Defined in estimator_ceres.cpp.)
std::array<double, 2> InitialPoint(const Prepared& p,
                                   const EstimatorOptions& o,
                                   const FictitiousAcid& given_start,
                                   const Box& box,
                                   bool* closed_form);

}  // namespace pmbc::estimation::detail
