#include "model/ida_engine.hpp"

#include <ida/ida_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "model/eigen_linear_solver.hpp"
#include "model/equilibrium.hpp"
#include "model/fast_nvector.hpp"
#include "model/triangular_linear_solver.hpp"

namespace pmbc::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A vessel's stream made legal for the scalar solve: IDA's iterates may undershoot a
// concentration that decays to 0 by a rounding-sized amount. Counted, never silent.
Composition NonNegative(Composition c, long long& clamps) {
  for (double* v : {&c.weak_acid, &c.strong_acid, &c.salt, &c.base}) {
    if (*v < 0.0) {
      *v = 0.0;
      ++clamps;
    }
  }
  return c;
}

}  // namespace

IdaEngine::IdaEngine(const PlantParams& params,
                     const PlantState& initial,
                     const IdaOptions& options)
    : PlantEngine(params),
      params_(params),
      options_(options),
      dae_(params, options.formulation, options.algebra, options.outlet_integral),
      state_(initial) {
  if (auto err = Validate(options)) throw std::invalid_argument("IdaEngine: " + *err);
  if (!(params.dt_s > 0.0) || !std::isfinite(params.dt_s)) {
    throw std::invalid_argument("IdaEngine: dt must be finite and > 0 s");
  }
  ph_guess_.fill(kNaN);
  const auto n = static_cast<sunindextype>(dae_.size());
  y_.reset(CheckNew(N_VNew_Serial(n, ctx_), "N_VNew_Serial"));
  yp_.reset(CheckNew(N_VNew_Serial(n, ctx_), "N_VNew_Serial"));
  id_.reset(CheckNew(N_VNew_Serial(n, ctx_), "N_VNew_Serial"));
  atol_.reset(CheckNew(N_VNew_Serial(n, ctx_), "N_VNew_Serial"));
  if (options.fast_vector_ops) {
    for (N_Vector v : {y_.get(), yp_.get(), id_.get(), atol_.get()}) UseFastSerialOps(v);
  }
  N_VConst(0.0, y_.get());
  N_VConst(0.0, yp_.get());
  dae_.SetState(initial, Span(y_.get()));
  dae_.DifferentialId(Span(id_.get()));
  // Weights 1 / (rtol |y_i| + atol_i), atol by kind of component.
  const std::span<double> atol = Span(atol_.get());
  for (std::size_t v = 0; v < dae_.vessels(); ++v) {
    for (std::size_t c = 0; c < MixerDae::kComponents; ++c) {
      const auto comp = static_cast<VesselComponent>(c);
      atol[dae_.Index(v, comp)] = comp == VesselComponent::kTemperature
                                      ? options.atol_temperature
                                      : options.atol_concentration;
    }
  }
  if (dae_.outlet_integral()) {  // Q ~ c dt
    for (std::size_t c = 0; c < MixerDae::kComponents; ++c) {
      const auto comp = static_cast<VesselComponent>(c);
      atol[dae_.OutletIntegralIndex(comp)] = atol[dae_.Index(0, comp)] * params.dt_s;
    }
  }
  rel_.assign(dae_.size(), options.rtol);
  for (std::size_t i = dae_.differential_size(); i < dae_.size(); ++i) {
    if (options.formulation == IdaFormulation::kXDelta) {
      atol[i] = options.atol_concentration;
    } else if (options.ph_absolute_tolerance) {
      atol[i] = options.rtol / std::log(10.0) + options.atol_ph;  // rtol of [H+]
      rel_[i] = 0.0;
    } else {
      atol[i] = options.atol_ph;
    }
  }

  mem_.reset(CheckNew(IDACreate(ctx_), "IDACreate"));
  void* mem = mem_.get();
  CheckIda(IDASetErrHandlerFn(mem, &IdaEngine::ErrorHandler, this), "IDASetErrHandlerFn");
  CheckIda(IDAInit(mem, &IdaEngine::ResidualCallback, 0.0, y_.get(), yp_.get()), "IDAInit");
  CheckIda(IDAWFtolerances(mem, &IdaEngine::WeightsCallback), "IDAWFtolerances");
  CheckIda(IDASetUserData(mem, this), "IDASetUserData");
  CheckIda(IDASetId(mem, id_.get()), "IDASetId");
  if (dae_.points() > 0) {
    CheckIda(IDASetSuppressAlg(mem, options.ph_in_error_test ? SUNFALSE : SUNTRUE),
             "IDASetSuppressAlg");
  }
  CheckIda(IDASetMaxOrd(mem, options.max_order), "IDASetMaxOrd");
  CheckIda(IDASetNonlinConvCoef(mem, options.nonlinear_convergence_coefficient),
           "IDASetNonlinConvCoef");
  CheckIda(IDASetMaxNumSteps(mem, options.max_steps), "IDASetMaxNumSteps");
  CheckIda(IDASetEtaMax(mem, options.eta_max), "IDASetEtaMax");
  if (std::isfinite(options.max_step_s)) {
    CheckIda(IDASetMaxStep(mem, options.max_step_s), "IDASetMaxStep");
  }
  a_.reset(CheckNew(SUNDenseMatrix(n, n, ctx_), "SUNDenseMatrix"));
  if (options.linear_solver == IdaLinearSolver::kBlockTriangular) {
    ls_ = MakeBlockTriangularLinearSolver(ctx_, dae_.size(), dae_.DiagonalBlocks());
  } else if (options.linear_solver == IdaLinearSolver::kEigen) {
    ls_ = MakeEigenDenseLinearSolver(ctx_, dae_.size());
  } else {
    ls_.reset(CheckNew(SUNLinSol_Dense(y_.get(), a_.get(), ctx_), "SUNLinSol_Dense"));
  }
  CheckIda(IDASetLinearSolver(mem, ls_.get(), a_.get()), "IDASetLinearSolver");
  CheckIda(IDASetJacFn(mem, &IdaEngine::JacobianCallback), "IDASetJacFn");
  saved_y_.resize(dae_.size());
  work_.resize(dae_.size());
  saved_yp_.resize(dae_.size());
}

