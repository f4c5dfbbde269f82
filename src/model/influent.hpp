// The wastewater entering mixer 1: nominal composition over time (the chapter-6 upsets)
// plus the autoregressive drifts. [W89 6.1-6.3, Tables 6.1-6.3; PMBC.BAS main program]
#pragma once

#include <array>
#include <string>

#include "common/name_table.hpp"
#include "model/composition.hpp"
#include "model/disturbances.hpp"

namespace pmbc::model {

//! The thesis's base wastewater [mol/L]: the regulatory scenario and the step scenario's
//! first composition, as the code has it (Table 6.1 prints 0.5 for the weak acid).
//! [W89 Table 6.1; SPEC 1.5; PMBC.BAS main program]
inline constexpr Composition kBaseCaseComposition{
    .weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.0};
//! The base wastewater's weak-acid Gibbs energy of dissociation [cal/mol]. [W89 Table 6.1]
inline constexpr double kBaseCaseDgCalPerMol = 5000.0;
//! The base wastewater's flow AF [L/min]. [PMBC.BAS: afc=2.0D0; SPEC 1.5]
inline constexpr double kBaseCaseFlowLpm = 2.0;
//! The base wastewater's temperature [K]. [PMBC.BAS: tinc=298D0; SPEC 1.5]
inline constexpr double kBaseCaseTemperatureK = 298.0;

//! The influent's nominal (drift-free) values at one time; the defaults are the base case.
struct InfluentLevel {
  double weak_acid = kBaseCaseComposition.weak_acid;      //!< [mol/L]
  double strong_acid = kBaseCaseComposition.strong_acid;  //!< [mol/L]
  double salt = kBaseCaseComposition.salt;                //!< [mol/L]
  double dg_cal_per_mol = kBaseCaseDgCalPerMol;           //!< [cal/mol]
};

//! The base wastewater as an influent level. [W89 Table 6.1]
inline constexpr InfluentLevel kBaseCaseLevel{};

//! How the nominal composition moves.
enum class InfluentProfile {
  kConstant,  //!< levels[0] throughout (regulatory, 6.1)
  kStep,      //!< levels[0] before step_times[0], levels[1] before step_times[1], then levels[2]
  kRamp,      //!< levels[0] before ramp_start, linear to levels[1] at ramp_end, then levels[1]
};
inline constexpr NameTable<InfluentProfile> kInfluentProfileNames{
    {{InfluentProfile::kConstant, "constant"},
     {InfluentProfile::kStep, "step"},
     {InfluentProfile::kRamp, "ramp"}}};

//! The nominal influent schedule; flow and temperature are constant before drift.
struct InfluentSchedule {
  InfluentProfile profile = InfluentProfile::kConstant;
  std::array<InfluentLevel, 3> levels{};
  std::array<double, 2> step_times_s = {400.0, 1200.0};  //!< [s]
  double ramp_start_s = 30.0;                            //!< [s]
  double ramp_end_s = 1500.0;                            //!< [s]
  double flow_lpm = kBaseCaseFlowLpm;                    //!< nominal wastewater flow AF [L/min]
  double temperature_k = kBaseCaseTemperatureK;          //!< nominal influent temperature [K]
};

//! The nominal level at time t [s].
InfluentLevel NominalLevel(const InfluentSchedule& s, double time_s);

//! Regulatory mode (6.1): 0.05, 0.0055, 0.005 mol/L, 5000 cal/mol throughout. Table 6.1
//! prints 0.5 for weak acid; the code uses 0.05. [W89 Table 6.1]
InfluentSchedule RegulatorySchedule();

//! Step upsets at 400 s and 1200 s, as the code sets them. [W89 6.2, Table 6.2; PMBC.BAS]
InfluentSchedule StepSchedule();

//! Which end values of Table 6.3 the ramp uses. [W89 6.3, Table 6.3]
enum class RampReading {
  //! Table 6.3 as printed, but its weak-acid end value read as a damaged 0.041 (the text's
  //! -22.5 % of 0.053): 0.053 -> 0.041, 0.005 -> 0.01, 0.0075 -> 0.0005, 5000 -> 7000.
  kTable,
  //! The text's percentages applied to Table 6.3's start values: weak acid -22.5 %, strong
  //! acid +82 %, salt -96.5 %, dG +40 %: 0.041075, 0.0091, 0.0002625, 7000.
  kText,
  //! Table 6.3's OCR exactly: weak acid 0.053 -> 0.01.
  kTableOcr,
};
inline constexpr NameTable<RampReading> kRampReadingNames{{{RampReading::kTable, "table"},
                                                           {RampReading::kText, "text"},
                                                           {RampReading::kTableOcr, "table-ocr"}}};

//! "table", "text" or "table-ocr"; throws std::invalid_argument naming the choices.
inline RampReading ParseRampReading(const std::string& name) {
  return kRampReadingNames.Parse(name, "ramp reading");
}
inline std::string ToString(RampReading reading) {
  return std::string(kRampReadingNames.Name(reading));
}

//! Ramp upset (6.3) from 30 s to 1500 s with the chosen end values. [W89 Table 6.3]
InfluentSchedule RampSchedule(RampReading reading = RampReading::kTable);

//! The influent of one pass: nominal plus drift, concentrations (and the flow) clipped at zero.
struct Influent {
  Composition composition;      //!< base = 0 [mol/L]
  double dg_cal_per_mol = 0.0;  //!< g [cal/mol]
  double temperature_k = 0.0;   //!< tinc [K]
  double flow_lpm = 0.0;        //!< afc [L/min]
  int clipped = 0;              //!< how many of the three concentrations were clipped at 0
  bool flow_clipped = false;    //!< the flow's drift took it below 0 and it was clipped at 0
};

//! The influent at time t [s] with the current drifts. [PMBC.BAS main program]
Influent InfluentAt(const InfluentSchedule& s, double time_s, const InfluentDrifts& d);

}  // namespace pmbc::model
