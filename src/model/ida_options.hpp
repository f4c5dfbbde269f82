// Settings of the `ida` engine: the plant as one DAE integrated by SUNDIALS IDA
// (ida_engine.hpp). No SUNDIALS types here, so that EngineOptions can carry them.
// The defaults and the ablations are measured in docs/engines.md (section 5).
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "common/name_table.hpp"

namespace pmbc::model {

//! The algebraic unknowns of each measured point. [docs/engines.md, IDA Eqs 2-4]
enum class IdaFormulation {
  //! pH alone, with x and delta eliminated; the residual is ln(cations) - ln(anions) of the
  //! charge balance, dimensionless and nearly linear in pH away from equivalence [IDA Eq. 3].
  kPhLogRatio,
  //! pH alone; the residual is the charge balance F(h) of equilibrium.hpp [mol/L] [IDA Eq. 2].
  kPhChargeBalance,
  //! (x, delta) as the thesis writes them, f1 and f2 [W89 Eqs 3.4.1-3.4.3]; an ablation: its
  //! Newton may reach [H+] = alpha + x + delta <= 0 (the residual then reports +1) [IDA Eq. 4].
  kXDelta,
};
inline constexpr NameTable<IdaFormulation> kIdaFormulationNames{
    {{IdaFormulation::kPhLogRatio, "ph-log-ratio"},
     {IdaFormulation::kPhChargeBalance, "ph-charge-balance"},
     {IdaFormulation::kXDelta, "x-delta"}}};

//! Where the equilibrium is solved.
enum class IdaAlgebra {
  kInDae,       //!< the pH of each point is an algebraic component of the DAE (the engine)
  kAfterwards,  //!< ablation: IDA integrates the balances only (an ODE); SolveSpeciation afterwards
};
inline constexpr NameTable<IdaAlgebra> kIdaAlgebraNames{
    {{IdaAlgebra::kInDae, "dae"}, {IdaAlgebra::kAfterwards, "afterwards"}}};

//! How every restart (each sample: the inputs and dG jump) is made consistent.
enum class IdaRestart {
  //! IDAReInit, then IDACalcIC(IDA_YA_YDP_INIT) from the previous pH; the algebraic slopes
  //! y'_a are left as IDACalcIC leaves them (unchanged from the previous stop time).
  kCalcIc,
  //! As kCalcIc, then y'_a from the differentiated constraint (dr/dy_d y'_d + dr/dp p' = 0)
  //! and IDAReInit with the completed (y, y') [IDA Eq. 6].
  kCalcIcSlope,
  //! No IDACalcIC: each point's pH by the robust scalar SolveSpeciation, warm-started from
  //! the previous pH, y'_d = f(y_d), y'_a as kCalcIcSlope; then IDAReInit. The default
  //! (the fastest, and bracketed: it cannot miss the root).
  kScalar,
};
inline constexpr NameTable<IdaRestart> kIdaRestartNames{
    {{IdaRestart::kScalar, "scalar"},
     {IdaRestart::kCalcIcSlope, "calc-ic-slope"},
     {IdaRestart::kCalcIc, "calc-ic"}}};

//! The first step IDA tries after a restart.
enum class IdaInitialStep {
  kLast,  //!< the step IDA would have taken next at the previous stop time (IDAGetCurrentStep)
  kIda,   //!< IDA's own estimate (0.001 of the interval, reduced so ||h y'|| <= 0.5)
  //! From the second derivative at the restart, so that BDF1's local error (h^2/2) y'' is
  //! within the tolerances: h0 = initial_step_safety sqrt(2 / ||y''||) [IDA Eq. 7]. The default.
  kCurvature,
};
inline constexpr NameTable<IdaInitialStep> kIdaInitialStepNames{
    {{IdaInitialStep::kCurvature, "curvature"},
     {IdaInitialStep::kLast, "last"},
     {IdaInitialStep::kIda, "ida"}}};

//! The direct solver of IDA's Newton iteration matrix.
enum class IdaLinearSolver {
  //! Forward substitution over the matrix's diagonal blocks (triangular_linear_solver.hpp): the
  //! plant's iteration matrix is block lower triangular (docs/engines.md 5.1). The default.
  kBlockTriangular,
  kEigen,  //!< Eigen's dense partial-pivot LU (eigen_linear_solver.hpp), built with pmbc's flags
  kSundialsDense,  //!< SUNDIALS's SUNLinSol_Dense (as the platform's library was built)
};
inline constexpr NameTable<IdaLinearSolver> kIdaLinearSolverNames{
    {{IdaLinearSolver::kBlockTriangular, "triangular"},
     {IdaLinearSolver::kEigen, "eigen"},
     {IdaLinearSolver::kSundialsDense, "dense"}}};

//! Settings of the ida engine. Tolerances: IDA's weights are 1 / (rtol |y_i| + atol_i), but
//! the pH's (ph_absolute_tolerance).
struct IdaOptions {
  double rtol = 1e-5;  //!< relative tolerance of every component ([H+] for the pH) [-]
  double atol_concentration =
      1e-12;                       //!< absolute tolerance of the invariants (and x, delta) [mol/L]
  double atol_temperature = 1e-6;  //!< absolute tolerance of the temperatures [K]
  double atol_ph = 1e-8;           //!< absolute tolerance of the pH components [pH]
  //! The pH's weight is absolute, 1 / (rtol / ln 10 + atol_ph) (IDAWFtolerances): the pH is
  //! already logarithmic, an error e in it is a relative error ln(10) e of [H+], so rtol applies
  //! to [H+]. false: IDA's 1 / (rtol |pH| + atol_ph), which holds a neutral stream's pH (7)
  //! 3.5 times looser than an acid one's (pH 2) for no reason (docs/engines.md 5.5).
  bool ph_absolute_tolerance = true;
  //! The largest step growth factor after a successful step (IDASetEtaMax) [-]; IDA's own is 2.
  //! Tried against the tight-tolerance trap of docs/engines.md 5.4: at 1.2-2 it does not remove
  //! it (max_steps does).
  double eta_max = 2.0;
  int max_order = 5;  //!< BDF order cap, 1..5 (IDASetMaxOrd) [-]
  //! Step cap (IDASetMaxStep) [s]; infinity: none but the sample (the stop time bounds it).
  double max_step_s = std::numeric_limits<double>::infinity();
  //! Steps per sample before IDA_TOO_MUCH_WORK (IDASetMaxNumSteps) [-]. IDA's default, 500,
  //! is meant for long output intervals; with the pH in the error test at tight tolerances a
  //! few samples need thousands (docs/engines.md 5.4), so the cap is per sample and generous.
  long max_steps = 20000;
  //! The pH components in IDA's local error test (false: IDASetSuppressAlg, steps are chosen
  //! by the balances alone and pH is only solved by the corrector).
  bool ph_in_error_test = true;
  //! IDA's safety factor on the Newton convergence test (IDASetNonlinConvCoef): the corrector
  //! stops when its estimated error is below this in the error norm [-] (IDA's default 0.33).
  double nonlinear_convergence_coefficient = 0.33;
  IdaFormulation formulation = IdaFormulation::kPhLogRatio;
  IdaLinearSolver linear_solver = IdaLinearSolver::kBlockTriangular;
  //! The serial N_Vector's arithmetic from pmbc's build (fast_nvector.hpp) instead of the
  //! platform library's; the same operations, faster where the library is unoptimised.
  bool fast_vector_ops = true;
  IdaAlgebra algebra = IdaAlgebra::kInDae;
  IdaRestart restart = IdaRestart::kScalar;
  IdaInitialStep initial_step = IdaInitialStep::kCurvature;
  double initial_step_safety = 0.5;  //!< kCurvature: the factor on sqrt(2 / ||y''||) [-]
  //! The outlet's invariants and temperature integrated over each sample as five more
  //! differential unknowns (MixerDae's outlet integral; IdaEngine::outlet_integral()), for a
  //! mass balance of the engine. Off by default: they enter the error test.
  bool outlet_integral = false;
  //! The algebraic guess of the very first restart [pH]; none: the scalar solve of the initial
  //! state (every later restart starts from the previous pH). For tests of IDACalcIC.
  std::optional<double> initial_ph_guess;
  //! Test hook of the failure path: from this plant time on [s] the residual reports an
  //! unrecoverable error (-1), so IDA fails there. Infinity: never.
  double fail_at_s = std::numeric_limits<double>::infinity();

