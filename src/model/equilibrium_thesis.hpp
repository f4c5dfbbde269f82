// The thesis's own speciation: 2x2 Newton on (x, delta) with its ad-hoc restarts,
// exactly as PMBC.BAS's DataGen does it (label 200). Kept faithful as the baseline of the
// thesis engine; SolveSpeciation (equilibrium.hpp) is the robust solver.
#pragma once

#include <array>

#include "model/composition.hpp"

namespace pmbc::model {

//! The unknowns the thesis Newton iterates on, carried from one call to the next
//! (DataGen starts each pass from the previous pass's values) [mol/L].
struct ThesisNewtonState {
  double x = 1e-5;     //!< weak acid dissociated [mol/L] (PMBC.BAS: x1 = .1D-4)
  double delta = 0.0;  //!< water dissociated [mol/L] (PMBC.BAS: del1 = 0D0)
};

//! Options of ThesisSpeciation.
struct ThesisNewtonOptions {
  //! Stop when |dx| or |ddelta| <= this [mol/L]: the printed `AND` of the two "continue"
  //! tests. [PMBC.BAS DataGen]  (Appendix B's text states a relative 1e-5 rule instead.)
  double step_tolerance = 1e-14;
  //! DEVIATION [SPEC 1.7]: QuickBASIC's loop has no cap (a solve that never stops hangs the
  //! listing). This one is never reached in the thesis's scenarios; reaching it is reported
  //! in the result (converged = false), and the thesis engine ends the run there.
  int max_passes = 10000;
  bool operator==(const ThesisNewtonOptions&) const = default;
};

//! Outcome of one thesis Newton solve.
struct ThesisSpeciationResult {
  double ph = 0.0;            //!< pH = -LOG(h)/LOG(10) [-]
  double hydrogen = 0.0;      //!< h = alpha + x + delta [mol/L]
  int iterations = 0;         //!< accepted Newton steps (the listing's itn) [-]
  int singular_restarts = 0;  //!< det = 0: x, delta scaled by 0.03 [-]
  int negative_restarts = 0;  //!< h < 0: x *= 1.5, delta *= 0.03 [-]
  bool converged = true;      //!< false when max_passes was reached
};

//! The thesis's 2x2 Newton for f1, f2 [W89 Eqs 3.4.1-3.4.3, App. B; PMBC.BAS DataGen]
//! given Ka [mol/L] and Kw [(mol/L)^2], from (and updating) the warm start `state`.
//!   f1 = Ka (beta - x) - (alpha + x + delta)(x + gamma)
//!   f2 = Kw - (alpha + x + delta)(delta + eps)
//!   det = 0            -> x *= 0.03, delta *= 0.03, retry
//!   h = alpha+x+delta < 0 -> x *= 1.5, delta *= 0.03, retry
//!   stop when |dx| <= 1e-14 or |ddelta| <= 1e-14
[[nodiscard]] ThesisSpeciationResult ThesisSpeciation(const Composition& c,
                                                      double ka,
                                                      double kw,
                                                      ThesisNewtonState& state,
                                                      const ThesisNewtonOptions& options = {});

//! Three ThesisSpeciation solves at once (the thesis engine's three points of a pass), their
//! passes interleaved so that the three Newton chains overlap in the CPU: each result and
//! state is bit for bit what ThesisSpeciation(c[i], ka[i], kw[i], *state[i], options) gives
//! (the same code does each pass), only faster.
[[nodiscard]] std::array<ThesisSpeciationResult, 3> ThesisSpeciation3(
    const std::array<Composition, 3>& c,
    const std::array<double, 3>& ka,
    const std::array<double, 3>& kw,
    std::array<ThesisNewtonState*, 3> state,
    const ThesisNewtonOptions& options = {});

}  // namespace pmbc::model
