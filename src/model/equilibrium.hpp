// Rigorous speciation of the thesis's chemistry, solved robustly in pH.
//
// Species [W89 Fig. 3.1]: strong acid HS (alpha), weak acid HW (beta), common-ion salt MW
// (gamma), strong base BOH (eps). Unknowns: x = weak acid dissociated, delta = water
// dissociated (may be negative) [mol/L]. [W89 Eqs 3.4.1-3.4.3, 4.2.1-4.2.2]
//   f1 = Ka (beta - x) - (alpha + x + delta)(x + gamma) = 0
//   f2 = Kw - (alpha + x + delta)(delta + eps)          = 0
//   [H+] = alpha + x + delta,  pH = -log10 [H+]
//
// With h = [H+] the two equations give x and delta in closed form,
//   x(h) = (Ka beta - h gamma) / (Ka + h),   delta(h) = Kw / h - eps,
// and the charge balance F(h) = h + eps - alpha - Kw/h - x(h) = 0 has exactly one
// positive root (dF/dh >= 1). It is solved in p = pH by Newton's method safeguarded by
// a bracket that always holds the root, so the solver cannot land on a false root with
// [H+] < 0, and [H+] is never formed as alpha + x + delta (which cancels digits). It stops
// when the Newton step is below ph_tolerance or |F| is below the rounding error of its own
// evaluation (beyond that the step is noise and p would only drift).
#pragma once

#include <limits>

#include "model/composition.hpp"

namespace pmbc::model {

//! How a speciation ended.
enum class SpeciationStatus {
  kConverged,      //!< the bracket collapsed, the Newton step fell below tolerance, or |F| fell
                   //!< to the rounding error of its evaluation
  kMaxIterations,  //!< the iteration cap was reached (never seen in the tests)
};

//! Options of SolveSpeciation.
struct SpeciationOptions {
  int max_iterations = 200;     //!< cap on safeguarded Newton iterations [-]
  double ph_tolerance = 1e-14;  //!< stop when the pH step is below this [pH units]
  //! Warm start [pH units]; NaN = none (the bracket's centre and pH 7 are tried).
  double ph_guess = std::numeric_limits<double>::quiet_NaN();
};

//! The equilibrium of one stream.
struct SpeciationResult {
  double ph = 0.0;        //!< pH = -log10 [H+] [-]
  double hydrogen = 0.0;  //!< [H+] [mol/L]
  double x = 0.0;         //!< weak acid dissociated [mol/L]
  double delta = 0.0;     //!< water dissociated [mol/L] (negative when base is in excess)
  int iterations = 0;     //!< Newton or bisection iterations [-]
  SpeciationStatus status = SpeciationStatus::kConverged;
};

//! Equilibrium of a stream of composition `c` [mol/L] given Ka [mol/L] and Kw [(mol/L)^2].
//! Throws std::invalid_argument on a negative or non-finite concentration or constant.
[[nodiscard]] SpeciationResult SolveSpeciationK(const Composition& c,
                                                double ka,
                                                double kw,
                                                const SpeciationOptions& options = {});

//! Equilibrium of a stream of composition `c` [mol/L], weak-acid Gibbs energy dG
//! [cal/mol] at temperature T [K]: Ka = exp(-dG/(R T)), Kw = Kw(T). [W89 Eq. 4.2.1, App. A]
[[nodiscard]] SpeciationResult SolveSpeciation(const Composition& c,
                                               double dg_cal_per_mol,
                                               double temperature_k,
                                               const SpeciationOptions& options = {});

//! Charge-balance residual F(h) = h + eps - alpha - Kw/h - x(h) [mol/L] at [H+] = h [mol/L].
double ChargeBalance(const Composition& c, double ka, double kw, double hydrogen);

//! Slope of the charge balance dF/dh [-] at [H+] = h [mol/L]; always >= 1.
//!   dF/dh = 1 + Kw/h^2 + Ka (beta + gamma) / (Ka + h)^2
double ChargeBalanceSlope(const Composition& c, double ka, double kw, double hydrogen);

}  // namespace pmbc::model
