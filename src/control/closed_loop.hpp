// The closed loop: PMBC.BAS's main program, one pass per 0.2 s, in the listing's order:
// split the base flow -> six drifts -> influent at the pass's time (clipped at zero) ->
// the engine (influent, mixer 1, mixer 2) -> lags -> noise -> 0.6/0.4 filters -> CalBase
// -> Sprvsr -> set point -> valve.  [W89 ch. 4-5; SPEC 1.7]
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <utility>

#include "control/controller.hpp"
#include "control/pi.hpp"
#include "control/supervisor.hpp"
#include "estimation/base_balance.hpp"
#include "model/disturbances.hpp"
#include "model/influent.hpp"
#include "model/instruments.hpp"
#include "model/mixer.hpp"
#include "model/plant_engine.hpp"
#include "model/random.hpp"
#include "model/valve.hpp"

namespace pmbc::control {

//! Everything a closed-loop run needs besides its random stream.
struct ClosedLoopOptions {
  model::InfluentSchedule influent = model::StepSchedule();
  model::EngineKind engine = model::EngineKind::kThesis;
  model::EngineOptions engine_options;  //!< the engine's own settings (e.g. IDA's tolerances)
  model::PlantParams plant;
  model::DisturbanceOptions disturbances;
  model::InstrumentOptions instruments;
  model::ValveOptions valve;
  ControllerKind controller_kind = ControllerKind::kPmbc;
  SupervisorOptions controller;         //!< the PMBC supervisor's settings
  PiOptions pi;                         //!< the PI baseline's (kc, ti NaN: SIMC at the start)
  double duration_s = 1800.0;           //!< round(D / dt) - 1 passes (8999 for 1800 s) [s]
  double initial_base_flow_lpm = 1.11;  //!< bfc = bfsp = 1.11D0 [L/min]
  double iae_start_s = 200.0;           //!< IAE counts control instants with time > this [s]
  double iae_alt_end_s = 1700.0;        //!< iae_0_1700 counts those with time <= this [s]
  //! Time the engine's Step into the summary's plant_time_s: two clock reads a pass, about
  //! 10 % of a thesis-engine run on a VM's clock; off leaves plant_time_s 0 (the batch runner,
  //! which never reads it). Nothing else depends on it.
  bool time_plant = true;
};

//! nullopt when valid, else what is wrong.
std::optional<std::string> Validate(const ClosedLoopOptions& o);

//! Number of passes of a run: round(duration / dt) - 1.
int PassCount(const ClosedLoopOptions& o);

//! The values after one pass (row k of the run CSV is pass k + 1).
struct PassRecord {
  double time_s = 0.0;                      //!< the listing's `time` during the pass [s]
  double setpoint_ph = 0.0;                 //!< the effluent pH set point in force [pH]
  std::array<double, 3> ph{};               //!< true pH at influent, midpoint, effluent [-]
  std::array<double, 3> ph_measured{};      //!< lagged + noise [-]
  std::array<double, 3> ph_filtered{};      //!< 0.6/0.4 filtered [-]
  double base_flow_sp_lpm = 0.0;            //!< set point after the pass [L/min]
  double base_flow_lpm = 0.0;               //!< valve output, as the next pass uses it [L/min]
  double split = 0.0;                       //!< as the next pass uses it [-]
  double af_fict = 0.0;                     //!< fictitious acid Af [mol/L]
  double dg_fict = 0.0;                     //!< fictitious acid dGf [cal/mol]
  double iae = 0.0;                         //!< running IAE [pH s]
  model::Influent influent;                 //!< true influent of the pass
  double base_flow_1_lpm = 0.0;             //!< BF1 into mixer 1 during the pass [L/min]
  double base_flow_2_lpm = 0.0;             //!< BF2 into mixer 2 during the pass [L/min]
  double t_mid_k = 0.0, t_out_k = 0.0;      //!< mixer temperatures [K]
  double ph_blend = 0.0;                    //!< true pH leaving the blender (NaN without one) [-]
  double e_mid_est = 0.0, e_out_est = 0.0;  //!< CalBase's base estimates [mol/L]
  double wastewater_flow_filt_lpm = 0.0;    //!< eafcf [L/min]
  double base_flow_filt_lpm = 0.0;          //!< ebfcf [L/min]
  double sv = 0.0;                          //!< filtered sd of effluent pH [pH]
  double ph_ss_target = 0.0;                //!< last GMC target [pH]
  bool control_instant = false;
  bool adapted = false;  //!< the estimator ran in this pass
};

//! The mixers' inputs during the pass `r`: what an open-loop replay of the run steps with.
inline model::MixerInputs MixerInputsOf(const PassRecord& r) {
  model::MixerInputs in;
  in.influent = r.influent;
  in.base_flow_1_lpm = r.base_flow_1_lpm;
  in.base_flow_2_lpm = r.base_flow_2_lpm;
  return in;
}

//! Measures of a whole run.
struct ClosedLoopSummary {
  int passes = 0;
  double iae = 0.0;         //!< sum |setpoint - pH_out,meas| 1 s, control instants after 200 s
  double iae_0_1700 = 0.0;  //!< the same over control instants with time <= 1700 s (6.5)
  double iae_true = 0.0;    //!< as iae with the true effluent pH
  int control_instants = 0;
  int adaptpar_calls = 0;  //!< AdaptPar calls (thesis estimator only)
  int adaptpar_not_converged = 0;
  FitCounts fits;                     //!< parameterizations by outcome, either estimator
  int parameterization_episodes = 0;  //!< runs of consecutive control instants with a fit
  double base_used_l = 0.0;           //!< titrant through the valve [L]
  double base_used_mol = 0.0;         //!< [mol]
  double time_outside_half_s = 0.0;   //!< true effluent outside setpoint +- 0.5 [s]
  double time_outside_one_s = 0.0;    //!< true effluent outside setpoint +- 1 [s]
  //! With a blender: the same three measures of the true pH leaving it.
  double blend_iae_true = 0.0;
  double blend_time_outside_half_s = 0.0;
  double blend_time_outside_one_s = 0.0;
  //! Extremes of the true pH over every pass: the effluent's, and the blender's (NaN
  //! without one); the excursions of W89 6.2 and 6.4 [-].
  double ph_out_max = std::numeric_limits<double>::quiet_NaN();
  double ph_out_min = std::numeric_limits<double>::quiet_NaN();
  double blend_ph_max = std::numeric_limits<double>::quiet_NaN();
  double blend_ph_min = std::numeric_limits<double>::quiet_NaN();
  //! Lowest fictitious-acid Af the model held over the run (NaN for the PI baseline): below
  //! zero when an estimator returned a negative acid [mol/L].
  double af_fict_min = std::numeric_limits<double>::quiet_NaN();
  //! Time with the base flow set point at 0 L/min after a pass (SSINV's result clipped) [s].
  double time_setpoint_zero_s = 0.0;
  int samples_temperature_outside_fit = 0;  //!< passes with any T outside 273-333 K
  int influent_clips = 0;                   //!< concentrations clipped at zero (count)
  int influent_flow_clips = 0;              //!< passes whose wastewater flow was clipped at zero
  //! Passes whose BF_sp was clipped to 0 or max: control instants, and with the ratio action
  //! between instants (ratio_between_instants) the passes between them too.
  int setpoint_clips = 0;
  int target_clips = 0;              //!< control instants whose GMC pH_ss was clipped to 0-14
  int readings_ph_outside_0_14 = 0;  //!< passes with a pH reading outside 0-14 (e.g. a bias)
  //! Passes with the filtered wastewater flow reading <= 0 L/min (e.g. a flow-meter bias): the
  //! control law divides by it (ratio = BF_sp / AF) as the listing does.
  int wastewater_flow_readings_nonpositive = 0;
  //! Passes with a CalBase base estimate e_2 or e_3 below 0 mol/L (e.g. a base flow-meter
  //! bias reading a negative flow); the listing does not clip them.
  int base_estimates_negative = 0;
  model::EngineStats engine;
  //! Wall-clock time spent in the plant engine's Step, all passes [s] (not reproducible).
  double plant_time_s = 0.0;
  //! The PI baseline's identified model and tuning (controller_kind = kPi only).
  std::optional<Fopdt> pi_model;
  std::optional<PiOptions> pi_tuning;
};

//! Called after every pass with its record.
using PassObserver = std::function<void(const PassRecord&)>;

//! The run failed numerically: the plant engine failed (EngineFailure), or the controller
//! returned a set point or split that is not finite (kFailNonFiniteSetpoint). Holds the
//! summary of the passes before the failing one (summary().passes of them; the observer has
//! seen each), and why.
class ClosedLoopFailure : public model::EngineFailure {
 public:
  ClosedLoopFailure(const model::EngineFailure& failure, ClosedLoopSummary partial)
      : model::EngineFailure(failure.info()), summary_(std::move(partial)) {}
  const ClosedLoopSummary& summary() const { return summary_; }

 private:
  ClosedLoopSummary summary_;
};

//! Runs the closed loop with the options' engine, drawing from `rng` (11 draws per pass).
//! Throws std::invalid_argument when the options are invalid, ClosedLoopFailure when the
//! run fails numerically (the plant engine, or a set point that is not finite).
ClosedLoopSummary RunClosedLoop(const ClosedLoopOptions& options,
                                model::RandomStream& rng,
                                const PassObserver& observer = {});

}  // namespace pmbc::control
