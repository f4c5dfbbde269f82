// AdaptPar: the thesis's parameter identification of the fictitious acid. [W89 5.1, App. F;
// PMBC.BAS AdaptPar]
#pragma once

#include <array>
#include <string_view>

#include "estimation/fictitious_acid.hpp"

namespace pmbc::estimation {

//! The thesis estimator's name wherever an estimator is chosen: `pmbc run` and `pmbc estimate`
//! --estimator (control::kEstimatorNames) and the estimator study's forms (kStudyFormNames).
inline constexpr std::string_view kThesisEstimatorName = "thesis";

//! The three data points and the flows AdaptPar reads (all filtered measurements).
struct ThesisEstimatorData {
  std::array<double, kNumPoints> ph{};    //!< ephincf, eph2cf, ephoutcf [-]
  std::array<double, kNumPoints> base{};  //!< e_1 = 0, e_2, e_3 from CalBase [mol/L]
  double influent_temperature_k = 298.0;  //!< etinc [K]
  double effluent_temperature_k = 298.0;  //!< etoutc [K]
  double wastewater_flow_lpm = 2.0;       //!< eafcf [L/min]
  double base_flow_lpm = 1.11;            //!< ebfcf [L/min]
  double split = 0.6;                     //!< the split in force [-]
};

//! Settings of AdaptPar. [PMBC.BAS AdaptPar]
struct ThesisEstimatorOptions {
  //! wf(1..3) = 0.333333D0 in the listing; 0.25/0.25/0.5 and 0.1/0.4/0.5 studied (6.8).
  std::array<double, kNumPoints> weights = {0.333333, 0.333333, 0.333333};
  int max_iterations = 75;   //!< FOR i = 1 TO 75 [-]
  double tolerance = 1e-12;  //!< IF (ABS(dafic) < 1D-12) [mol/L]
};

//! What AdaptPar returned.
struct ThesisEstimatorResult {
  FictitiousAcid acid;         //!< the new (Af, dGf)
  int iterations = 0;          //!< Newton iterations on Af [-]
  bool converged = false;      //!< |dAf| < tolerance within max_iterations
  bool exgrt_clamped = false;  //!< exp(dGf/RT) < 1 was raised to 1 (dGf = 0)
};

//! AdaptPar as the listing does it: one temperature T = (T_in + T_out)/2; with
//! h_j = 10^-pH_j, C_j = h_j - Kw/h_j, A_j = Af_j - C_j - e_j, D_j = 1/(h_j (C_j + e_j)):
//!   exgrt = sum_j A_j D_j^2 / sum_j D_j          (unweighted, as printed)
//!   F = sum_j w_j (exgrt^2 - exgrt A_j D_j),  DF = -sum_j w_j exgrt D_j
//!   Af <- Af + F / DF                            (the printed sign)
//! at most 75 times until |dAf| < 1e-12; then exgrt >= 1 and dGf = R T ln(exgrt).
//! exgrt comes from the Af before the last update; the weights enter F only.
[[nodiscard]] ThesisEstimatorResult AdaptPar(const FictitiousAcid& start,
                                             const ThesisEstimatorData& data,
                                             const ThesisEstimatorOptions& options = {});

}  // namespace pmbc::estimation