int IdaEngine::ResidualCallback(
    sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* self) noexcept {
  try {
    auto* e = static_cast<IdaEngine*>(self);
    ++e->stats_.ida_residual_evals;
    // Test hook: an unrecoverable failure from fail_at_s on.
    if (static_cast<double>(e->sample_) * e->params_.dt_s + t >= e->options_.fail_at_s) return -1;
    return e->dae_.Residual(t, Span(y), Span(yp), Span(r));
  } catch (...) {
    return -1;
  }
}

int IdaEngine::JacobianCallback(sunrealtype /*t*/,
                                sunrealtype cj,
                                N_Vector y,
                                N_Vector /*yp*/,
                                N_Vector /*r*/,
                                SUNMatrix jac,
                                void* self,
                                N_Vector /*tmp1*/,
                                N_Vector /*tmp2*/,
                                N_Vector /*tmp3*/) noexcept {
  try {
    auto* e = static_cast<IdaEngine*>(self);
    ++e->stats_.ida_jacobian_evals;
    const std::size_t n = e->dae_.size();
    // SUNDIALS's dense matrix is column-major and contiguous, as MixerDae::Jacobian writes.
    return e->dae_.Jacobian(cj, Span(y), std::span<double>(SUNDenseMatrix_Data(jac), n * n));
  } catch (...) {
    return -1;
  }
}

int IdaEngine::WeightsCallback(N_Vector y, N_Vector ewt, void* self) noexcept {
  const auto* e = static_cast<const IdaEngine*>(self);
  const std::span<const double> yv = Span(y);
  const std::span<double> w = Span(ewt);
  const std::span<const double> atol = Span(e->atol_.get());
  for (std::size_t i = 0; i < yv.size(); ++i) {
    const double tol = e->rel_[i] * std::abs(yv[i]) + atol[i];
    if (!(tol > 0.0)) return -1;  // IDA: a weight that is not positive
    w[i] = 1.0 / tol;
  }
  return 0;
}

void IdaEngine::ErrorHandler(
    int error_code, const char* /*module*/, const char* function, char* msg, void* self) noexcept {
  if (error_code >= 0) return;  // warnings: the counters and the flags say enough
  try {
    auto* e = static_cast<IdaEngine*>(self);
    e->last_message_ = std::string(function ? function : "") + ": " + (msg ? msg : "");
  } catch (...) {
  }
}

void IdaEngine::Harvest() {
  void* mem = mem_.get();
  long v = 0;
  if (IDAGetNumSteps(mem, &v) == IDA_SUCCESS) stats_.ida_steps += v;
  if (IDAGetNumNonlinSolvIters(mem, &v) == IDA_SUCCESS) stats_.ida_nonlinear_iterations += v;
  if (IDAGetNumNonlinSolvConvFails(mem, &v) == IDA_SUCCESS) stats_.ida_nonlinear_conv_failures += v;
  if (IDAGetNumErrTestFails(mem, &v) == IDA_SUCCESS) stats_.ida_error_test_failures += v;
}

