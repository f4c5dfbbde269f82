// The two in-line mixers: states, parameters and inputs shared by every engine.
// [W89 4.3, Eq. 4.3.4]
#pragma once

#include <array>

#include "model/composition.hpp"
#include "model/influent.hpp"

namespace pmbc::model {

//! The state of one ideal CSTR: its reaction invariants [mol/L] and temperature [K].
struct MixerState {
  Composition composition;
  double temperature_k = 298.0;
};

//! The plant's differential state: mixer 1 (the midpoint), mixer 2 (the effluent) and the
//! optional finishing blender after mixer 2 (section 6.4; unused without a blender).
struct PlantState {
  std::array<MixerState, 2> mixers{};
  MixerState blender;
};

//! The real plant's parameters (the controller has its own assumed ones).
struct PlantParams {
  double mixer_volume_l = 0.02;       //!< V of each mixer [L] (PMBC.BAS vol)
  double base_concentration = 0.1;    //!< titrant bc [mol/L]
  double base_temperature_k = 298.0;  //!< titrant tb [K]
  double dt_s = 0.2;                  //!< sample period [s]
  //! A finishing blender after mixer 2: a third CSTR of fixed volume, same energy balance,
  //! no base injected; the controller still measures mixer 2's effluent. [W89 6.4]
  bool blender = false;
  double blender_volume_l = 5.2;  //!< residence time 100 s at 3.11 L/min [L]
};

//! The inputs of the mixers over one sample, held constant. [SPEC 1.2]
struct MixerInputs {
  Influent influent;
  double base_flow_1_lpm = 0.0;  //!< BF1 = split BF into mixer 1 [L/min]
  double base_flow_2_lpm = 0.0;  //!< BF2 = (1 - split) BF into mixer 2 [L/min]
};

//! Throws std::invalid_argument, the message opened by `who`, when a flow of `in` (AF, BF1,
//! BF2 [L/min]) is negative or not finite.
void RequireFlows(const MixerInputs& in, const char* who);

//! The initial mixer states PMBC.BAS sets explicitly (wa2 ... base3), at 298 K. They are
//! the steady state of the first step composition (0.05, 0.0055, 0.005 mol/L) at
//! AF = 2 L/min, BF = 1.11 L/min and a 60/40 split (not the listing's initial 0.75).
PlantState ListingInitialState();

//! The blender's initial state: mixer 2's (the effluent's steady state).
inline MixerState InitialBlender(const PlantState& s) { return s.mixers[1]; }

//! The explicit Euler step of PMBC.BAS's DataGen over one sample dt [s], mixer 1 first,
//! mixer 2 from mixer 1's already updated values: [W89 Eq. 4.3.4; PMBC.BAS DataGen]
//!   c <- c + (c_in,mix - c) dt / tau,  tau = 60 V / F_out  [s]
//! With a blender, it follows mixer 2 in the same form (an extension: the listing has none).
void ThesisEulerStep(PlantState& state, const MixerInputs& in, const PlantParams& p);

}  // namespace pmbc::model
