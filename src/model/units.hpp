// Units of pmbc, declared once (as Cantera's Phase.h does).
//
// pmbc uses the thesis's units throughout, so that its numbers can be pasted in:
//   concentration  [mol/L]      volume  [L]        flow  [L/min]
//   temperature    [K]          energy  [cal/mol]  time  [s]
// Flows are per minute and time is in seconds: convert only with kSecondsPerMinute.
#pragma once

namespace pmbc::model {

//! Seconds in one minute [s/min]; the only place min <-> s is converted.
inline constexpr double kSecondsPerMinute = 60.0;

//! Gas constant R [cal/(mol K)], as PMBC.BAS sets it (r = 1.987D0). [W89 Eq. 4.2.1]
inline constexpr double kGasConstant = 1.987;

//! Natural log of 10, for pH = -log10[H+] conversions [-].
inline constexpr double kLn10 = 2.302585092994045684;

}  // namespace pmbc::model