void IdaEngine::FailIda(
    const char* call, int flag, double t_local, const char* flag_name, std::string message) {
  const std::span<double> y = Span(y_.get());
  EngineFailureInfo info;
  info.engine = name();
  info.sample = sample_;
  info.time_s = static_cast<double>(sample_) * params_.dt_s + t_local;
  info.flag = flag;
  info.flag_name = flag_name ? flag_name : IdaFlagName(flag);
  info.call = call;
  info.message = flag_name ? std::move(message) : last_message_;
  info.state = dae_.State(y);
  if (!params_.blender) info.state.blender = state_.blender;
  info.ph[0] = influent_ph_;
  for (std::size_t j = dae_.first_point(); j < dae_.first_point() + dae_.points(); ++j) {
    info.ph[j] = dae_.Ph(j, y);
  }
  // Leave the engine at the last completed sample.
  std::copy(saved_y_.begin(), saved_y_.end(), y.begin());
  std::copy(saved_yp_.begin(), saved_yp_.end(), Span(yp_.get()).begin());
  throw EngineFailure(std::move(info));
}

double IdaEngine::SolvePoint(std::size_t point, double t_local) {
  static constexpr const char* kPointName[] = {"influent", "midpoint", "effluent", "blender"};
  const std::span<double> y = Span(y_.get());
  SpeciationOptions o;
  o.ph_guess = dae_.HasAlgebraic(point) ? dae_.Ph(point, y) : ph_guess_[point];
  const Composition c =
      NonNegative(dae_.PointComposition(point, y), stats_.ida_clamped_concentrations);
  SpeciationResult r;
  try {
    r = SolveSpeciation(c, dae_.dg_cal_per_mol(), dae_.PointTemperature(point, y), o);
  } catch (const std::invalid_argument& e) {
    FailIda("SolveSpeciation",
            0,
            t_local,
            kFailSpeciationRefused,
            std::string("at the ") + kPointName[point] + ": " + e.what());
  }
  stats_.speciation_iterations += r.iterations;
  if (r.status != SpeciationStatus::kConverged) {
    ++stats_.not_converged;
    FailIda("SolveSpeciation",
            0,
            t_local,
            kFailSpeciationCap,
            std::string("the speciation at the ") + kPointName[point] + " did not converge in " +
                std::to_string(r.iterations) + " iterations");
  }
  if (dae_.HasAlgebraic(point)) dae_.SetAlgebraic(point, r, y);
  ph_guess_[point] = r.ph;
  return r.ph;
}

void IdaEngine::InitialiseAlgebraic() {
  const std::span<double> y = Span(y_.get());
  for (std::size_t j = dae_.first_point(); j < dae_.first_point() + dae_.points(); ++j) {
    if (options_.initial_ph_guess) {
      dae_.SetAlgebraicFromPh(j, *options_.initial_ph_guess, y);
    } else {
      (void)SolvePoint(j, 0.0);
    }
  }
}

double IdaEngine::CurvatureStep() {
  const std::span<const double> y = Span(y_.get());
  const std::span<const double> yp = Span(yp_.get());
  const std::span<double> ypp(work_);
  // Forward difference of y'_a over 1e-4 of the sample: O(1e-4) relative truncation.
  if (dae_.SecondDerivatives(y, yp, ypp, 1e-4 * params_.dt_s) != 0) return 0.0;
  const std::span<const double> atol = Span(atol_.get());
  const std::size_t in_test = options_.ph_in_error_test ? dae_.size() : dae_.differential_size();
  double sum = 0.0;
  for (std::size_t i = 0; i < in_test; ++i) {
    const double w = ypp[i] / (rel_[i] * std::abs(y[i]) + atol[i]);
    sum += w * w;
  }
  // IDA's WRMS norm divides by every component, masked or not.
  const double norm = std::sqrt(sum / static_cast<double>(dae_.size()));
  // BDF1: local error ~ (h^2 / 2) y''  [IDA Eq. 7]
  if (!(norm > 0.0) || !std::isfinite(norm)) return params_.dt_s;
  return std::min(params_.dt_s, options_.initial_step_safety * std::sqrt(2.0 / norm));
}

void IdaEngine::ReInit() {
  CheckIda(IDAReInit(mem_.get(), 0.0, y_.get(), yp_.get()), "IDAReInit");
  ++stats_.ida_restarts;
}

