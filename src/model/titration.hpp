// Titration curve of a wastewater with strong base, and the process gain along it.
#pragma once

#include <vector>

#include "model/composition.hpp"

namespace pmbc::model {

//! One point of a titration curve.
struct TitrationPoint {
  double base = 0.0;  //!< strong base in the mixture, eps [mol/L]
  double ph = 0.0;    //!< equilibrium pH [-]
  //! Process gain dpH/d(eps) [pH units per mol/L]: from F(h; eps) = 0,
  //!   dpH/deps = 1 / (ln(10) h dF/dh).  [W89 Fig. 2.3]
  double gain = 0.0;
};

//! Options of TitrationCurve: base from base_min to base_max [mol/L] in `points` steps.
struct TitrationOptions {
  double base_min = 0.0;  //!< [mol/L]
  double base_max = 0.1;  //!< [mol/L]
  int points = 201;       //!< number of points, >= 2 [-]
};

//! Titrates `acid` (its `base` field is ignored) with strong base at dG [cal/mol] and
//! T [K], without dilution: eps is the base concentration in the mixture.
//! Throws std::invalid_argument on a bad range or point count, a non-finite dG, a
//! non-positive or non-finite T, or a negative or non-finite concentration.
[[nodiscard]] std::vector<TitrationPoint> TitrationCurve(const Composition& acid,
                                                         double dg_cal_per_mol,
                                                         double temperature_k,
                                                         const TitrationOptions& options = {});

}  // namespace pmbc::model
