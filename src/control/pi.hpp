// The conventional baseline: a PI loop on the effluent pH that sets the base flow, with the
// fixed split, tuned by the SIMC rule (Skogestad 2003) on a first-order-plus-dead-time
// model identified by an open-loop step at t = 0 on the regulatory scenario.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "control/controller.hpp"
#include "model/influent.hpp"
#include "model/instruments.hpp"
#include "model/mixer.hpp"
#include "model/valve.hpp"

namespace pmbc::control {

//! A first-order-plus-dead-time model y(s)/u(s) = K e^{-theta s} / (tau s + 1).
struct Fopdt {
  double gain = 0.0;     //!< K [pH per L/min]
  double tau_s = 0.0;    //!< time constant [s]
  double theta_s = 0.0;  //!< dead time [s]
};

//! How the step test is made.
struct StepTestOptions {
  double relative_step = 0.002;  //!< base flow step as a fraction of its initial value [-]
  double duration_s = 60.0;      //!< how long the response is recorded [s]
};

//! Identifies an FOPDT model of the measured (lagged, noise-free, drift-free) effluent pH
//! against the base flow set point, by an open-loop step from the listing's initial state on
//! the regulatory composition, with the plant, lags and valve of the run. Smith's two-point
//! method: tau = 1.5 (t63 - t28), theta = t63 - tau.
Fopdt IdentifyFopdt(const model::PlantParams& plant,
                    const model::InstrumentOptions& instruments,
                    const model::ValveOptions& valve,
                    double initial_base_flow_lpm,
                    double split,
                    const StepTestOptions& options = {});

//! PI settings. kc and ti NaN: tuned by SIMC from IdentifyFopdt at the start of the run.
struct PiOptions {
  double setpoint_ph = 7.0;                                  //!< [pH]
  double kc = std::numeric_limits<double>::quiet_NaN();      //!< [L/min per pH]
  double ti_s = std::numeric_limits<double>::quiet_NaN();    //!< integral time [s]
  double tauc_s = std::numeric_limits<double>::quiet_NaN();  //!< SIMC closed-loop time; NaN = theta
  double period_s = 1.0;               //!< control period, as the supervisor's [s]
  double split = 0.6;                  //!< fixed split [-]
  double base_flow_max_lpm = 1.5;      //!< output clamp [0, max] [L/min]
  double initial_setpoint_lpm = 1.11;  //!< [L/min]
};

std::optional<std::string> Validate(const PiOptions& o);

//! SIMC PI tuning for an FOPDT model sampled every period T: [Skogestad 2003]
//!   theta' = theta + T/2,  Kc = tau / (K (tauc + theta')),  Ti = min(tau, 4 (tauc + theta'))
//! with tauc = theta' unless given.
void TuneSimc(const Fopdt& model, PiOptions& o);

//! A PI controller in velocity form on the filtered effluent pH:
//!   u_k = u_{k-1} + Kc [(e_k - e_{k-1}) + (T / Ti) e_k],  e = setpoint - pH_out,filtered
//! clamped to [0, base_flow_max] (the velocity form cannot wind up).
class PiController final : public Controller {
 public:
  explicit PiController(const PiOptions& options);
  ControllerStep Step(double time_s,
                      const ControllerInputs& in,
                      const estimation::BaseEstimates& base) override;
  double split() const override { return o_.split; }
  ControllerCounters counters() const override { return {}; }
  const PiOptions& options() const { return o_; }

 private:
  PiOptions o_;
  double ctltime_ = 0.0;
  double u_ = 1.11;
  double e_prev_ = 0.0;
  bool first_ = true;
};

}  // namespace pmbc::control
