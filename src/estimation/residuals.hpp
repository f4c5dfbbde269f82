// Residuals of the fictitious-acid fit, as templated functors for ceres::AutoDiffCostFunction.
// [W89 Eq. 3.4.11, App. F; SPEC 2.3]
//
// Parameters, one block of two, well scaled (both O(1)):
//   x[0] = log10 Af            (Af in mol/L, undiluted)
//   x[1] = pKa_f = dGf / (R T ln 10)   at the fit's one (reference) temperature T
// so that Af = 10^x[0], exp(dGf/RT) = 10^x[1], Ka_f = 10^-x[1]. A reading at another
// temperature T_i scales x[1] by T / T_i (PointReading::pka_scale; batch fits only).
//
// Each functor is one point i (influent, midpoint, effluent), so that a robust loss acts on
// each reading separately. The weight enters as sqrt(w_i) * r_i (STYLE 8). A functor returns
// false (Ceres then rejects the trial step) when a value it forms is not finite, e.g. when
// 10^x[1] overflows in a trial step; it never throws.
#pragma once

#include <ceres/jet.h>

#include <cmath>
#include <exception>

#include "model/composition.hpp"
#include "model/equilibrium.hpp"
#include "model/units.hpp"

namespace pmbc::estimation {
namespace detail {

//! The value of a double or of a Jet (its scalar part), for tests on a trial point.
inline double ScalarPart(double x) { return x; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& x) {
  return ScalarPart(x.a);
}

//! True when the value and every derivative are finite.
inline bool AllFinite(double x) { return std::isfinite(x); }
template <typename T, int N>
bool AllFinite(const ceres::Jet<T, N>& x) {
  return std::isfinite(ScalarPart(x.a)) && x.v.allFinite();
}

//! 10^x for doubles and Jets, as exp(x ln 10).
template <typename T>
T Pow10(const T& x) {
  using std::exp;
  return exp(x * model::kLn10);
}

}  // namespace detail

//! One reading, in the form both residuals take. h = 10^-pH, C = h - Kw/h. [W89 Eq. 3.4.11]
struct PointReading {
  double ph = 7.0;           //!< the (filtered) reading pH_i [-]
  double base = 0.0;         //!< e_i from CalBase [mol/L]
  double dilution = 1.0;     //!< Af_i / Af: 1, AF/(AF + split BF), AF/(AF + BF) [-]
  double kw = 1e-14;         //!< Kw at the fit's temperature [(mol/L)^2]
  double sqrt_weight = 1.0;  //!< sqrt(w_i) [-]
  //! T_ref / T_i: the fit's parameter is pKa_f at the reference temperature T_ref, and this
  //! reading's pKa_f = dGf / (R T_i ln 10) = x[1] T_ref / T_i [-]. 1 (exactly) when the
  //! reading is at T_ref, as all three are in the controller's fit.
  double pka_scale = 1.0;
};

//! The thesis's inverted equilibrium, point i: [W89 App. F, Eq. (i); SPEC 2.3]
//!   r_i = sqrt(w_i) [ exp(dGf/RT) - (Af_i - C_i - e_i) / (h_i (C_i + e_i)) ]
//! Since h_i (C_i + e_i) D_i = 1 with D_i = 1/(h_i (C_i + e_i)), this is
//!   r_i = sqrt(w_i) [ 10^pKa - b_i Af + 10^pH_i ],   b_i = dilution_i / (h_i (C_i + e_i)),
//! linear in (Af, exp(dGf/RT)) [L/mol]. S = sum_i r_i^2 is the thesis's objective.
class InvertedEquilibriumResidual {
 public:
  explicit InvertedEquilibriumResidual(const PointReading& p)
      : sqrt_w_(p.sqrt_weight), pka_scale_(p.pka_scale) {
    const double h = std::pow(10.0, -p.ph);
    const double c = h - p.kw / h;
    slope_ = p.dilution / (h * (c + p.base));
    offset_ = 1.0 / h;
  }

