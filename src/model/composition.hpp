// Analytical composition of a stream: the reaction invariants of the thesis's chemistry.
#pragma once

namespace pmbc::model {

//! Analytical (initial) concentrations of a stream [mol/L]. [W89 Fig. 3.1]
//! Thesis symbols: beta = weak_acid (HW), alpha = strong_acid (HS, fully dissociated),
//! gamma = salt (MW, common-ion salt, fully dissociated), eps = base (BOH, strong base).
struct Composition {
  double weak_acid = 0.0;    //!< beta  [mol/L]
  double strong_acid = 0.0;  //!< alpha [mol/L]
  double salt = 0.0;         //!< gamma [mol/L]
  double base = 0.0;         //!< eps   [mol/L]
};

}  // namespace pmbc::model
