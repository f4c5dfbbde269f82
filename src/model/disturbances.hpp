// Autoregressive drifts of the influent. [W89 4.6, App. D; PMBC.BAS DFT]
#pragma once

#include "model/random.hpp"

namespace pmbc::model {

//! One second-order autoregressive drift (an integrated AR(1)), updated every pass.
//!   drift = b3 drift + (1 - b3)(0.5 - u);  dist = dist + b2 drift   [W89 App. D]
struct ArDrift {
  double drift = 0.0;  //!< the AR(1) part [-]
  double dist = 0.0;   //!< the disturbance added to the variable [its unit]
  void Update(double u, double b3, double b2) {
    drift = b3 * drift + (1 - b3) * (0.5 - u);
    dist = dist + b2 * drift;
  }
};

//! Coefficients of the six drifts. [W89 App. D; PMBC.BAS main program]
struct DisturbanceOptions {
  double b3 = 0.997;                 //!< AR coefficient [-]
  double b2_weak_acid = 0.00004;     //!< [mol/L]
  double b2_strong_acid = 0.000009;  //!< [mol/L]
  double b2_salt = 0.00002;          //!< [mol/L]
  double b2_dg = 10.0;               //!< [cal/mol]
  double b2_flow = 0.00025;          //!< [L/min]
  double b2_temperature = 0.5;       //!< [K]
};

//! The six drifts in the listing's order of draws: weak acid, strong acid, salt, dG,
//! wastewater flow, influent temperature (6 uniforms per pass). [SPEC 1.6]
struct InfluentDrifts {
  ArDrift weak_acid, strong_acid, salt, dg, flow, temperature;
  void Update(RandomStream& rng, const DisturbanceOptions& o) {
    weak_acid.Update(rng.Uniform(), o.b3, o.b2_weak_acid);
    strong_acid.Update(rng.Uniform(), o.b3, o.b2_strong_acid);
    salt.Update(rng.Uniform(), o.b3, o.b2_salt);
    dg.Update(rng.Uniform(), o.b3, o.b2_dg);
    flow.Update(rng.Uniform(), o.b3, o.b2_flow);
    temperature.Update(rng.Uniform(), o.b3, o.b2_temperature);
  }
};

}  // namespace pmbc::model
