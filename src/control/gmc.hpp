// Generic Model Control law with the thesis's gain schedule. [W89 5.2, after Lee and
// Sullivan 1988; PMBC.BAS Sprvsr]
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace pmbc::control {

//! GMC settings. [W89 Eqs 5.2.1-5.2.3]
struct GmcOptions {
  double k1_base = 1.25, k1_slope = 0.02;    //!< K1 = k1_base - k1_slope |e| [-]
  double k2_base = 0.014, k2_slope = 0.002;  //!< K2 = k2_base - k2_slope |e| [1/s]
  double ph_ss_min = 0.0, ph_ss_max = 14.0;  //!< clip of the target pH_ss [-]
  double period_s = 1.0;                     //!< control period ctldt [s]
};

//! nullopt when valid, else what is wrong.
std::optional<std::string> Validate(const GmcOptions& o);

//! The effluent pH the next steady state should have: [W89 Eq. 5.2.1]
//!   pH_ss = pH_out + K1 e + K2 int(e),  clipped to [ph_ss_min, ph_ss_max]
//! with e = setpoint - pH_out [pH] and int(e) [pH s] including this instant's e. When
//! `clipped` is given, it says whether the clip applied (counted by the closed loop).
inline double GmcTarget(double ph_out,
                        double error,
                        double error_integral,
                        const GmcOptions& o,
                        bool* clipped = nullptr) {
  const double k1 = o.k1_base - o.k1_slope * std::abs(error);
  const double k2 = o.k2_base - o.k2_slope * std::abs(error);
  double phss = ph_out + k1 * error + k2 * error_integral;
  bool clip = true;
  if (phss > o.ph_ss_max) {
    phss = o.ph_ss_max;
  } else if (phss < o.ph_ss_min) {
    phss = o.ph_ss_min;
  } else {
    clip = false;
  }
  if (clipped) *clipped = clip;
  return phss;
}

}  // namespace pmbc::control
