// The plant as one index-1 DAE, F(t, y, y') = 0: the balances of both mixers (and the
// blender) and the equilibrium of every measured point, for one sample's inputs held
// constant. SUNDIALS-free: spans in, spans out (ida_engine.cpp adapts it to IDA).
//
// Unknowns y, in this order (docs/engines.md, section 5):
//   per vessel v (mixer 1, mixer 2, blender): beta_v, alpha_v, gamma_v, eps_v, T_v   differential
//   per point j (midpoint, effluent, blender): p_j = pH_j                              algebraic
//     (formulation x-delta: x_j, delta_j instead of p_j)
// The influent point (0) is outside the DAE: its stream is the sample's input, constant over the
// sample, so its pH is one scalar solve per sample (ida_engine.cpp), not an unknown of IDA.
//
// Balances, per invariant or temperature c of each vessel, rates [1/s] and sources of the
// sample (as [EX Eq. 1], flows per minute):                                      [IDA Eq. 1]
//   F_1 = c1' - (a1 - k1 c1)
//   F_2 = c2' - (a2 + q12 c1 - k2 c2)
//   F_3 = c3' - (q23 c2 - k3 c3)
// Equilibrium at point j, with h = 10^-p, Ka = exp(-dG/(R T)), Kw = Kw(T), B = beta + gamma:
//   P = h + gamma + eps                       cations  [mol/L]
//   N = alpha + Kw/h + Ka B / (Ka + h)        anions (S-, OH-, W-)  [mol/L]
//   charge balance:  r_j = P - N            = F(h) of equilibrium.hpp              [IDA Eq. 2]
//   log ratio:       r_j = ln P - ln N      (dimensionless; the default)            [IDA Eq. 3]
//   x-delta:         f1 = Ka (beta - x) - H (x + gamma),  f2 = Kw - H (delta + eps),
//                    H = alpha + x + delta  [W89 Eqs 3.4.1-3.4.3]                   [IDA Eq. 4]
// Ka and Kw depend on the vessel's temperature, a differential unknown, so dr/dT is in the
// Jacobian: dKa/dT = Ka dG / (R T^2), dKw/dT = -ln(10) (C2 + 2 C3 T) Kw  [W89 App. A].
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "model/equilibrium.hpp"
#include "model/ida_options.hpp"
#include "model/mixer.hpp"

namespace pmbc::model {

//! The components of one vessel's differential state, in their order in y.
enum class VesselComponent : std::size_t {
  kWeakAcid = 0,    //!< beta [mol/L]
  kStrongAcid = 1,  //!< alpha [mol/L]
  kSalt = 2,        //!< gamma [mol/L]
  kBase = 3,        //!< eps [mol/L]
  kTemperature = 4  //!< T [K]
};

//! The measured points, in their order in y: 0 influent, 1 midpoint (mixer 1), 2 effluent
//! (mixer 2), 3 blender.
inline constexpr std::size_t kDaePointCount = 4;

class MixerDae {
 public:
  //! Components per vessel [-].
  static constexpr std::size_t kComponents = 5;

  //! The DAE of the plant `p` (two mixers, and the blender when p.blender) with the
  //! algebraic unknowns of `formulation`; with IdaAlgebra::kAfterwards it has no algebraic
  //! part (an ODE). Throws std::invalid_argument on a non-positive volume.
  //! With `outlet_integral`, five more differential unknowns after the vessels' hold the
  //! outlet vessel's (mixer 2's, or the blender's) invariants and temperature integrated over
  //! the sample, Q_c' = c_outlet [mol s/L], [K s]: the outflow for a mass balance.
  MixerDae(const PlantParams& p,
           IdaFormulation formulation,
           IdaAlgebra algebra,
           bool outlet_integral = false);

  std::size_t size() const { return size_; }        //!< unknowns [-]
  std::size_t vessels() const { return vessels_; }  //!< 2, or 3 with a blender [-]
  std::size_t points() const { return points_; }    //!< points with algebraic unknowns [-]
  //! The first point with algebraic unknowns: 1 (the influent, point 0, is never in the DAE).
  std::size_t first_point() const { return 1; }
  //! Whether point j (0..3) has algebraic unknowns in y.
  bool HasAlgebraic(std::size_t point) const {
    return point >= first_point() && point < first_point() + points_;
  }
  //! The sizes of the iteration matrix's diagonal blocks, in order: 1 per differential unknown,
  //! then unknowns_per_point() per point. Above them the matrix is zero [IDA Eq. 5].
  std::vector<std::size_t> DiagonalBlocks() const;
  std::size_t unknowns_per_point() const { return per_point_; }  //!< 1 (pH), 2 (x, delta) or 0
  std::size_t differential_size() const {
    return kComponents * (outlet_integral_ ? vessels_ + 1 : vessels_);
  }
  bool outlet_integral() const { return outlet_integral_; }
  //! Index in y of the outlet integral of component c (outlet_integral()).
  std::size_t OutletIntegralIndex(VesselComponent c) const {
    return kComponents * vessels_ + static_cast<std::size_t>(c);
  }
  IdaFormulation formulation() const { return formulation_; }
  //! Index in y of vessel v's component c (v = 0 mixer 1, 1 mixer 2, 2 blender).
  std::size_t Index(std::size_t vessel, VesselComponent c) const {
    return kComponents * vessel + static_cast<std::size_t>(c);
  }
  //! Index in y of point j's first algebraic unknown (HasAlgebraic(j)).
  std::size_t AlgebraicIndex(std::size_t point) const {
    return differential_size() + per_point_ * (point - first_point());
  }

