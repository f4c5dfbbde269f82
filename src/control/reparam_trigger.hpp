// When to re-parameterize the model: filtered effluent statistics and trigger 1.
// [W89 5.1, App. H; PMBC.BAS Sprvsr]
#pragma once

#include <cmath>

#include "common/name_table.hpp"

namespace pmbc::control {

//! When the model is re-parameterized. [W89 5.1, Table 6.6]
enum class TriggerKind {
  kEverySteadyInstant = 1,  //!< trigger 1: whenever a steady state is identified (base case)
  kOncePerSteadyState = 2,  //!< trigger 2: once per steady state, until it is lost
};

//! How trigger 2 decides that the steady state is lost.
enum class SteadyStateLoss {
  kSvAbove,      //!< sv > sv_lost (0.22, Table 6.6's footnote)
  kPhDeviation,  //!< |pH_out - pH_at_ss| > ph_deviation_lost (0.5; chapter 7's proposal)
};
inline constexpr NameTable<SteadyStateLoss> kSteadyStateLossNames{
    {{SteadyStateLoss::kSvAbove, "sv"}, {SteadyStateLoss::kPhDeviation, "ph_deviation"}}};

//! Settings of steady-state detection and of the trigger.
struct TriggerOptions {
  TriggerKind kind = TriggerKind::kEverySteadyInstant;
  SteadyStateLoss loss = SteadyStateLoss::kSvAbove;
  double sv_lost = 0.22;           //!< trigger 2's loss threshold on sv [pH]
  double ph_deviation_lost = 0.5;  //!< chapter 7's loss threshold on |pH_out - pH_at_ss| [pH]
  //! Chapter 7: also parameterize when the filtered effluent leaves setpoint +- band, once at
  //! each exit (or at every control instant outside the band with band_every_instant).
  bool band_exit = false;
  double band = 1.0;  //!< [pH]
  bool band_every_instant = false;
  //! Chapter 7: keep the integral of the control law at a parameterization instead of
  //! zeroing it (the listing zeroes it).
  bool keep_integral = false;
  //! sv below this is a steady state. The code's 0.175, a single-precision literal in
  //! QuickBASIC, so the threshold is the double nearest 0.175f; section 6.1 says 0.18.
  double sv_threshold = static_cast<double>(0.175f);
  //! The last change of the base set point must be below this [L/min] (0.01, single).
  double setpoint_change_threshold_lpm = static_cast<double>(0.01f);
  double filter_alpha = 0.3;  //!< a2 [-]
  double xf_initial = 7.0;    //!< xf = 7.0D0 [pH]
  double vf_initial = 0.15;   //!< vf = 0.15D0 [pH^2]
};

//! Filtered effluent statistics, updated at each control instant: [W89 App. H]
//!   xf = 0.3 pH + 0.7 xf;  vf = 0.3 (xf - pH)^2 + 0.7 vf;  sv = vf^0.5
struct SteadyStateFilter {
  double xf = 7.0;   //!< [pH]
  double vf = 0.15;  //!< [pH^2]
  double sv = 0.0;   //!< [pH]
  void Update(double ph, double a2) {
    xf = 0.3 * ph + 0.7 * xf;
    const double dev = xf - ph;
    vf = a2 * (dev * dev) + (1 - a2) * vf;
    sv = std::pow(vf, 0.5);
  }
};

//! Trigger 1: parameterize whenever sv < threshold and the last set-point change is small.
inline bool Trigger1(double sv, double setpoint_change_lpm, const TriggerOptions& o) {
  return sv < o.sv_threshold && setpoint_change_lpm < o.setpoint_change_threshold_lpm;
}

}  // namespace pmbc::control
