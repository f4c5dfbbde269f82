// The base valve. [W89 4.5; PMBC.BAS pictl]
#pragma once

namespace pmbc::model {

//! Valve settings [PMBC.BAS pictl]: a first-order approach to the set point, tau about
//! 0.64 s (the text speaks of 2.5 s and a PI loop at 5 Hz).
struct ValveOptions {
  double kc = 20.0;     //!< [-]
  double cv = 0.7;      //!< [-]
  double taui_s = 0.4;  //!< [s]
  double dt_s = 0.2;    //!< [s]
};

//! One valve step: BF += dt kc cv / (taui (12 + kc cv)) (BFsp - BF)  [L/min]
inline double ValveStep(double base_flow_lpm, double setpoint_lpm, const ValveOptions& o) {
  return base_flow_lpm +
         o.dt_s * o.kc * o.cv / (o.taui_s * (12.0 + o.kc * o.cv)) * (setpoint_lpm - base_flow_lpm);
}

}  // namespace pmbc::model
