// Sprvsr: the supervisory controller that ties the estimator, the GMC law, the split and
// the ratio set point together, once per control period. [W89 5.1-5.2; PMBC.BAS Sprvsr]
#pragma once

#include <array>
#include <optional>
#include <string>

#include "common/name_table.hpp"
#include "control/controller.hpp"
#include "control/gmc.hpp"
#include "control/reparam_trigger.hpp"
#include "control/split.hpp"
#include "estimation/base_balance.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "model/influent.hpp"

namespace pmbc::control {

//! Which estimator re-parameterizes the fictitious acid when the trigger fires.
enum class EstimatorKind {
  kThesis,  //!< AdaptPar as printed; its result is used as the listing uses it [PMBC.BAS]
  kCeres,   //!< estimation::EstimateStep; only kConverged fits replace the model
};

//! The estimators' names, shared with `pmbc estimate --estimator` and with the forms of the
//! estimator study (estimation::kStudyFormNames).
inline constexpr NameTable<EstimatorKind> kEstimatorNames{
    {{EstimatorKind::kThesis, estimation::kThesisEstimatorName},
     {EstimatorKind::kCeres, estimation::kCeresEstimatorName}}};

//! Parses "thesis" or "ceres"; throws std::invalid_argument naming the choices.
inline EstimatorKind ParseEstimatorKind(const std::string& name) {
  return kEstimatorNames.Parse(name, "estimator");
}
inline std::string ToString(EstimatorKind kind) { return std::string(kEstimatorNames.Name(kind)); }

//! The library's EstimatorOptions without the covariance (the rank test still runs).
inline estimation::EstimatorOptions ControllerCeresOptions() {
  estimation::EstimatorOptions o;
  o.compute_covariance = false;
  return o;
}

//! Every setting of the controller; defaults are the base-case controller of section 6.1.
struct SupervisorOptions {
  double setpoint_ph = 7.0;  //!< e = setpoint - pH_out (the listing hard-codes 7.0D0) [pH]
  GmcOptions gmc;
  TriggerOptions trigger;
  SplitOptions split;
  EstimatorKind estimator_kind = EstimatorKind::kThesis;
  estimation::ThesisEstimatorOptions estimator;  //!< AdaptPar's settings (kThesis)
  //! The Ceres estimator's (kCeres); computes no covariance unless asked
  //! (ControllerCeresOptions): the controller uses only the fit's status and (Af, dGf).
  estimation::EstimatorOptions ceres = ControllerCeresOptions();
  estimation::BaseBalanceOptions base_balance;  //!< the controller's assumed V and bc
  estimation::SsinvDenominator ssinv_denominator = estimation::SsinvDenominator::kListing;
  double base_flow_max_lpm = 1.5;  //!< clip of BF_sp to [0, 1.5] [L/min]
  //! DEVIATION [SPEC 2.5], option only: the text's ratio action, BF_sp = ratio AF at every
  //! pass; the listing changes the set point only at control instants (the default).
  bool ratio_between_instants = false;
  estimation::FictitiousAcid initial_acid;  //!< afic = 5.55D-2, gfic = 4.75D3
  double initial_setpoint_lpm = 1.11;       //!< ebfsp = 1.11D0 [L/min]
  double initial_wastewater_flow_lpm =
      model::kBaseCaseFlowLpm;  //!< afc = 2.0D0, for ratio = bfsp/afc [L/min]
};

//! nullopt when valid, else what is wrong (names the setting, its unit, the allowed range).
std::optional<std::string> Validate(const SupervisorOptions& o);

class Supervisor final : public Controller {
 public:
  explicit Supervisor(const SupervisorOptions& options);

  //! One pass at the listing's `time` [s] (control only when time > ctltime) with CalBase's
  //! base estimates. Updates the set point, the split and the model.
  ControllerStep Step(double time_s,
                      const ControllerInputs& in,
                      const estimation::BaseEstimates& base) override;
  double split() const override { return split_; }  //!< the split in force [-]
  ControllerCounters counters() const override {
    return {.adaptpar_calls = adaptpar_calls_,
            .adaptpar_not_converged = adaptpar_not_converged_,
            .fits = fits_};
  }

  double setpoint_lpm() const { return ebfsp_; }  //!< ebfsp, the base flow set point [L/min]
  const estimation::FictitiousAcid& acid() const { return acid_; }
  const SteadyStateFilter& filter() const { return filter_; }
  double ph_ss_target() const { return phss_; }          //!< last GMC target [pH]
  double error_integral() const { return eint_; }        //!< [pH s]
  const FitCounts& fit_counts() const { return fits_; }  //!< either estimator

 private:
  //! The re-parameterization decision at a control instant (trigger 1 or 2, chapter 7).
  bool ShouldParameterize(const ControllerInputs& in, double setpoint_change_lpm);
  void Snapshot(ControllerStep& step) const;

  SupervisorOptions o_;
  double ctltime_ = 0.0;
  double eint_ = 0.0;
  double ratio_ = 0.0;
  double ebfsp_ = 1.11;
  double split_ = 0.6;
  double phss_ = 0.0;
  SteadyStateFilter filter_;
  estimation::FictitiousAcid acid_;
  bool in_steady_state_ = false;  //!< trigger 2: a steady state was identified and not lost
  double ph_at_ss_ = 0.0;         //!< xf when that steady state was identified [pH]
  bool outside_band_ = false;     //!< the filtered effluent was outside setpoint +- band
  int adaptpar_calls_ = 0;
  int adaptpar_not_converged_ = 0;
  FitCounts fits_;
};

}  // namespace pmbc::control
