#include "model/titration.hpp"

#include <cmath>
#include <stdexcept>

#include "model/equilibrium.hpp"
#include "model/units.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {

std::vector<TitrationPoint> TitrationCurve(const Composition& acid,
                                           double dg_cal_per_mol,
                                           double temperature_k,
                                           const TitrationOptions& options) {
  if (options.points < 2) {
    throw std::invalid_argument("TitrationCurve: points must be at least 2");
  }
  if (!(options.base_min >= 0.0) || !(options.base_max > options.base_min) ||
      !std::isfinite(options.base_max)) {
    throw std::invalid_argument(
        "TitrationCurve: need 0 <= base_min < base_max [mol/L], both finite");
  }
  // As SolveSpeciation checks them: without this a temperature of 0 K or below gave Ka and
  // Kw that pass SolveSpeciationK's checks (Ka = 0 or > 1, Kw ~ 1e-92) and a silent curve.
  if (!std::isfinite(dg_cal_per_mol)) {
    throw std::invalid_argument("TitrationCurve: dG [cal/mol] must be finite");
  }
  if (!(temperature_k > 0.0) || !std::isfinite(temperature_k)) {
    throw std::invalid_argument("TitrationCurve: temperature [K] must be finite and positive");
  }
  const double ka = DissociationConstant(dg_cal_per_mol, temperature_k);
  const double kw = WaterIonProduct(temperature_k);
  std::vector<TitrationPoint> curve;
  curve.reserve(static_cast<std::size_t>(options.points));
  SpeciationOptions so;
  for (int i = 0; i < options.points; ++i) {
    Composition c = acid;
    c.base = options.base_min + (options.base_max - options.base_min) * static_cast<double>(i) /
                                    static_cast<double>(options.points - 1);
    const SpeciationResult s = SolveSpeciationK(c, ka, kw, so);
    so.ph_guess = s.ph;
    const double h = s.hydrogen;
    const double dfdh = ChargeBalanceSlope(c, ka, kw, h);
    curve.push_back({.base = c.base, .ph = s.ph, .gain = 1.0 / (kLn10 * h * dfdh)});
  }
  return curve;
}

}  // namespace pmbc::model
