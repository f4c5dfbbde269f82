#include "model/equilibrium.hpp"

#include <cmath>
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
    os << "SolveSpeciation: " << name << " = " << value
       << " must be a finite, non-negative number";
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

  double p = options.ph_guess;
  if (!(p > p_lo && p < p_hi)) p = (7.0 > p_lo && 7.0 < p_hi) ? 7.0 : 0.5 * (p_lo + p_hi);

  SpeciationResult result;
  result.status = SpeciationStatus::kMaxIterations;
  for (int it = 1; it <= options.max_iterations; ++it) {
    result.iterations = it;
    const double h = std::pow(10.0, -p);
    const double f = ChargeBalance(c, ka, kw, h);
    if (f == 0.0) {
      result.status = SpeciationStatus::kConverged;
      break;
    }
    // F increases with h, so it decreases with p.
    if (f > 0.0) {
      p_lo = p;
    } else {
      p_hi = p;
    }
    // Newton in p: dF/dp = dF/dh * dh/dp = -ln(10) h dF/dh.
    const double dfdp = -kLn10 * h * ChargeBalanceSlope(c, ka, kw, h);
    double p_next = p - f / dfdp;
    // A Newton step below the tolerance ends the solve here, even when it rounds to p
    // itself: p has just become an end of the bracket, and bisecting would throw away a
    // converged p for the bracket's middle (30-40 more iterations from a warm start).
    if (std::abs(p_next - p) <= options.ph_tolerance) {
      if (p_next > p_lo && p_next < p_hi) p = p_next;
      result.status = SpeciationStatus::kConverged;
      break;
    }
    if (!(p_next > p_lo && p_next < p_hi)) p_next = 0.5 * (p_lo + p_hi);  // bisect
    const double step = std::abs(p_next - p);
    p = p_next;
    if (step <= options.ph_tolerance || p_hi - p_lo <= 4.0 * std::numeric_limits<double>::epsilon()) {
      result.status = SpeciationStatus::kConverged;
      break;
    }
  }

  result.ph = p;
  result.hydrogen = std::pow(10.0, -p);
  result.x = DissociatedWeakAcid(c, ka, result.hydrogen);
  result.delta = kw / result.hydrogen - c.base;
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
  return SolveSpeciationK(c, DissociationConstant(dg_cal_per_mol, temperature_k),
                          WaterIonProduct(temperature_k), options);
}

}  // namespace pmbc::model