  bool operator==(const IdaOptions&) const = default;
};

//! nullopt when `o` is valid, else what is wrong (with the value and its unit).
std::optional<std::string> Validate(const IdaOptions& o);

//! Parsers and names of the choices above (the tables'); a parser throws
//! std::invalid_argument naming the choices.
inline IdaFormulation ParseIdaFormulation(const std::string& name) {
  return kIdaFormulationNames.Parse(name, "IDA formulation");
}
inline std::string ToString(IdaFormulation f) { return std::string(kIdaFormulationNames.Name(f)); }
inline IdaAlgebra ParseIdaAlgebra(const std::string& name) {
  return kIdaAlgebraNames.Parse(name, "IDA algebra");
}
inline std::string ToString(IdaAlgebra a) { return std::string(kIdaAlgebraNames.Name(a)); }
inline IdaRestart ParseIdaRestart(const std::string& name) {
  return kIdaRestartNames.Parse(name, "IDA restart");
}
inline std::string ToString(IdaRestart r) { return std::string(kIdaRestartNames.Name(r)); }
inline IdaLinearSolver ParseIdaLinearSolver(const std::string& name) {
  return kIdaLinearSolverNames.Parse(name, "IDA linear solver");
}
inline std::string ToString(IdaLinearSolver s) {
  return std::string(kIdaLinearSolverNames.Name(s));
}
inline IdaInitialStep ParseIdaInitialStep(const std::string& name) {
  return kIdaInitialStepNames.Parse(name, "IDA initial step");
}
inline std::string ToString(IdaInitialStep s) { return std::string(kIdaInitialStepNames.Name(s)); }

}  // namespace pmbc::model
