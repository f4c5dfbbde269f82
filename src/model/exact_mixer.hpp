// The exact solution of the mixer balances over one sample, when every input is constant
// between two sample instants (SPEC 1.2): the accuracy reference of the other engines.
//
// Each reaction invariant and the temperature obey, per vessel, [W89 Eq. 4.3.4]
//   V dc/dt = F_in,1 c_in,1 + F_in,2 c_in,2 - F_out c        (flows per minute: / 60 for s)
// Mixer 1 (volume V) is fed by the wastewater AF and the base BF1; mixer 2 (volume V) by
// mixer 1's outflow AF + BF1 and the base BF2; the optional blender (volume Vb) by mixer 2's
// outflow AF + BF. With rates [1/s] and sources [mol/(L s)] (or [K/s]) held constant,
//   k1 = (AF + BF1) / (60 V),   k2 = (AF + BF) / (60 V),   k3 = (AF + BF) / (60 Vb),
//   q12 = (AF + BF1) / (60 V)   (mixer 1 -> mixer 2; equals k1),  q23 = k3,
//   a1 = (AF c_in + BF1 c_b) / (60 V),   a2 = BF2 c_b / (60 V),
// the three vessels form a lower-triangular linear system                         [EX Eq. 1]
//   c1' = a1 - k1 c1
//   c2' = a2 + q12 c1 - k2 c2
//   c3' =      q23 c2 - k3 c3
// (c_b = bc for the base, 0 for the acids and the salt, Tb for the temperature; the
// influent carries no base). Its solution after a time t is, with E the convolution of
// decaying exponentials (ExponentialConvolution),                                 [EX Eq. 2]
//   c1(t) = E(k1) c1(0) + E(0,k1) a1
//   c2(t) = E(k2) c2(0) + q12 E(k1,k2) c1(0) + E(0,k2) a2 + q12 E(0,k1,k2) a1
//   c3(t) = E(k3) c3(0) + q23 E(k2,k3) c2(0) + q12 q23 E(k1,k2,k3) c1(0)
//           + q23 E(0,k2,k3) a2 + q12 q23 E(0,k1,k2,k3) a1
// Every coefficient is positive, so no digits cancel between the terms. The time
// integral of each state over [0, t] is the same formula with one more rate 0 in each E
// (one more convolution with the unit step).                                      [EX Eq. 3]
// Equal rates (k1 = k2 when BF2 = 0, e.g. zero base flow or split 1) are no special case
// for E: E(k, k) = t e^{-k t} is its limit and is computed without cancellation.
// docs/engines.md derives these and lists the checks.
#pragma once

#include <cstddef>
#include <span>

#include "model/mixer.hpp"

namespace pmbc::model {

//! Most rates ExponentialConvolution takes [-].
inline constexpr std::size_t kMaxConvolutionRates = 8;

//! Convolution of decaying exponentials e^{-r_1 t} * e^{-r_2 t} * ... * e^{-r_n t} at
//! time t [s^(n-1)], for rates r_i >= 0 [1/s] and t >= 0 [s]; n = 1..kMaxConvolutionRates.
//! It is (-1)^(n-1) times the divided difference of f(r) = e^{-r t} over r_1..r_n:
//!   n = 1: e^{-a t}
//!   n = 2: (e^{-a t} - e^{-b t}) / (b - a),  t e^{-a t} when a = b
//!   n rates all equal to a: t^(n-1) e^{-a t} / (n-1)!
//! Computed without cancellation for equal and near-equal rates: n = 2 with expm1; n >= 3
//! by the Taylor series of the divided difference when the scaled spread
//! (max r - min r) t < 1, else by the divided-difference recursion (which then loses at
//! most a few bits). Throws std::invalid_argument on a bad rate, time or count.
double ExponentialConvolution(std::span<const double> rates_per_s, double t_s);

//! The coefficients of [EX Eq. 2] (or, for the time integral, [EX Eq. 3]) of one sample's
//! constant flows. Names: m_ij multiplies vessel j's initial state in vessel i's result,
//! s_ij multiplies the source a_j. Vessel 3 is the blender (zero without one).
struct ExactCoefficients {
  double m11 = 0.0, m21 = 0.0, m22 = 0.0;  //!< [-] ([s] for the integral)
  double m31 = 0.0, m32 = 0.0, m33 = 0.0;  //!< [-] ([s] for the integral)
  double s11 = 0.0, s21 = 0.0, s22 = 0.0;  //!< [s] ([s^2] for the integral)
  double s31 = 0.0, s32 = 0.0;             //!< [s] ([s^2] for the integral)
};

//! What ExactCoefficients describe: the state at the end of the interval, or the time
//! integral of the state over the interval.
enum class ExactQuantity {
  kState,     //!< c(t)  [EX Eq. 2]
  kIntegral,  //!< the integral of c over [0, t]  [EX Eq. 3]
};

//! The coefficients for the flows of `in` over a time t [s] in the plant `p`.
//! Throws std::invalid_argument on a negative or non-finite flow or a bad volume.
ExactCoefficients MakeExactCoefficients(const MixerInputs& in,
                                        const PlantParams& p,
                                        double t_s,
                                        ExactQuantity quantity = ExactQuantity::kState);

//! Advances `state` exactly over one sample p.dt_s with the inputs `in` held constant
//! [EX Eq. 2]; the blender only when p.blender.
void ExactMixerStep(PlantState& state, const MixerInputs& in, const PlantParams& p);

//! The time integral over one sample p.dt_s of each vessel's state, from `start` with the
//! inputs `in` held constant [EX Eq. 3]: concentrations in [mol s/L], temperatures in
//! [K s]. The blender's is zero without one.
PlantState ExactIntervalIntegral(const PlantState& start,
                                 const MixerInputs& in,
                                 const PlantParams& p);

//! The steady state of constant inputs `in` (what the mass balance predicts): [EX Eq. 4]
//!   c1 = (AF c_in + BF1 c_b) / (AF + BF1),  c2 = c3 = (AF c_in + BF c_b) / (AF + BF)
//! Throws std::invalid_argument when AF + BF1 = 0 (no steady state is defined).
PlantState SteadyState(const MixerInputs& in, const PlantParams& p);

}  // namespace pmbc::model