  //! b_i [L/mol / (mol/L)]: the coefficient of Af. Not finite when C_i + e_i = 0.
  double slope() const { return slope_; }
  //! 10^pH_i = 1/h_i [L/mol].
  double offset() const { return offset_; }

  template <typename T>
  bool operator()(const T* const x, T* residual) const {
    const T af = detail::Pow10(x[0]);
    const T exgrt = detail::Pow10(x[1] * pka_scale_);  // exp(dGf/RT_i) = 1/Ka_f
    residual[0] = sqrt_w_ * (exgrt - slope_ * af + offset_);
    return detail::AllFinite(residual[0]);
  }

 private:
  double sqrt_w_ = 1.0;
  double pka_scale_ = 1.0;
  double slope_ = 0.0;
  double offset_ = 0.0;
};

//! The pH-space residual, point i: model pH minus reading, in units of the reading's sd:
//!   r_i = sqrt(w_i) (pH_model(Af_i, Ka_f, e_i) - pH_i) / sd
//! pH_model is the root in h of the charge balance of one weak acid with strong base
//! [W89 Eq. 3.4.11, as x = C + e = Ka Af_i / (Ka + h)]:
//!   F(h) = h + e_i - Kw/h - Ka Af_i / (Ka + h) = 0.
//! It is solved in double (model::SolveSpeciationK, warm-started at the reading); then one
//! Newton step in the Jet type from that root gives exact first derivatives (implicit-
//! function theorem: dp/dtheta = -(dF/dtheta) / (dF/dp), dF/dp = -ln10 h dF/dh).
//! With sd the reading's noise and unit weights, the cost is the negative log-likelihood
//! of Gaussian meter noise (up to a constant).
class PhResidual {
 public:
  PhResidual(const PointReading& p, double ph_sd) : p_(p), scale_(p.sqrt_weight / ph_sd) {}

  template <typename T>
  bool operator()(const T* const x, T* residual) const {
    const T af = p_.dilution * detail::Pow10(x[0]);
    const T ka = detail::Pow10(-x[1] * p_.pka_scale);
    if (!detail::AllFinite(af) || !detail::AllFinite(ka)) return false;
    const double af0 = detail::ScalarPart(af);
    const double ka0 = detail::ScalarPart(ka);
    double p0 = 0.0;
    if (!ModelPhDouble(af0, ka0, &p0)) return false;
    const double h0 = std::pow(10.0, -p0);
    // F at the double root with Jet parameters: its value is ~0, its derivatives dF/dtheta.
    const T f = h0 + p_.base - p_.kw / h0 - ka * af / (ka + h0);
    const double dfdh = 1.0 + p_.kw / (h0 * h0) + ka0 * af0 / ((ka0 + h0) * (ka0 + h0));
    const double dfdp = -model::kLn10 * h0 * dfdh;
    const T ph_model = p0 - f / dfdp;
    residual[0] = scale_ * (ph_model - p_.ph);
    return detail::AllFinite(residual[0]);
  }

  //! The model pH [-] at (Af_i, Ka_f) in double; false when the solver cannot give one.
  bool ModelPhDouble(double af_i, double ka, double* ph) const {
    if (!(af_i >= 0.0) || !std::isfinite(af_i) || !(ka >= 0.0) || !std::isfinite(ka)) {
      return false;
    }
    try {
      model::SpeciationOptions so;
      so.ph_guess = p_.ph;
      const model::Composition c{
          .weak_acid = af_i, .strong_acid = 0.0, .salt = 0.0, .base = p_.base};
      const model::SpeciationResult r = model::SolveSpeciationK(c, ka, p_.kw, so);
      if (r.status != model::SpeciationStatus::kConverged || !std::isfinite(r.ph)) return false;
      *ph = r.ph;
      return true;
    } catch (const std::exception&) {
      return false;  // never throw through Ceres
    }
  }

 private:
  PointReading p_;
  double scale_ = 1.0;
};

}  // namespace pmbc::estimation
