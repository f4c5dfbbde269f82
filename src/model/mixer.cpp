#include "model/mixer.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "model/units.hpp"

namespace pmbc::model {

PlantState ListingInitialState() {
  PlantState s;
  // wa2=0.03750937734433608D0 ... base3=0.03569131832797428D0  [PMBC.BAS main program]
  s.mixers[0].composition = {.weak_acid = 0.03750937734433608,
                             .strong_acid = 0.004126031507876969,
                             .salt = 0.0005626406601650413,
                             .base = 0.02498124531132783};
  s.mixers[1].composition = {.weak_acid = 0.03215434083601286,
                             .strong_acid = 0.003536977491961415,
                             .salt = 0.0004823151125401929,
                             .base = 0.03569131832797428};
  s.mixers[0].temperature_k = 298.0;  // t2c=298D0
  s.mixers[1].temperature_k = 298.0;  // toutc=298D0
  s.blender = InitialBlender(s);
  return s;
}

void ThesisEulerStep(PlantState& state, const MixerInputs& in, const PlantParams& p) {
  const double dt = p.dt_s;
  const double bc = p.base_concentration;
  const double tb = p.base_temperature_k;
  const double af = in.influent.flow_lpm;
  const double bfc1 = in.base_flow_1_lpm;
  const double bfc2 = in.base_flow_2_lpm;
  const Composition& c1 = in.influent.composition;
  const double tinc = in.influent.temperature_k;

  // ithpoint = 2 [PMBC.BAS DataGen]
  Composition& m1 = state.mixers[0].composition;
  double& t2c = state.mixers[0].temperature_k;
  {
    const double tau = kSecondsPerMinute * p.mixer_volume_l / (af + bfc1);
    m1.base = m1.base + (bc * bfc1 / (af + bfc1) - m1.base) * dt / tau;
    m1.weak_acid = m1.weak_acid + (af * c1.weak_acid / (af + bfc1) - m1.weak_acid) * dt / tau;
    m1.strong_acid =
        m1.strong_acid + (af * c1.strong_acid / (af + bfc1) - m1.strong_acid) * dt / tau;
    m1.salt = m1.salt + (af * c1.salt / (af + bfc1) - m1.salt) * dt / tau;
    t2c = t2c + ((bfc1 * tb + af * tinc) / (af + bfc1) - t2c) * dt / tau;
  }
  // ithpoint = 3
  Composition& m2 = state.mixers[1].composition;
  double& toutc = state.mixers[1].temperature_k;
  {
    const double wf2 = af + bfc1;
    const double tau = kSecondsPerMinute * p.mixer_volume_l / (wf2 + bfc2);
    m2.weak_acid = m2.weak_acid + (wf2 * m1.weak_acid / (wf2 + bfc2) - m2.weak_acid) * dt / tau;
    m2.strong_acid =
        m2.strong_acid + (wf2 * m1.strong_acid / (wf2 + bfc2) - m2.strong_acid) * dt / tau;
    m2.salt = m2.salt + (wf2 * m1.salt / (wf2 + bfc2) - m2.salt) * dt / tau;
    m2.base = m2.base + ((bc * bfc2 + m1.base * wf2) / (wf2 + bfc2) - m2.base) * dt / tau;
    toutc = toutc + ((wf2 * t2c + bfc2 * tb) / (wf2 + bfc2) - toutc) * dt / tau;
  }
  if (!p.blender) return;
  // The finishing blender (6.4): the same explicit Euler on mixer 2's outflow.
  Composition& b = state.blender.composition;
  double& tbl = state.blender.temperature_k;
  const double wf3 = af + bfc1 + bfc2;
  const double tau = kSecondsPerMinute * p.blender_volume_l / wf3;
  b.weak_acid = b.weak_acid + (m2.weak_acid - b.weak_acid) * dt / tau;
  b.strong_acid = b.strong_acid + (m2.strong_acid - b.strong_acid) * dt / tau;
  b.salt = b.salt + (m2.salt - b.salt) * dt / tau;
  b.base = b.base + (m2.base - b.base) * dt / tau;
  tbl = tbl + (toutc - tbl) * dt / tau;
}

void RequireFlows(const MixerInputs& in, const char* who) {
  const std::pair<double, const char*> flows[] = {{in.influent.flow_lpm, "wastewater flow AF"},
                                                  {in.base_flow_1_lpm, "base flow BF1"},
                                                  {in.base_flow_2_lpm, "base flow BF2"}};
  for (const auto& [flow_lpm, name] : flows) {
    if (!(flow_lpm >= 0.0) || !std::isfinite(flow_lpm)) {
      std::ostringstream os;
      os << who << ": " << name << " = " << flow_lpm
         << " L/min must be a finite, non-negative flow";
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace pmbc::model