  //! The sample's inputs, held constant until the next call (rates, sources, dG, influent).
  //! Throws std::invalid_argument on a negative or non-finite flow.
  void SetInputs(const MixerInputs& in);
  const MixerInputs& inputs() const { return inputs_; }

  //! The residual F(t, y, y') [IDA Eqs 1-4] into r: balances in [mol/(L s)] and [K/s], the
  //! equilibrium rows as the formulation writes them. Returns 0, or +1 (recoverable) when y
  //! is not a legal state: a non-finite unknown, a pH whose [H+] is not a positive finite
  //! double, a non-positive temperature, or (x-delta) [H+] = alpha + x + delta <= 0.
  int Residual(double t,
               std::span<const double> y,
               std::span<const double> yp,
               std::span<double> r) const;

  //! The iteration matrix J = dF/dy + cj dF/dy' [IDA Eq. 5], dense and column-major
  //! (element (i, k) at jac[i + k size()]), every entry written. Returns 0, or +1 as Residual.
  int Jacobian(double cj, std::span<const double> y, std::span<double> jac) const;

  //! 1 for the differential unknowns, 0 for the algebraic ones (IDASetId).
  void DifferentialId(std::span<double> id) const;

  //! Writes the vessels of `s` into the differential part of y.
  void SetState(const PlantState& s, std::span<double> y) const;
  //! The vessels' state in y (the blender's is left at its default without one).
  PlantState State(std::span<const double> y) const;

  //! The stream at point j (0..3): its composition (the influent's from the inputs, with no
  //! base) and temperature [K].
  Composition PointComposition(std::size_t point, std::span<const double> y) const;
  double PointTemperature(std::size_t point, std::span<const double> y) const;

  //! The pH at point j that y holds: p_j, or -log10(alpha + x + delta) (NaN when <= 0).
  double Ph(std::size_t point, std::span<const double> y) const;
  //! Sets point j's algebraic unknowns to those of pH `ph` (x-delta: x(h) and
  //! delta = Kw/h - eps, their closed forms at [H+] = h).
  void SetAlgebraicFromPh(std::size_t point, double ph, std::span<double> y) const;
  //! Sets point j's algebraic unknowns from a speciation of its stream.
  void SetAlgebraic(std::size_t point, const SpeciationResult& s, std::span<double> y) const;

  //! y'_d = f(y_d): the balances' right-hand sides [mol/(L s)], [K/s].
  void DifferentialSlopes(std::span<const double> y, std::span<double> yp) const;
  //! y'_a from the differentiated constraint, dr/dy_d y'_d + dr/dy_a y'_a = 0, given the
  //! differential slopes already in yp [IDA Eq. 6]. Returns 0, or +1 as Residual.
  int AlgebraicSlopes(std::span<const double> y, std::span<double> yp) const;

  //! y'' along the solution at (y, y') [IDA Eq. 7]: y''_d = (Q - K) y'_d exactly (the balances
  //! are linear with constant inputs), y''_a by a forward difference of y'_a over `dt_fd_s`
  //! along (y', y''). For the first step after a restart. Returns 0, or +1 as Residual.
  int SecondDerivatives(std::span<const double> y,
                        std::span<const double> yp,
                        std::span<double> ypp,
                        double dt_fd_s) const;

  //! dG of the sample [cal/mol].
  double dg_cal_per_mol() const { return inputs_.influent.dg_cal_per_mol; }

 private:
  // Ka, Kw and their temperature derivatives at T.
  struct Constants {
    double ka = 0.0, kw = 0.0;          // [mol/L], [(mol/L)^2]
    double dka_dt = 0.0, dkw_dt = 0.0;  // per K
  };
  // One equilibrium row (or two, x-delta) and its partial derivatives.
  struct PointRow {
    std::array<double, 2> r{};
    // d r_i / d(alg unknown k)
    std::array<std::array<double, 2>, 2> d_alg{};
    // d r_i / d(beta, alpha, gamma, eps, T) of the stream's vessel
    std::array<std::array<double, kComponents>, 2> d_vessel{};
  };

  Constants ConstantsAt(double temperature_k) const;
  // The equilibrium row(s) of point j; derivatives only when `derivatives`. false when the
  // state is illegal (the residual's +1).
  bool EvaluatePoint(std::size_t point,
                     std::span<const double> y,
                     bool derivatives,
                     PointRow& row) const;

  PlantParams params_;
  IdaFormulation formulation_;
  std::size_t vessels_ = 2;
  std::size_t points_ = 0;
  std::size_t per_point_ = 1;
  bool outlet_integral_ = false;
  std::size_t size_ = 0;
  MixerInputs inputs_;
  double k1_ = 0.0, k2_ = 0.0, k3_ = 0.0;  // outflow rates [1/s]
  // a1, a2 per component (beta, alpha, gamma, eps, T) [mol/(L s)] or [K/s]
  std::array<double, kComponents> a1_{}, a2_{};
  Constants influent_constants_;
};

}  // namespace pmbc::model
