// Sprvsr: the supervisory controller that ties the estimator, the GMC law, the split and
// the ratio set point together, once per control period. [W89 5.1-5.2; PMBC.BAS Sprvsr]
#pragma once

#include <array>
#include <optional>
#include <string>

#include "control/gmc.hpp"
#include "control/reparam_trigger.hpp"
#include "control/split.hpp"
#include "estimation/base_balance.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"

namespace pmbc::control {

//! Which estimator re-parameterizes the fictitious acid when the trigger fires.
enum class EstimatorKind {
  kThesis,  //!< AdaptPar as printed; its result is used as the listing uses it [PMBC.BAS]
  kCeres,   //!< estimation::Estimate; only kConverged fits replace the model
};

//! Parses "thesis" or "ceres"; throws std::invalid_argument naming the choices.
EstimatorKind ParseEstimatorKind(const std::string& name);
std::string ToString(EstimatorKind kind);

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

//! Every setting of the controller; defaults are the base-case controller of section 6.1.
struct SupervisorOptions {
  double setpoint_ph = 7.0;  //!< e = setpoint - pH_out (the listing hard-codes 7.0D0) [pH]
  GmcOptions gmc;
  TriggerOptions trigger;
  SplitOptions split;
  EstimatorKind estimator_kind = EstimatorKind::kThesis;
  estimation::ThesisEstimatorOptions estimator;  //!< AdaptPar's settings (kThesis)
  estimation::EstimatorOptions ceres;            //!< the Ceres estimator's (kCeres)
  estimation::BaseBalanceOptions base_balance;  //!< the controller's assumed V and bc
  estimation::SsinvDenominator ssinv_denominator = estimation::SsinvDenominator::kListing;
  double base_flow_max_lpm = 1.5;  //!< clip of BF_sp to [0, 1.5] [L/min]
  //! DEVIATION [SPEC 2.5], option only: the text's ratio action, BF_sp = ratio AF at every
  //! pass; the listing changes the set point only at control instants (the default).
  bool ratio_between_instants = false;
  estimation::FictitiousAcid initial_acid;  //!< afic = 5.55D-2, gfic = 4.75D3
  double initial_setpoint_lpm = 1.11;       //!< ebfsp = 1.11D0 [L/min]
  double initial_wastewater_flow_lpm = 2.0; //!< afc = 2.0D0, for ratio = bfsp/afc [L/min]
};

//! nullopt when valid, else what is wrong (names the setting, its unit, the allowed range).
std::optional<std::string> Validate(const SupervisorOptions& o);

//! What the controller reads each pass (all measured; nothing of the true plant).
struct ControllerInputs {
  double ph_out_measured = 7.0;          //!< ephoutc [pH]
  std::array<double, 3> ph_filtered{};   //!< ephincf, eph2cf, ephoutcf [pH]
  double wastewater_flow_lpm = 2.0;      //!< eafcf, filtered [L/min]
  double base_flow_lpm = 1.11;           //!< ebfcf, filtered [L/min]
  double influent_temperature_k = 298.0; //!< etinc [K]
  double effluent_temperature_k = 298.0; //!< etoutc [K]
};

//! What one pass of the supervisor did.
struct SupervisorStep {
  bool control_instant = false;  //!< time > ctltime
  bool adapted = false;          //!< the trigger fired and the estimator ran
  double error = 0.0;            //!< e = setpoint - pH_out,measured at the instant [pH]
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorOptions& options);

  //! One pass at the listing's `time` [s] (control only when time > ctltime) with CalBase's
  //! base estimates. Updates the set point, the split and the model.
  SupervisorStep Step(double time_s,
                      const ControllerInputs& in,
                      const estimation::BaseEstimates& base);

  double setpoint_lpm() const { return ebfsp_; }    //!< ebfsp, the base flow set point [L/min]
  double split() const { return split_; }           //!< the split in force [-]
  const estimation::FictitiousAcid& acid() const { return acid_; }
  const SteadyStateFilter& filter() const { return filter_; }
  double ph_ss_target() const { return phss_; }     //!< last GMC target [pH]
  double error_integral() const { return eint_; }   //!< [pH s]
  int adaptpar_calls() const { return adaptpar_calls_; }  //!< AdaptPar calls (kThesis)
  int adaptpar_not_converged() const { return adaptpar_not_converged_; }
  const FitCounts& fit_counts() const { return fits_; }   //!< either estimator

 private:
  SupervisorOptions o_;
  double ctltime_ = 0.0;
  double eint_ = 0.0;
  double ratio_ = 0.0;
  double ebfsp_ = 1.11;
  double split_ = 0.6;
  double phss_ = 0.0;
  SteadyStateFilter filter_;
  estimation::FictitiousAcid acid_;
  int adaptpar_calls_ = 0;
  int adaptpar_not_converged_ = 0;
  FitCounts fits_;
};

}  // namespace pmbc::control
