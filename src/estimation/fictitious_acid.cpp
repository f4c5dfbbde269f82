#include "estimation/fictitious_acid.hpp"

#include <cmath>

#include "model/equilibrium.hpp"
#include "model/units.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::estimation {

double FictitiousKa(double ph, double base, double af, double temperature_k) {
  const double h = std::pow(10.0, -ph);
  const double kw = model::WaterIonProduct(temperature_k);
  const double c = h - kw / h;
  // [W89 Eq. 3.4.11] Ka_f = h (C + e) / (Af - C - e)
  return h * (c + base) / (af - c - base);
}

double ModelPh(const FictitiousAcid& acid, double base, double temperature_k) {
  // Eq. 3.4.11 is the rigorous equilibrium of a single weak acid (no strong acid, no salt)
  // with strong base e: C + e = x = Ka Af / (Ka + h). Solve it with the robust solver.
  const model::Composition c{.weak_acid = acid.af, .strong_acid = 0.0, .salt = 0.0, .base = base};
  return model::SolveSpeciation(c, acid.dgf, temperature_k).ph;
}

double SteadyStateBaseFlow(double target_ph, const FictitiousAcid& acid, const SsinvInputs& in) {
  const double t = in.temperature_k;
  // kw3=10.0D0^(-c1-c2*etoutc-c3*etoutc^2); ka=EXP(-gfic/(r*etoutc))  [PMBC.BAS SSINV]
  const double kw3 = model::WaterIonProduct(t);
  const double ka = model::DissociationConstant(acid.dgf, t);
  const double kw = in.denominator == SsinvDenominator::kListing ? 0.0 : kw3;
  const double up = std::pow(10.0, target_ph);
  const double dn = std::pow(10.0, -target_ph);
  const double af = in.wastewater_flow_lpm;
  // [W89 5.2] BF = AF [Af Ka 10^p/(Ka 10^p + 1) + Kw 10^p - 10^-p] / (10^-p + bc - kw 10^p)
  return (ka * up * acid.af * af / (ka * up + 1.0) + kw3 * up * af - dn * af) /
         (-kw * up + dn + in.base_concentration);
}

double EffluentBase(double base_flow_lpm, const SsinvInputs& in) {
  return in.base_concentration * base_flow_lpm / (in.wastewater_flow_lpm + base_flow_lpm);
}

std::array<double, kNumPoints> DilutedAf(double af,
                                         double wastewater_flow_lpm,
                                         double base_flow_lpm,
                                         double split) {
  // AFICT(1)=afic; AFICT(2)=(afic*eafcf)/(eafcf+split*ebfcf); AFICT(3)=(afic*eafcf)/(eafcf+ebfcf)
  return {af,
          (af * wastewater_flow_lpm) / (wastewater_flow_lpm + split * base_flow_lpm),
          (af * wastewater_flow_lpm) / (wastewater_flow_lpm + base_flow_lpm)};
}

}  // namespace pmbc::estimation
