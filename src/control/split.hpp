// The base split between the mixers: fixed, or computed. [W89 6.6-6.7, App. G]
#pragma once

#include <string>

#include "common/name_table.hpp"

namespace pmbc::control {

enum class SplitMode {
  kFixed,     //!< constant from t = 0, no split calculator (the base case of section 6.1)
  kComputed,  //!< the listing's split calculator (Appendix G as printed)
};

inline constexpr NameTable<SplitMode> kSplitModeNames{
    {{SplitMode::kFixed, "fixed"}, {SplitMode::kComputed, "computed"}}};

//! "fixed" or "computed"; throws std::invalid_argument naming the choices.
inline SplitMode ParseSplitMode(const std::string& name) {
  return kSplitModeNames.Parse(name, "split mode");
}
inline std::string ToString(SplitMode mode) { return std::string(kSplitModeNames.Name(mode)); }

//! Split settings.
struct SplitOptions {
  SplitMode mode = SplitMode::kFixed;
  double fixed = 0.6;           //!< the fixed split [-] (60/40, section 6.1)
  double initial = 0.75;        //!< computed split's starting value (split=0.75D0) [-]
  double mid_target_ph = 5.0;   //!< midpoint target of the calculator [pH]
  double min = 0.6, max = 0.8;  //!< clip of splitn [-]
  double filter = 0.6;          //!< split = filter split + (1 - filter) splitn (text: 0.99)
};

//! One step of the split calculator: [PMBC.BAS Sprvsr; W89 App. G]
//!   splitn = BF(mid target) / BF_sp (1 when BF_sp = 0), clipped to [min, max]
//!   split  = 0.6 split + 0.4 splitn
inline double NextSplit(double split,
                        double mid_target_flow_lpm,
                        double setpoint_lpm,
                        const SplitOptions& o) {
  double splitn = setpoint_lpm == 0.0 ? 1.0 : mid_target_flow_lpm / setpoint_lpm;
  if (splitn < o.min) {
    splitn = o.min;
  } else if (splitn > o.max) {
    splitn = o.max;
  }
  return split * o.filter + splitn * (1.0 - o.filter);
}

}  // namespace pmbc::control