void IdaEngine::Restart() {
  void* mem = mem_.get();
  const std::span<double> y = Span(y_.get());
  const std::span<double> yp = Span(yp_.get());
  double h0 = options_.initial_step == IdaInitialStep::kLast ? next_step_s_ : 0.0;
  const bool scalar = options_.restart == IdaRestart::kScalar || dae_.points() == 0;
  if (dae_.outlet_integral()) {  // each sample's integral from 0
    for (std::size_t c = 0; c < MixerDae::kComponents; ++c) {
      y[dae_.OutletIntegralIndex(static_cast<VesselComponent>(c))] = 0.0;
    }
  }
  influent_ph_ = std::numeric_limits<double>::quiet_NaN();  // a failure below reports none
  influent_ph_ = SolvePoint(0, 0.0);  // constant over the sample: outside the DAE
  if (scalar) {
    // y_a by the scalar solve, y'_d = f(y_d), y'_a from the differentiated constraint.
    for (std::size_t j = dae_.first_point(); j < dae_.first_point() + dae_.points(); ++j) {
      (void)SolvePoint(j, 0.0);
    }
    dae_.DifferentialSlopes(y, yp);
    if (dae_.AlgebraicSlopes(y, yp) != 0) FailIda("AlgebraicSlopes", IDA_RES_FAIL, 0.0);
    ReInit();
  } else {
    // IDACalcIC(IDA_YA_YDP_INIT): y_a and y'_d from y_d, starting from the previous pH.
    ReInit();
    CheckIda(IDASetInitStep(mem, h0), "IDASetInitStep");
    ++stats_.ida_calc_ic_calls;
    const int flag = IDACalcIC(mem, IDA_YA_YDP_INIT, params_.dt_s);
    if (flag < 0) {
      Harvest();
      FailIda("IDACalcIC", flag, 0.0);
    }
    CheckIda(IDAGetConsistentIC(mem, y_.get(), yp_.get()), "IDAGetConsistentIC");
    if (options_.restart == IdaRestart::kCalcIcSlope) {
      // IDACalcIC leaves y'_a as it was given (the previous stop time's): complete it.
      Harvest();
      if (dae_.AlgebraicSlopes(y, yp) != 0) FailIda("AlgebraicSlopes", IDA_RES_FAIL, 0.0);
      ReInit();
    }
  }
  if (options_.initial_step == IdaInitialStep::kCurvature) h0 = CurvatureStep();
  CheckIda(IDASetInitStep(mem, h0), "IDASetInitStep");
  CheckIda(IDASetStopTime(mem, params_.dt_s), "IDASetStopTime");
}

PointValues IdaEngine::Advance(const MixerInputs& in) {
  dae_.SetInputs(in);
  std::copy(Span(y_.get()).begin(), Span(y_.get()).end(), saved_y_.begin());
  std::copy(Span(yp_.get()).begin(), Span(yp_.get()).end(), saved_yp_.begin());
  last_message_.clear();
  if (sample_ == 0) InitialiseAlgebraic();
  Restart();
  sunrealtype t_reached = 0.0;
  const int flag = IDASolve(mem_.get(), params_.dt_s, &t_reached, y_.get(), yp_.get(), IDA_NORMAL);
  Harvest();
  if (flag < 0) FailIda("IDASolve", flag, t_reached);
  sunrealtype h_next = 0.0;
  if (IDAGetCurrentStep(mem_.get(), &h_next) == IDA_SUCCESS) next_step_s_ = h_next;

  const std::span<const double> y = Span(y_.get());
  if (dae_.outlet_integral()) {
    auto q = [&](VesselComponent c) { return y[dae_.OutletIntegralIndex(c)]; };
    outlet_integral_.composition = {.weak_acid = q(VesselComponent::kWeakAcid),
                                    .strong_acid = q(VesselComponent::kStrongAcid),
                                    .salt = q(VesselComponent::kSalt),
                                    .base = q(VesselComponent::kBase)};
    outlet_integral_.temperature_k = q(VesselComponent::kTemperature);
  }
  PlantState s = dae_.State(y);
  if (!params_.blender) s.blender = state_.blender;  // no blender: left as it was
  state_ = s;
  ++stats_.steps;
  PointValues out;
  out.temperature_k = {
      in.influent.temperature_k, state_.mixers[0].temperature_k, state_.mixers[1].temperature_k};
  const std::size_t points = params_.blender ? 4 : 3;
  std::array<double, 4> ph{kNaN, kNaN, kNaN, kNaN};
  for (std::size_t j = 0; j < points; ++j) {
    ph[j] = j == 0                 ? influent_ph_
            : dae_.HasAlgebraic(j) ? dae_.Ph(j, y)
                                   : SolvePoint(j, params_.dt_s);
  }
  out.ph = {ph[0], ph[1], ph[2]};
  if (params_.blender) {
    out.temperature_blend_k = state_.blender.temperature_k;
    out.ph_blend = ph[3];
  }
  ++sample_;
  return out;
}

}  // namespace pmbc::model
