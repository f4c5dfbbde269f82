// The plant's cumulative balance of each conserved quantity, to check that an engine
// neither creates nor destroys matter: in - out - accumulation = 0. [W89 Eq. 4.3.4]
//   in           = sum over passes of dt/60 (AF c_in + BF c_b)
//   out          = sum over passes of (AF + BF)/60 * integral of the outlet's c over the pass
//   accumulation = V (c1_end - c1_0) + V (c2_end - c2_0) [+ Vb (c3_end - c3_0)]
// The outlet is mixer 2, or the blender when the plant has one. The integral of the outlet
// over a pass is the engine's business: exact for the exact engine (ExactIntervalIntegral),
// dt times the start-of-pass state for one explicit Euler step (what the step removes).
#pragma once

#include <array>
#include <cstddef>

#include "model/mixer.hpp"

namespace pmbc::model {

//! The conserved quantities, in the order of PlantBalance's arrays.
enum class Conserved : std::size_t { kWeakAcid, kStrongAcid, kSalt, kBase, kTemperature };
inline constexpr std::size_t kConservedCount = 5;

//! Cumulative amounts [mol] (temperature: [K L], enthalpy over rho cp, constant).
struct PlantBalance {
  std::array<double, kConservedCount> in{};
  std::array<double, kConservedCount> out{};
  std::array<double, kConservedCount> accumulation{};

  //! in - out - accumulation of quantity q [mol] ([K L]).
  double Residual(Conserved q) const;
  //! The largest of |in|, |out|, |accumulation| of q, the scale of its rounding [mol].
  double Scale(Conserved q) const;
};

//! Adds one pass of the plant `p` with inputs `in`, from `before` to `after`, the outlet's
//! state integrated over the pass being `outlet_integral` [mol s/L] ([K s]).
void AddPass(PlantBalance& balance,
             const MixerInputs& in,
             const PlantParams& p,
             const PlantState& before,
             const PlantState& after,
             const MixerState& outlet_integral);

}  // namespace pmbc::model
