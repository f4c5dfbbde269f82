// CalBase: the controller's own estimate of the base concentration at each point, from the
// filtered, noisy flow measurements and its assumed V and bc. [W89 5.1; PMBC.BAS CalBase]
#pragma once

#include <array>

#include "estimation/fictitious_acid.hpp"

namespace pmbc::estimation {

//! What the controller assumes about the mixers (may differ from the plant: section 6.5).
struct BaseBalanceOptions {
  double mixer_volume_l = 0.02;     //!< assumed V [L]
  double base_concentration = 0.1;  //!< assumed bc [mol/L]
  double dt_s = 0.2;                //!< pass period [s]
};

//! e_1, e_2, e_3 [mol/L]; PMBC.BAS starts them at 0, 0.02498124531132783,
//! 0.03569131832797428 (the 60/40 steady state of the first composition).
struct BaseEstimates {
  std::array<double, kNumPoints> e = {0.0, 0.02498124531132783, 0.03569131832797428};
};

//! One pass of CalBase (explicit Euler, e_3 from the updated e_2): [PMBC.BAS CalBase]
//!   e_2 += (bc BF1 - e_2 (AF + BF1)) dt / (60 V)
//!   e_3 += ((bc BF2 + e_2 (AF + BF1)) - e_3 (AF + BF)) dt / (60 V)
//! with BF1 = split BF, BF2 = (1 - split) BF from the filtered flows [L/min].
inline void UpdateBaseEstimates(BaseEstimates& b,
                                double base_flow_lpm,
                                double wastewater_flow_lpm,
                                double split,
                                const BaseBalanceOptions& o) {
  const double bc = o.base_concentration;
  const double ebfc1 = base_flow_lpm * split;
  const double ebfc2 = base_flow_lpm * (1.0 - split);
  b.e[0] = 0.0;
  b.e[1] = b.e[1] + (bc * ebfc1 - b.e[1] * (wastewater_flow_lpm + ebfc1)) * o.dt_s /
                        (60.0 * o.mixer_volume_l);
  const double ewf2 = wastewater_flow_lpm + ebfc1;
  b.e[2] = b.e[2] + ((bc * ebfc2 + b.e[1] * ewf2) - b.e[2] * (ewf2 + ebfc2)) * o.dt_s /
                        (60.0 * o.mixer_volume_l);
}

}  // namespace pmbc::estimation
