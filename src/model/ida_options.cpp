#include "model/ida_options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pmbc::model {

std::optional<std::string> Validate(const IdaOptions& o) {
  std::ostringstream os;
  if (!(o.rtol >= 1e-15 && o.rtol <= 1e-2)) {
    os << "IDA rtol " << o.rtol << " must be within 1e-15 to 1e-2";
    return os.str();
  }
  auto atol = [&os](double v, const char* what, const char* unit) -> bool {
    if (v >= 0.0 && std::isfinite(v)) return true;
    os << "IDA atol of the " << what << " " << v << " " << unit << " must be finite and >= 0";
    return false;
  };
  if (!atol(o.atol_concentration, "concentrations", "mol/L") ||
      !atol(o.atol_temperature, "temperatures", "K") || !atol(o.atol_ph, "pH", "pH")) {
    return os.str();
  }
  if (o.max_order < 1 || o.max_order > 5) {
    os << "IDA maximum order " << o.max_order << " must be 1 to 5 (BDF)";
    return os.str();
  }
  if (!(o.max_step_s > 0.0)) {
    os << "IDA maximum step " << o.max_step_s << " s must be > 0 (inf: no limit)";
    return os.str();
  }
  if (o.max_steps < 1) {
    os << "IDA maximum steps per sample " << o.max_steps << " must be >= 1";
    return os.str();
  }
  if (!(o.nonlinear_convergence_coefficient > 0.0) || !(o.nonlinear_convergence_coefficient <= 1.0)) {
    os << "IDA nonlinear convergence coefficient " << o.nonlinear_convergence_coefficient
       << " must be in (0, 1]";
    return os.str();
  }
  if (!(o.initial_step_safety > 0.0) || !std::isfinite(o.initial_step_safety)) {
    os << "IDA initial step safety " << o.initial_step_safety << " must be finite and > 0";
    return os.str();
  }
  if (o.initial_ph_guess && !std::isfinite(*o.initial_ph_guess)) {
    return std::string("IDA initial pH guess must be finite");
  }
  if (std::isnan(o.fail_at_s)) return std::string("IDA fail_at_s must not be NaN");
  return std::nullopt;
}

IdaFormulation ParseIdaFormulation(const std::string& name) {
  if (name == "ph-log-ratio") return IdaFormulation::kPhLogRatio;
  if (name == "ph-charge-balance") return IdaFormulation::kPhChargeBalance;
  if (name == "x-delta") return IdaFormulation::kXDelta;
  throw std::invalid_argument("unknown IDA formulation '" + name +
                              "'; choose ph-log-ratio, ph-charge-balance or x-delta");
}

std::string ToString(IdaFormulation f) {
  switch (f) {
    case IdaFormulation::kPhLogRatio: return "ph-log-ratio";
    case IdaFormulation::kPhChargeBalance: return "ph-charge-balance";
    case IdaFormulation::kXDelta: return "x-delta";
  }
  return "ph-log-ratio";
}

IdaAlgebra ParseIdaAlgebra(const std::string& name) {
  if (name == "dae") return IdaAlgebra::kInDae;
  if (name == "afterwards") return IdaAlgebra::kAfterwards;
  throw std::invalid_argument("unknown IDA algebra '" + name + "'; choose dae or afterwards");
}

std::string ToString(IdaAlgebra a) {
  return a == IdaAlgebra::kAfterwards ? "afterwards" : "dae";
}

IdaRestart ParseIdaRestart(const std::string& name) {
  if (name == "calc-ic") return IdaRestart::kCalcIc;
  if (name == "calc-ic-slope") return IdaRestart::kCalcIcSlope;
  if (name == "scalar") return IdaRestart::kScalar;
  throw std::invalid_argument("unknown IDA restart '" + name +
                              "'; choose calc-ic, calc-ic-slope or scalar");
}

std::string ToString(IdaRestart r) {
  switch (r) {
    case IdaRestart::kCalcIc: return "calc-ic";
    case IdaRestart::kCalcIcSlope: return "calc-ic-slope";
    case IdaRestart::kScalar: return "scalar";
  }
  return "calc-ic-slope";
}

IdaLinearSolver ParseIdaLinearSolver(const std::string& name) {
  if (name == "eigen") return IdaLinearSolver::kEigen;
  if (name == "dense") return IdaLinearSolver::kSundialsDense;
  throw std::invalid_argument("unknown IDA linear solver '" + name + "'; choose eigen or dense");
}

std::string ToString(IdaLinearSolver s) {
  return s == IdaLinearSolver::kSundialsDense ? "dense" : "eigen";
}

IdaInitialStep ParseIdaInitialStep(const std::string& name) {
  if (name == "last") return IdaInitialStep::kLast;
  if (name == "ida") return IdaInitialStep::kIda;
  if (name == "curvature") return IdaInitialStep::kCurvature;
  throw std::invalid_argument("unknown IDA initial step '" + name + "'; choose last, ida or curvature");
}

std::string ToString(IdaInitialStep s) {
  switch (s) {
    case IdaInitialStep::kLast: return "last";
    case IdaInitialStep::kIda: return "ida";
    case IdaInitialStep::kCurvature: return "curvature";
  }
  return "last";
}

}  // namespace pmbc::model
