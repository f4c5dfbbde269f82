#include "model/ida_options.hpp"

#include <cmath>
#include <sstream>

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
  if (!(o.eta_max > 1.0) || !std::isfinite(o.eta_max)) {
    os << "IDA eta_max " << o.eta_max << " must be finite and > 1";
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
  if (!(o.nonlinear_convergence_coefficient > 0.0) ||
      !(o.nonlinear_convergence_coefficient <= 1.0)) {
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

}  // namespace pmbc::model
