#include "model/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {
namespace {

void RequireNonNegative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    std::ostringstream os;
    os << "SolveSpeciation: " << name << " = " << value << " must be a finite, non-negative number";
    throw std::invalid_argument(os.str());
  }
}

// x(h) = (Ka beta - h gamma) / (Ka + h): weak acid dissociated at [H+] = h. [W89 Eq. 3.4.1]
double DissociatedWeakAcid(const Composition& c, double ka, double h) {
  return (ka * c.weak_acid - h * c.salt) / (ka + h);
}

}  // namespace

double ChargeBalanceSlope(const Composition& c, double ka, double kw, double h) {
  const double s = ka + h;
  return 1.0 + kw / (h * h) + ka * (c.weak_acid + c.salt) / (s * s);
}

double ChargeBalance(const Composition& c, double ka, double kw, double h) {
  // [W89 Eqs 3.4.1-3.4.3] with x and delta eliminated:
  //   F(h) = h + eps - alpha - Kw/h - x(h)
  return (h + c.base) - (c.strong_acid + kw / h) - DissociatedWeakAcid(c, ka, h);
}

SpeciationResult SolveSpeciationK(const Composition& c,
                                  double ka,
                                  double kw,
                                  const SpeciationOptions& options) {
  RequireNonNegative(c.weak_acid, "weak_acid [mol/L]");
  RequireNonNegative(c.strong_acid, "strong_acid [mol/L]");
  RequireNonNegative(c.salt, "salt [mol/L]");
  RequireNonNegative(c.base, "base [mol/L]");
  RequireNonNegative(ka, "Ka [mol/L]");
  if (!(kw > 0.0) || !std::isfinite(kw)) {
    throw std::invalid_argument("SolveSpeciation: Kw must be finite and positive");
  }

  // A bracket [p_lo, p_hi] in pH with F(10^-p_lo) > 0 > F(10^-p_hi):
  //   h_hi = alpha + beta + 1 gives F >= 1 + eps - Kw/h_hi > 0 (x <= beta);
  //   h_lo = Kw / (eps + gamma + 1) gives F <= h_lo - alpha - 1 < 0 (x >= -gamma).
  double p_lo = -std::log10(c.strong_acid + c.weak_acid + 1.0);
  double p_hi = -std::log10(kw / (c.base + c.salt + 1.0));
  // Far outside chemistry (e.g. 1e308 mol/L of base with a subnormal Kw, found by fuzzing)
  // the bracket itself over- or underflows: refuse such input rather than return a NaN pH.
  if (!std::isfinite(p_lo) || !std::isfinite(p_hi) || !(p_lo < p_hi)) {
    std::ostringstream os;
    os << "SolveSpeciation: the pH bracket [" << p_lo << ", " << p_hi
       << "] is not finite for Kw = " << kw << " (mol/L)^2 and base + salt = " << c.base + c.salt
       << " mol/L; the input is outside the range double precision can solve";
    throw std::invalid_argument(os.str());
  }

  double p = options.ph_guess;
  if (!(p > p_lo && p < p_hi)) p = (7.0 > p_lo && 7.0 < p_hi) ? 7.0 : 0.5 * (p_lo + p_hi);

  SpeciationResult result;
  result.status = SpeciationStatus::kMaxIterations;
  constexpr double kMachineEpsilon = std::numeric_limits<double>::epsilon();
  for (int it = 1; it <= options.max_iterations; ++it) {
    result.iterations = it;
    const double h = std::pow(10.0, -p);
    const double f = ChargeBalance(c, ka, kw, h);
    // Inside the bracket F is finite for any input whose products Ka beta, Ka gamma fit in a
    // double; beyond that (1e195 mol/L with Ka 1e195, found by make fuzz) it overflows and the
    // iteration would return a NaN pH: refuse such input.
    if (!std::isfinite(f)) {
      std::ostringstream os;
      os << "SolveSpeciation: the charge balance overflows at pH " << p << " for Ka = " << ka
         << " mol/L, Kw = " << kw << " (mol/L)^2 and weak acid " << c.weak_acid << ", salt "
         << c.salt << " mol/L; the input is outside the range double precision can solve";
      throw std::invalid_argument(os.str());
    }
    // F increases with h, so it decreases with p.
    if (f > 0.0) {
      p_lo = p;
    } else if (f < 0.0) {
      p_hi = p;
    }
    // Newton in p: dF/dp = dF/dh * dh/dp = -ln(10) h dF/dh.
    const double dfdp = -kLn10 * h * ChargeBalanceSlope(c, ka, kw, h);
    // A slope that over- or underflows gives no Newton step: bisect (never for chemistry).
    const double newton_step = std::isfinite(dfdp) && dfdp != 0.0 ? -f / dfdp : 0.0;
    const bool newton_usable = std::isfinite(dfdp) && dfdp != 0.0;
    // |F| below the rounding error of its own evaluation: its sign and the Newton step are
    // noise, so iterating on would only let p drift (unbuffered mixtures near pH 7 did so
    // until max_iterations). The error bound of F counts each term once:
    //   |h + eps| + |alpha + Kw/h| + (Ka beta + h gamma) / (Ka + h).
    const double f_noise =
        4.0 * kMachineEpsilon *
        (h + c.base + c.strong_acid + kw / h + (ka * c.weak_acid + h * c.salt) / (ka + h));
    // A converged Newton step is applied before stopping, even when rounding puts p + step
    // on the bracket's end (p already equals that end after the update above): the
    // bracket is then only clamped, never used to replace the step by a bisection.
    if (f == 0.0 || std::abs(f) <= f_noise ||
        (newton_usable && std::abs(newton_step) <= options.ph_tolerance)) {
      p = std::clamp(p + newton_step, p_lo, p_hi);
      result.status = SpeciationStatus::kConverged;
      break;
    }
    double p_next = p + newton_step;
    if (!newton_usable || !(p_next > p_lo && p_next < p_hi))
      p_next = 0.5 * (p_lo + p_hi);  // bisect
    p = p_next;
    if (p_hi - p_lo <= 4.0 * kMachineEpsilon * std::max(1.0, std::abs(p))) {
      result.status = SpeciationStatus::kConverged;
      break;
    }
  }

  result.ph = p;
  result.hydrogen = std::pow(10.0, -p);
  result.x = DissociatedWeakAcid(c, ka, result.hydrogen);
  // delta has two closed forms at the root: Kw/h - eps (from f2) and h - alpha - x (from
  // [H+] = alpha + x + delta). Each cancels digits of its own terms, so use the one whose
  // terms are smaller: Kw/h - eps in acid (its error ~u eps), h - alpha - x in base (where
  // Kw/h - eps would cancel two numbers near eps, ~0.1, into a delta of ~1e-5 and leave f1
  // and f2 of the returned (x, delta) off by up to ~1e-10 of their terms).
  const double h = result.hydrogen;
  if (h + c.strong_acid + std::abs(result.x) < kw / h + c.base) {
    result.delta = h - c.strong_acid - result.x;
  } else {
    result.delta = kw / h - c.base;
  }
  return result;
}

SpeciationResult SolveSpeciation(const Composition& c,
                                 double dg_cal_per_mol,
                                 double temperature_k,
                                 const SpeciationOptions& options) {
  if (!std::isfinite(dg_cal_per_mol)) {
    throw std::invalid_argument("SolveSpeciation: dG [cal/mol] must be finite");
  }
  if (!(temperature_k > 0.0) || !std::isfinite(temperature_k)) {
    throw std::invalid_argument("SolveSpeciation: temperature [K] must be finite and positive");
  }
  return SolveSpeciationK(c,
                          DissociationConstant(dg_cal_per_mol, temperature_k),
                          WaterIonProduct(temperature_k),
                          options);
}

}  // namespace pmbc::model
