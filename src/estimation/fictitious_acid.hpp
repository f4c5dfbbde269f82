// The controller's model: one fictitious weak acid (Af, dGf) standing for the wastewater.
// [W89 Fig. 3.2, Eq. 3.4.11, section 5.1; PMBC.BAS SSINV]
#pragma once

#include <array>

#include "common/name_table.hpp"

namespace pmbc::estimation {

//! The three measurement points: influent (before mixer 1), midpoint, effluent.
enum class Point { kInfluent = 0, kMidpoint = 1, kEffluent = 2 };
inline constexpr int kNumPoints = 3;

//! The fictitious acid's parameters.
struct FictitiousAcid {
  double af = 5.55e-2;  //!< concentration Af in the wastewater [mol/L] (PMBC.BAS afic)
  double dgf = 4.75e3;  //!< Gibbs energy of dissociation dGf [cal/mol] (PMBC.BAS gfic)
};

//! The controller's model at t = 0: the defaults above. [PMBC.BAS: afic=5.55D-2, gfic=4.75D3]
inline constexpr FictitiousAcid kInitialAcid{};

//! Ka_f [mol/L] that makes the fictitious acid Af [mol/L] reach pH `ph` with base e
//! [mol/L] at T [K]. With h = 10^-pH, C = h - Kw/h: [W89 Eq. 3.4.11]
//!   Ka_f = h (C + e) / (Af - C - e)
double FictitiousKa(double ph, double base, double af, double temperature_k);

//! pH [-] the model predicts for acid `acid` at base e [mol/L], T [K]: the root in h of
//! Ka_f (Af - C - e) = h (C + e), solved robustly in pH. [W89 Eq. 3.4.11]
double ModelPh(const FictitiousAcid& acid, double base, double temperature_k);

//! Which denominator SteadyStateBaseFlow uses.
enum class SsinvDenominator {
  //! PMBC.BAS: `-kw*(10^phss)` with `kw` never set inside SSINV, i.e. 0. [PMBC.BAS SSINV]
  kListing,
  //! DEVIATION [SPEC 2.1], option only: the correct -Kw(T) 10^p.
  kCorrect,
};
//! The names of the scenario key controller.ssinv_denominator and of --ssinv-denominator.
inline constexpr NameTable<SsinvDenominator> kSsinvDenominatorNames{
    {{SsinvDenominator::kListing, "listing"}, {SsinvDenominator::kCorrect, "correct"}}};

//! Inputs of SteadyStateBaseFlow besides the target pH.
struct SsinvInputs {
  double wastewater_flow_lpm = 2.0;  //!< AF [L/min] (filtered measurement)
  double temperature_k = 298.0;      //!< effluent temperature [K]
  double base_concentration = 0.1;   //!< bc, the titrant [mol/L]
  SsinvDenominator denominator = SsinvDenominator::kListing;
};

//! SSINV: base flow BF [L/min] that brings the effluent to pH p, unclipped. [W89 5.2;
//! PMBC.BAS SSINV]
//!   BF = AF [Af Ka 10^p / (Ka 10^p + 1) + Kw 10^p - 10^-p] / (10^-p + bc - kw 10^p)
//! with kw = 0 (kListing) or Kw(T) (kCorrect). The caller clips to [0, 1.5].
double SteadyStateBaseFlow(double target_ph, const FictitiousAcid& acid, const SsinvInputs& in);

//! Base concentration e [mol/L] in the effluent at base flow BF [L/min]: bc BF / (AF + BF).
double EffluentBase(double base_flow_lpm, const SsinvInputs& in);

//! The fictitious acid diluted at each point [mol/L]: [W89 5.1; PMBC.BAS AdaptPar AFICT]
//!   Af_1 = Af,  Af_2 = Af AF / (AF + split BF),  Af_3 = Af AF / (AF + BF)
std::array<double, kNumPoints> DilutedAf(double af,
                                         double wastewater_flow_lpm,
                                         double base_flow_lpm,
                                         double split);

}  // namespace pmbc::estimation
