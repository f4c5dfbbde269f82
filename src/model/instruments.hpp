// Instruments: first-order lags and noise on pH and flow readings. [W89 4.4-4.5;
// PMBC.BAS PrcsLag, Noise]
#pragma once

#include <array>

#include "common/name_table.hpp"
#include "model/random.hpp"

namespace pmbc::model {

//! Discrete first-order lag per sample: y = a u + (1 - a) y. [PMBC.BAS PrcsLag]
inline double Lag(double u, double y, double a) { return u * a + y * (1.0 - a); }

//! Which readings a pH calibration error reaches. The thesis says only that the effluent
//! reading "had a continuous bias of 0.67 pH units added" (W89 6.5); the listing has no bias.
enum class PhBiasScope {
  kReadings,    //!< the probe's reading: the GMC law, the trigger, the IAE and (filtered) AdaptPar
  kControlLaw,  //!< only the unfiltered reading of the GMC law, the trigger and the IAE; the
                //!< 0.6/0.4-filtered readings that AdaptPar fits stay unbiased (a reading of 6.5)
};
inline constexpr NameTable<PhBiasScope> kPhBiasScopeNames{
    {{PhBiasScope::kReadings, "readings"}, {PhBiasScope::kControlLaw, "control-law"}}};

//! The pH meters' noise sd [pH]. [SPEC 1.3; PMBC.BAS: sd=0.12D0]
inline constexpr double kPhMeterSd = 0.12;

//! Instrument settings. The code's lags are the default: a = 0.08 for pH (tau 2.5 s) and
//! 0.0285 for flows (tau 7 s); the text says the opposite. [SPEC 1.3]
struct InstrumentOptions {
  double ph_lag = 0.08;             //!< lag coefficient of the pH probes per 0.2 s [-]
  double flow_lag = 0.0285;         //!< lag coefficient of the flow meters per 0.2 s [-]
  double ph_noise_sd = kPhMeterSd;  //!< [pH units]
  double af_noise_sd = 0.0005;      //!< wastewater flow meter [L/min]
  double bf_noise_sd = 0.00025;     //!< base flow meter [L/min]
  //! Calibration errors, added to the readings after the noise (section 6.5, Table 6.4).
  std::array<double, 3> ph_bias = {0.0, 0.0, 0.0};     //!< influent, midpoint, effluent [pH]
  double af_bias_lpm = 0.0;                            //!< wastewater flow meter [L/min]
  double bf_bias_lpm = 0.0;                            //!< base flow meter [L/min]
  PhBiasScope ph_bias_scope = PhBiasScope::kReadings;  //!< where ph_bias reaches
};

//! Lagged instrument states, initialised as PMBC.BAS sets them.
struct InstrumentState {
  double wastewater_flow_lpm = 2.0;            //!< afl [L/min]
  double base_flow_lpm = 1.11;                 //!< bfl [L/min]
  std::array<double, 3> ph = {2.0, 3.5, 7.0};  //!< phinl, ph2l, phoutl [-]
};

//! One pass of measured values (lagged, plus noise).
struct Readings {
  double wastewater_flow_lpm = 0.0;  //!< eafc [L/min]
  double base_flow_lpm = 0.0;        //!< ebfc [L/min]
  std::array<double, 3> ph{};        //!< ephinc, eph2c, ephoutc [-]
};

//! PrcsLag then Noise: lag the true values, then add noise in the listing's order of
//! draws (base flow, wastewater flow, effluent pH, midpoint pH, influent pH).
inline Readings Measure(double wastewater_flow_lpm,
                        double base_flow_lpm,
                        const std::array<double, 3>& ph,
                        InstrumentState& s,
                        RandomStream& rng,
                        const InstrumentOptions& o) {
  s.wastewater_flow_lpm = Lag(wastewater_flow_lpm, s.wastewater_flow_lpm, o.flow_lag);
  s.base_flow_lpm = Lag(base_flow_lpm, s.base_flow_lpm, o.flow_lag);
  for (int i = 0; i < 3; ++i) s.ph[i] = Lag(ph[i], s.ph[i], o.ph_lag);
  Readings r;
  r.base_flow_lpm = s.base_flow_lpm + RhinehartGaussian(rng.Uniform(), o.bf_noise_sd);
  r.wastewater_flow_lpm = s.wastewater_flow_lpm + RhinehartGaussian(rng.Uniform(), o.af_noise_sd);
  r.ph[2] = s.ph[2] + RhinehartGaussian(rng.Uniform(), o.ph_noise_sd);
  r.ph[1] = s.ph[1] + RhinehartGaussian(rng.Uniform(), o.ph_noise_sd);
  r.ph[0] = s.ph[0] + RhinehartGaussian(rng.Uniform(), o.ph_noise_sd);
  // A bias of 0 leaves the reading's bits unchanged (x + 0.0 == x for every finite x).
  r.base_flow_lpm += o.bf_bias_lpm;
  r.wastewater_flow_lpm += o.af_bias_lpm;
  for (int i = 0; i < 3; ++i) r.ph[i] += o.ph_bias[i];
  return r;
}

}  // namespace pmbc::model
