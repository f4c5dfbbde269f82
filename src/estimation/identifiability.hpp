// How much the readings say about (Af, dGf): the conditioning of J'J, the correlation of
// the estimates, and profile-likelihood intervals, at one set of readings or over a map of
// midpoint and effluent pH positions. Where all the readings sit on one part of the
// titration curve, three points carry too little information (W89 6.2: after the 1200 s
// upset "the controller has information concerning the lower portion of the titration
// curve but no information concerning the neutrality region or above"). No file IO.
// [W89 5.1, 6.2, 6.8; docs/estimation.md section 10]
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_study.hpp"

namespace pmbc::estimation {

//! Settings of a profile-likelihood interval.
struct ProfileOptions {
  //! The interval is {v : 2 (cost(v) - cost at the fit) <= level}, cost = 0.5 sum r_i^2 of
  //! the whitened pH residual: chi^2(0.95, 1 dof) = 3.84 for a 95 % interval.
  double deviance_level = kChiSquare95OneDof;
  //! First step away from the fit, doubled until the deviance passes the level: in pKa
  //! units for dGf, in log10 units for Af; half the Wald SE instead when that is smaller.
  double initial_step = 0.01;
  int max_steps = 64;
  //! Bisection of the crossing stops when the bracket is below this fraction of its
  //! distance from the fit [-].
  double relative_tolerance = 1e-3;
};

//! A profile-likelihood interval of one parameter, in its natural units.
struct ProfileInterval {
  bool ok = false;  //!< every held fit converged
  double lower = kStudyNaN;
  double upper = kStudyNaN;
  bool lower_at_bound = false;  //!< the deviance stays below the level down to the box
  bool upper_at_bound = false;
  int fits = 0;  //!< held fits used
  bool bounded() const { return ok && !lower_at_bound && !upper_at_bound; }
};

//! The profile-likelihood interval of `parameter` around the fit `mle` (a converged fit of
//! `observations` with `options`, which must be the pH residual with the trivial loss).
//! Throws std::invalid_argument otherwise.
ProfileInterval ProfileLikelihoodInterval(std::span<const Observation> observations,
                                          const EstimatorOptions& options,
                                          const EstimationResult& mle,
                                          FitParameter parameter,
                                          const ProfileOptions& profile = {});

//! Whether the readings identify (Af, dGf), judged with the pH residual's likelihood.
struct Identifiability {
  //! The fit converged inside the box and both profile intervals are bounded by the data
  //! (neither reaches the box).
  bool identifiable = false;
  std::string reason;    //!< why not, in words; empty when identifiable
  EstimationResult fit;  //!< the pH-residual fit the assessment rests on
  //! cond(J'J) of the column-scaled Jacobian = (sigma_max / sigma_min)^2 [-]; with two
  //! parameters it carries the same information as the correlation: (1 + |rho|)/(1 - |rho|).
  double cond_jtj = kStudyNaN;
  double correlation = kStudyNaN;  //!< of Af and dGf, from the fit's covariance [-]
  ProfileInterval af, dgf;
};

//! Assesses `observations` (weights included) with the whitened pH residual of sd `ph_sd`.
//! `start` is the fallback start (the closed form is tried first).
Identifiability AssessIdentifiability(std::span<const Observation> observations,
                                      double ph_sd,
                                      const FictitiousAcid& start = {},
                                      const ProfileOptions& profile = {});

//! The map over midpoint and effluent pH positions.
struct IdentifiabilityOptions {
  TrueWastewater wastewater;
  //! AF, bc and Tb; BF and the split are solved for at each cell: BF = F(out), split =
  //! F(mid) / F(out), with F the base flow bringing the wastewater to a pH (BaseFlowForPh).
  OperatingPoint operating_point;
  std::vector<double> mid_ph;  //!< midpoint pH positions [-]
  std::vector<double> out_ph;  //!< effluent pH positions [-]
  std::vector<std::array<double, kNumPoints>> weight_sets = {{0.333333, 0.333333, 0.333333}};
  double ph_sd = kFilteredPhSd;     //!< the readings' sd [pH]
  double setpoint_ph = 7.0;         //!< for the base set point's SE [pH]
  double base_concentration = 0.1;  //!< the controller's bc in SSINV [mol/L]
  ProfileOptions profile;
};
std::optional<std::string> Validate(const IdentifiabilityOptions& o);

//! One cell of the map.
struct IdentifiabilityCell {
  double mid_ph = kStudyNaN;  //!< the position asked for [-]
  double out_ph = kStudyNaN;
  std::array<double, kNumPoints> weights{};
  bool reachable = false;          //!< a base flow and a split in [0, 1] reach both positions
  std::string unreachable;         //!< why not
  OperatingPoint operating_point;  //!< the solved BF and split
  EstimationData readings;         //!< the noise-free readings there
  Identifiability assessment;
  double se_af = kStudyNaN;      //!< [mol/L]
  double se_dgf = kStudyNaN;     //!< [cal/mol]
  double bf_sp_lpm = kStudyNaN;  //!< SSINV(setpoint) at the fit [L/min]
  double se_bf_sp = kStudyNaN;   //!< its SE by the gradient of SSINV [L/min]
  //! The base flow that brings the true effluent to the setpoint [L/min] (the same for every
  //! cell), and bf_sp_lpm minus it: the model's error when SSINV extrapolates from readings
  //! taken elsewhere on the curve to the setpoint. NaN when the setpoint is not reachable.
  double true_bf_lpm = kStudyNaN;
  double bf_sp_error_lpm = kStudyNaN;
};

//! Every cell, weight set by weight set, effluent position by effluent position, then
//! midpoint. Throws std::invalid_argument when the options are invalid.
std::vector<IdentifiabilityCell> IdentifiabilityMap(const IdentifiabilityOptions& options);

}  // namespace pmbc::estimation
