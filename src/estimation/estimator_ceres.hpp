// The fictitious acid (Af, dGf) by weighted least squares with Ceres: both parameters at
// once, with bounds, a closed-form start, optional robust losses and the covariance of the
// estimates. The thesis's procedure (AdaptPar, estimator_thesis.hpp) stays as the baseline;
// both take the same data. [W89 5.1, App. F; SPEC 2.3; docs/estimation.md]
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "common/name_table.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "model/instruments.hpp"

namespace pmbc::estimation {

//! The inputs of either estimator: the three filtered readings, CalBase's base estimates,
//! the temperatures and the flows (the same struct AdaptPar reads).
using EstimationData = ThesisEstimatorData;

//! The Ceres estimator's name wherever an estimator is chosen (control::kEstimatorNames); the
//! estimator study names its Ceres forms by their residual (kResidualNames, kStudyFormNames).
inline constexpr std::string_view kCeresEstimatorName = "ceres";

//! Which residual is minimised.
enum class ResidualKind {
  //! The thesis's inverted equilibrium exp(dGf/RT) - (Af_i - C_i - e_i)/(h_i (C_i + e_i)),
  //! whose sum of weighted squares is Appendix F's S. [W89 App. F, Eq. (i)]
  kInvertedEquilibrium,
  //! Model pH minus reading, over the readings' sd: the likelihood under the meter noise.
  kPh,
};
inline constexpr NameTable<ResidualKind> kResidualNames{
    {{ResidualKind::kInvertedEquilibrium, "inverted"}, {ResidualKind::kPh, "ph"}}};

//! Loss applied to each point's squared residual s = r_i^2 (ceres::LossFunction).
enum class LossKind {
  kTrivial,  //!< rho(s) = s: least squares
  kHuber,    //!< rho(s) = s for s <= a^2, else 2 a sqrt(s) - a^2 (a = loss_scale)
  kCauchy,   //!< rho(s) = a^2 log(1 + s / a^2)
};
inline constexpr NameTable<LossKind> kLossNames{
    {{LossKind::kTrivial, "trivial"}, {LossKind::kHuber, "huber"}, {LossKind::kCauchy, "cauchy"}}};

//! How the covariance of (Af, dGf) is formed. B = (J'J)^-1 (Ceres Covariance, DENSE_SVD, on
//! the loss-corrected Jacobian J of the weighted residuals r_i in (log10 Af, pKa_f)).
enum class CovarianceScaling {
  //! B as is: the covariance when the weighted residuals are whitened (unit variance), which
  //! the pH residual is when ph_sd is the readings' sd and the weights are equal.
  kRaw,
  //! s^2 B with s^2 = 2 cost / (m - 2) over the m points with positive weight: the usual
  //! least-squares estimate when the residuals' variance is unknown and equal. With three
  //! points s^2 has one degree of freedom.
  kResidualVariance,
  //! The default: the readings' sd (ph_sd) propagated through the residual chosen,
  //! B J' V J B with V = diag(v_i), v_i = (dr_i/dpH_i)^2 ph_sd^2 (sqrt(w_i) included): w_i for
  //! the pH residual; w_i (ln10 (10^pH_i - Af_i h_i (2 h_i + e_i) / (h_i (C_i + e_i))^2) ph_sd)^2
  //! for the inverted. The first-order (delta-method) covariance of the estimates for any
  //! weights; equal to kRaw for the pH residual with equal weights.
  kPropagated,
  //! The robust (sandwich, HC0) covariance B J' diag(r_i^2) J B: valid when the residuals'
  //! variances are unknown and unequal, with many readings (a batch fit). With three
  //! readings and two parameters (one degree of freedom) it is far too small.
  kSandwich,
};
inline constexpr NameTable<CovarianceScaling> kCovarianceScalingNames{
    {{CovarianceScaling::kRaw, "raw"},
     {CovarianceScaling::kResidualVariance, "residual-variance"},
     {CovarianceScaling::kPropagated, "propagated"},
     {CovarianceScaling::kSandwich, "sandwich"}}};

//! Where the minimiser starts.
enum class StartKind {
  //! The inverted residual's exact minimiser (a 2x2 weighted linear least squares in Af and
  //! exp(dGf/RT)) mapped into the bounds; the given start when that system is singular.
  kClosedForm,
  //! The given start (the controller's current model), mapped into the bounds.
  kGiven,
};
//! "previous": the given start is the model in force (the scenario key and `pmbc estimate`).
inline constexpr NameTable<StartKind> kStartNames{
    {{StartKind::kClosedForm, "closed-form"}, {StartKind::kGiven, "previous"}}};

//! Box on the parameters, in their natural units; applied to log10 Af and pKa_f.
struct ParameterBounds {
  double af_min = 1e-6;    //!< [mol/L]; > 0 (the parameter is log10 Af)
  double af_max = 1.0;     //!< [mol/L]
  double dgf_min = 0.0;    //!< [cal/mol]; 0 is AdaptPar's clamp exp(dGf/RT) >= 1
  double dgf_max = 2.0e4;  //!< [cal/mol]; pKa_f 14.7 at 298 K
};

//! sd of the filtered pH readings [pH]: the meters' noise sd (kPhMeterSd, 0.12) through the
//! 0.6/0.4 filter, 0.12 * 0.6 / sqrt(1 - 0.4^2) = 0.0785584 to 6 digits. [SPEC 1.3, 1.7]
inline constexpr double kFilteredPhSd = 0.0785584;
// kFilteredPhSd^2 (1 - 0.4^2) / 0.6^2 = kPhMeterSd^2, to the 6 digits written (1e-6).
static_assert(kFilteredPhSd * kFilteredPhSd * (1.0 - 0.4 * 0.4) >
                      (1.0 - 2e-6) * 0.6 * 0.6 * model::kPhMeterSd * model::kPhMeterSd &&
                  kFilteredPhSd * kFilteredPhSd * (1.0 - 0.4 * 0.4) <
                      (1.0 + 2e-6) * 0.6 * 0.6 * model::kPhMeterSd * model::kPhMeterSd,
              "kFilteredPhSd is kPhMeterSd through the 0.6/0.4 filter");

//! Settings of the Ceres estimator.
struct EstimatorOptions {
  ResidualKind residual = ResidualKind::kInvertedEquilibrium;
  LossKind loss = LossKind::kTrivial;
  //! a of the robust loss, in the residual's units: sd of the readings for kPh, L/mol
  //! (the units of exp(dGf/RT)) for kInvertedEquilibrium.
  double loss_scale = 1.0;
  //! Relative weights of influent, midpoint, effluent. Normalised to mean 1 (w_i' =
  //! 3 w_i / sum w) and applied as sqrt(w_i') r_i, so equal weights whiten the pH residual.
  std::array<double, kNumPoints> weights = {1.0, 1.0, 1.0};
  ParameterBounds bounds;
  //! sd of the readings fitted [pH]: the filtered readings' (AdaptPar's readings are filtered).
  double ph_sd = kFilteredPhSd;
  StartKind start = StartKind::kClosedForm;
  CovarianceScaling covariance_scaling = CovarianceScaling::kPropagated;
  //! Ceres Covariance (DENSE_SVD) at the solution. The rank test runs either way. The
  //! controller sets it false (control::SupervisorOptions): it uses no covariance.
  bool compute_covariance = true;
  int max_iterations = 50;             //!< Solver::Options::max_num_iterations
  double function_tolerance = 1e-12;   //!< |dcost| / cost [-]
  double gradient_tolerance = 1e-12;   //!< max-norm of the projected gradient [cost units]
  double parameter_tolerance = 1e-12;  //!< |dx| / (|x| + tol) [-]
  //! A parameter within this of a bound is on it [log10 Af or pKa units] (Ceres projects
  //! trial points onto the box, so an active bound is met exactly).
  double bound_tolerance = 1e-9;
  //! Rank test, DENSE_SVD's criterion made scale-free: the fit is rank-deficient when
  //! sigma_min / sigma_max of the Jacobian with unit-norm columns is below sqrt of this.
  //! (On the unscaled J, Ceres's own test flags well-determined fits whose columns differ
  //! by 1e8, e.g. an effluent at pH 12; so Ceres Covariance gets a floor instead.)
  double min_reciprocal_condition_number = 1e-14;
};

//! nullopt when valid, else what is wrong (the setting, its value and unit, the range).
std::optional<std::string> Validate(const EstimatorOptions& o);

//! How a fit ended. The controller uses only kConverged fits.
enum class EstimationStatus {
  kConverged,      //!< Ceres converged inside the box and J has full rank
  kOnBound,        //!< Ceres converged with a parameter on a bound (see ActiveBounds)
  kRankDeficient,  //!< J at the solution is rank-deficient: (Af, dGf) not identifiable
  kFailed,         //!< no convergence, evaluation failure, or invalid data
};
inline constexpr NameTable<EstimationStatus> kEstimationStatusNames{
    {{EstimationStatus::kConverged, "converged"},
     {EstimationStatus::kOnBound, "on_bound"},
     {EstimationStatus::kRankDeficient, "rank_deficient"},
     {EstimationStatus::kFailed, "failed"}}};

//! Which bounds are active at the solution.
struct ActiveBounds {
  bool af_lower = false;
  bool af_upper = false;
  bool dgf_lower = false;
  bool dgf_upper = false;
  bool Any() const { return af_lower || af_upper || dgf_lower || dgf_upper; }
};

//! The covariance of (Af [mol/L], dGf [cal/mol]) and what it rests on.
struct CovarianceResult {
  bool computed = false;  //!< false when rank-deficient or not scalable
  bool rank_deficient = false;
  //! sigma_min / sigma_max of the Jacobian in (log10 Af, pKa_f), columns scaled to unit
  //! norm [-]; 0 with fewer than two points
  double singular_value_ratio = 0.0;
  //! s^2 used by kResidualVariance (1 for the other scalings) [-]
  double residual_variance = 1.0;
  //! [[var Af, cov], [cov, var dGf]] in [(mol/L)^2, mol/L cal/mol, (cal/mol)^2]; NaN if none
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double af_standard_error = std::numeric_limits<double>::quiet_NaN();   //!< [mol/L]
  double dgf_standard_error = std::numeric_limits<double>::quiet_NaN();  //!< [cal/mol]
};

//! What a fit did.
struct [[nodiscard]] EstimationResult {
  EstimationStatus status = EstimationStatus::kFailed;
  //! Where Ceres ended (the start when the data were invalid); use only when kConverged.
  FictitiousAcid acid;
  ActiveBounds bounds;
  CovarianceResult covariance;
  FictitiousAcid start;            //!< the start actually used (inside the box)
  bool closed_form_start = false;  //!< the start came from the 2x2 linear least squares
  double temperature_k = 298.0;    //!< the fit's one temperature (T_in + T_out)/2 [K]
  double initial_cost = 0.0;       //!< Ceres cost 0.5 sum rho(r_i^2) at the start
  double cost = 0.0;               //!< at the end
  int iterations = 0;              //!< Ceres iterations (successful and not)
  int points = 0;                  //!< points with positive weight
  std::string termination;         //!< Ceres's TerminationType, or "not run"
  std::string message;             //!< what happened, in words
  bool usable() const { return status == EstimationStatus::kConverged; }
};

//! The inverted residual's unconstrained minimiser (Af [mol/L], exp(dGf/RT) [L/mol]).
struct LinearStart {
  double af = 0.0;
  double exgrt = 0.0;
};

//! With one temperature the inverted residual r_i = E - b_i Af + 10^pH_i is linear in
//! (Af, E = exp(dGf/RT)): the weighted 2x2 linear least squares [W89 App. F, Eq. (i)]
//!   min_{Af, E} sum_i w_i (E - b_i Af + 10^pH_i)^2
//! solved by SVD on scaled columns. nullopt when it is singular or the data are invalid.
std::optional<LinearStart> ClosedFormStart(const EstimationData& data,
                                           const std::array<double, kNumPoints>& weights);

//! Fits (Af, dGf) to `data`. `given_start` is used by StartKind::kGiven and when the closed
//! form is singular. Never throws on bad data (kFailed); throws std::invalid_argument when
//! the options are invalid. Quiet and deterministic (one thread, logging SILENT).
EstimationResult Estimate(const EstimationData& data,
                          const EstimatorOptions& options,
                          const FictitiousAcid& given_start = {});

//! One reading of a batch fit (EstimateObservations): any number of them, each with its own
//! dilution, temperature and weight. [W89 Eq. 3.4.11]
struct Observation {
  double ph = 7.0;               //!< the reading pH_i [-]
  double base = 0.0;             //!< base concentration e_i at the reading [mol/L]
  double dilution = 1.0;         //!< Af_i / Af, in (0, 1] [-]
  double temperature_k = 298.0;  //!< T_i: Kw(T_i) and Ka_f = exp(-dGf / (R T_i)) [K]
  double weight = 1.0;           //!< relative weight w_i >= 0 (normalised to mean 1) [-]
};

//! The controller's three readings as observations: dilution from the flows (DilutedAf),
//! one temperature (T_in + T_out)/2 for all three, the given weights.
std::array<Observation, kNumPoints> Observations(const EstimationData& data,
                                                 const std::array<double, kNumPoints>& weights);

//! Fits (Af, dGf) to any number of readings (batch regression). The parameter is pKa_f at
//! the reference temperature T_ref = the midrange of the readings' temperatures (reported
//! as `temperature_k`); each reading has Ka_f = exp(-dGf / (R T_i)). Weights are those of
//! the observations (options.weights is not used), normalised as w_i' = n w_i / sum w. With
//! the three observations of Observations(data, options.weights) this is Estimate(data),
//! bit for bit. With readings at several temperatures the closed-form start is approximate
//! (E^(T_ref/T_i) taken as E) and the inverted residual needs iterations. Throws
//! std::invalid_argument on invalid options, no readings, or invalid weights.
EstimationResult EstimateObservations(std::span<const Observation> observations,
                                      const EstimatorOptions& options,
                                      const FictitiousAcid& given_start = {});

//! Which parameter FitWithHeldParameter holds.
enum class FitParameter { kAf, kDgf };

//! A fit with one parameter held (a point of a profile likelihood).
struct HeldFit {
  bool ok = false;  //!< Ceres converged (the other parameter may sit on its bound)
  FictitiousAcid acid;
  double cost = std::numeric_limits<double>::quiet_NaN();  //!< 0.5 sum rho(r_i^2) [-]
};

//! Minimises the cost over the other parameter with `held` fixed at its value in `start`
//! (which must lie inside the bounds); the other starts from `start`. For profile
//! likelihoods: with the whitened pH residual, 2 (cost - cost at the full fit) is the
//! profile deviance. Throws std::invalid_argument as EstimateObservations.
HeldFit FitWithHeldParameter(std::span<const Observation> observations,
                             const EstimatorOptions& options,
                             FitParameter held,
                             const FictitiousAcid& start);

//! The covariance of (Af, dGf) at `acid` for `data` (the part of Estimate after the solve,
//! for benchmarks and diagnostics). Throws std::invalid_argument on invalid options.
CovarianceResult EstimateCovariance(const EstimationData& data,
                                    const EstimatorOptions& options,
                                    const FictitiousAcid& acid);

//! Parsers for the command line (throw std::invalid_argument naming the choices).
inline ResidualKind ParseResidualKind(const std::string& name) {  //!< inverted | ph
  return kResidualNames.Parse(name, "residual");
}
inline LossKind ParseLossKind(const std::string& name) {  //!< trivial | huber | cauchy
  return kLossNames.Parse(name, "loss");
}
//! raw | residual-variance | propagated | sandwich
inline CovarianceScaling ParseCovarianceScaling(const std::string& name) {
  return kCovarianceScalingNames.Parse(name, "covariance scaling");
}
inline std::string ToString(ResidualKind kind) { return std::string(kResidualNames.Name(kind)); }
inline std::string ToString(LossKind kind) { return std::string(kLossNames.Name(kind)); }
inline std::string ToString(CovarianceScaling scaling) {
  return std::string(kCovarianceScalingNames.Name(scaling));
}
inline std::string ToString(EstimationStatus status) {
  return std::string(kEstimationStatusNames.Name(status));
}
std::string ToString(const ActiveBounds& bounds);  //!< e.g. "dgf_lower", "none"

}  // namespace pmbc::estimation
