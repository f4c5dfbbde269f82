// What every controller of the closed loop reads and returns, and the interface the closed
// loop drives: the PMBC supervisor (supervisor.hpp) and the conventional PI baseline (pi.hpp).
#pragma once

#include <array>
#include <limits>
#include <string>

#include "common/name_table.hpp"
#include "estimation/base_balance.hpp"
#include "estimation/estimator_ceres.hpp"

namespace pmbc::control {

//! What a controller reads each pass (all measured; nothing of the true plant).
struct ControllerInputs {
  double ph_out_measured = 7.0;           //!< ephoutc [pH]
  std::array<double, 3> ph_filtered{};    //!< ephincf, eph2cf, ephoutcf [pH]
  double wastewater_flow_lpm = 2.0;       //!< eafcf, filtered [L/min]
  double base_flow_lpm = 1.11;            //!< ebfcf, filtered [L/min]
  double influent_temperature_k = 298.0;  //!< etinc [K]
  double effluent_temperature_k = 298.0;  //!< etoutc [K]
};

//! What one pass of a controller did, and its state after it (for the run's records).
struct ControllerStep {
  bool control_instant = false;  //!< a control action was taken in this pass
  bool adapted = false;          //!< the model was re-parameterized in this pass
  double error = 0.0;            //!< e = setpoint - pH_out,measured at the instant [pH]
  double setpoint_lpm = 0.0;     //!< base flow set point after the pass [L/min]
  double split = 0.6;            //!< split as the next pass uses it [-]
  double af_fict = std::numeric_limits<double>::quiet_NaN();       //!< model Af [mol/L]
  double dg_fict = std::numeric_limits<double>::quiet_NaN();       //!< model dGf [cal/mol]
  double sv = std::numeric_limits<double>::quiet_NaN();            //!< filtered sd of pH_out [pH]
  double ph_ss_target = std::numeric_limits<double>::quiet_NaN();  //!< GMC target [pH]
  bool setpoint_clipped = false;  //!< the base flow set point was clipped to 0 or the maximum
  bool target_clipped = false;    //!< the GMC target pH_ss was clipped to [0, 14] (pmbc only)
};

//! Fits by outcome over a run. The thesis estimator's outcomes: not converged in 75
//! iterations is kFailed, exp(dGf/RT) raised to 1 is kOnBound (dGf's lower bound 0).
struct FitCounts {
  int converged = 0;
  int on_bound = 0;
  int rank_deficient = 0;
  int failed = 0;
  int kept_previous = 0;  //!< fits not used: the previous (Af, dGf) was kept (Ceres only)
  int Total() const { return converged + on_bound + rank_deficient + failed; }
  void Count(estimation::EstimationStatus status);
};

//! Counters over a run.
struct ControllerCounters {
  int adaptpar_calls = 0;          //!< AdaptPar calls (thesis estimator) [-]
  int adaptpar_not_converged = 0;  //!< of which the thesis's Newton did not converge [-]
  FitCounts fits;                  //!< parameterizations by outcome, either estimator
};

//! A controller driven once per 0.2 s pass by the closed loop.
class Controller {
 public:
  virtual ~Controller() = default;
  //! One pass at the listing's `time` [s], with CalBase's base estimates.
  virtual ControllerStep Step(double time_s,
                              const ControllerInputs& in,
                              const estimation::BaseEstimates& base) = 0;
  //! The split the next pass uses [-].
  virtual double split() const = 0;
  virtual ControllerCounters counters() const = 0;
};

//! Which controller a run uses.
enum class ControllerKind {
  kPmbc,  //!< the thesis's supervisory GMC with the fictitious-acid model
  kPi,    //!< a PI loop on effluent pH (the conventional baseline)
};

inline constexpr NameTable<ControllerKind> kControllerNames{
    {{ControllerKind::kPmbc, "pmbc"}, {ControllerKind::kPi, "pi"}}};

//! "pmbc" or "pi"; throws std::invalid_argument naming the choices.
inline ControllerKind ParseControllerKind(const std::string& name) {
  return kControllerNames.Parse(name, "controller");
}
inline std::string ToString(ControllerKind kind) {
  return std::string(kControllerNames.Name(kind));
}

}  // namespace pmbc::control
