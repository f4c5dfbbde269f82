// Studies of how well the fictitious acid's two parameters are identified from three
// readings: the true readings of a multicomponent wastewater, the estimators under study,
// the pH-meter noise, Monte Carlo statistics with their Monte Carlo standard errors, and the
// refits along a recorded closed-loop run. No file IO. [W89 5.1, 5.3, 6.2, 6.8;
// SPEC 2.1-2.3; docs/estimation.md section 10]
//
// The "truth" of a study is the noise-free fit: the wastewater is multicomponent (weak acid,
// strong acid, salt, dG) and the fictitious acid only a model of it, so each estimator form
// and weight set has its own noise-free answer (the fit to the noise-free pH at the three
// points). Bias, spread and coverage are measured against it. When the wastewater is one
// weak acid (no strong acid, no salt) the model is right and the noise-free fit is the acid.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "model/composition.hpp"
#include "model/random.hpp"

namespace pmbc::estimation {

inline constexpr double kStudyNaN = std::numeric_limits<double>::quiet_NaN();

//! The true wastewater: the plant's chemistry (SPEC 1.1). Defaults: the thesis's base
//! wastewater (regulatory scenario, step scenario's first composition). [SPEC 1.5]
struct TrueWastewater {
  //! weak acid, strong acid, salt [mol/L]; `base` is ignored (the titrant is added by the flows)
  model::Composition composition{.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005};
  double dg_cal_per_mol = 5000.0;  //!< weak acid's dG [cal/mol]
  double temperature_k = 298.0;    //!< influent temperature [K]
};

//! Flows, split and titrant of a steady operating point. Defaults: the thesis's start
//! (AF 2 L/min, BF 1.11 L/min, 60/40, 0.1 M base at 298 K). [SPEC 1.2, 1.5]
struct OperatingPoint {
  double wastewater_flow_lpm = 2.0;   //!< AF [L/min]
  double base_flow_lpm = 1.11;        //!< BF [L/min]
  double split = 0.6;                 //!< BF1 / BF [-]
  double base_concentration = 0.1;    //!< bc [mol/L]
  double base_temperature_k = 298.0;  //!< Tb [K]
};

//! nullopt when valid, else what is wrong (the setting, its value and unit, the range).
std::optional<std::string> Validate(const TrueWastewater& w);
std::optional<std::string> Validate(const OperatingPoint& op);

//! The true pH [-] of the wastewater with base flow `base_flow_lpm` [L/min] mixed in, at
//! steady state: the composition diluted by AF / (AF + F), base bc F / (AF + F), the
//! temperature of the mix (AF T + F Tb) / (AF + F) (no heat of reaction). [SPEC 1.1, 1.2]
//! Mixer 1 is this with F = split BF, mixer 2 with F = BF.
double MixedPh(const TrueWastewater& w, const OperatingPoint& op, double base_flow_lpm);

//! The base flow F [L/min] with MixedPh(F) = ph, by bisection (MixedPh rises with F);
//! nullopt when pH is not reachable (below the influent's, or above the titrant's limit).
std::optional<double> BaseFlowForPh(const TrueWastewater& w, const OperatingPoint& op, double ph);

//! What the controller would read at steady state without noise: the true pH at the three
//! points, the steady-state base e_2 = bc BF1/(AF + BF1), e_3 = bc BF/(AF + BF), the true
//! flows and split, and the influent and effluent temperatures.
EstimationData TrueReadings(const TrueWastewater& w, const OperatingPoint& op);

//! The estimator forms under study.
enum class StudyForm {
  kThesis,    //!< AdaptPar as printed (estimator_thesis.hpp)
  kInverted,  //!< Ceres, the thesis's inverted residual; covariance scaled by s^2 (1 dof)
  kPh,        //!< Ceres, the pH residual; raw covariance (whitened by the readings' sd)
};
StudyForm ParseStudyForm(const std::string& name);  //!< thesis | inverted | ph
std::string ToString(StudyForm form);

//! One estimator under study: a form and the weights of influent, midpoint, effluent.
struct StudyConfig {
  StudyForm form = StudyForm::kPh;
  std::array<double, kNumPoints> weights = {0.333333, 0.333333, 0.333333};
};

//! "0.25/0.25/0.5": a weight set as the study's flags and CSVs write it.
std::string WeightsLabel(const std::array<double, kNumPoints>& weights);

//! The thesis's three forms times its three weight sets (0.33/0.33/0.33 as the listing's
//! 0.333333, 0.25/0.25/0.5, 0.1/0.4/0.5). [W89 6.8, Table 6.6]
std::vector<StudyConfig> ThesisStudyConfigs();

//! Settings shared by every fit of a study.
struct StudyFitOptions {
  double ph_sd = 0.0785584;         //!< sd of the readings fitted [pH] (the pH residual's scale)
  double setpoint_ph = 7.0;         //!< SSINV's target for the base set point [pH]
  double base_concentration = 0.1;  //!< the controller's bc in SSINV [mol/L]
  //! Also the delta-method covariance: the fit differentiated numerically with respect to
  //! the three readings (central differences), times the readings' sd squared. Six more
  //! fits; valid for every form and weight set.
  bool delta_method = true;
  //! Step of the central differences [pH]: 1e-3, well below the readings' sd (the fit is
  //! linear on that scale) and well above AdaptPar's convergence noise (its |dAf| < 1e-12
  //! moves dGf by up to 0.3 cal/mol with the effluent near pH 12, section 9).
  double delta_step_ph = 1e-3;
};

//! The z and t quantiles of two-sided 95 % intervals: z for a known residual variance (the
//! pH residual's raw covariance, the delta method), t with 1 degree of freedom for the
//! inverted residual's s^2 from three points.
inline constexpr double kZ95 = 1.959963984540054;
inline constexpr double kT95OneDof = 12.706204736174705;
//! chi^2 quantiles at 0.95 with 1 and 2 degrees of freedom (profile deviance, ellipses).
inline constexpr double kChiSquare95OneDof = 3.841458820694124;
inline constexpr double kChiSquare95TwoDof = 5.991464547107979;
//! 2 F(0.95; 2, 1) = 2 * 199.5: the joint region of two parameters with s^2 of 1 dof.
inline constexpr double kJoint95OneDof = 399.0;

//! One fit of a study, with the base set point SSINV derives from it.
struct StudyFit {
  EstimationStatus status = EstimationStatus::kFailed;
  //! The controller would use it: Ceres kConverged; AdaptPar any finite result with Af > 0,
  //! as the listing uses it whatever happened (status kFailed when it did not converge in
  //! its 75 iterations, kOnBound when exp(dGf/RT) was clamped to 1).
  bool usable = false;
  FictitiousAcid acid;
  double bf_sp_lpm = kStudyNaN;  //!< SSINV(setpoint) at the fit, unclipped [L/min]
  //! The estimator's own covariance of (Af, dGf, BF_sp) (BF_sp by the gradient of SSINV);
  //! none for AdaptPar. Intervals use `reported_quantile`.
  bool has_reported = false;
  Eigen::Matrix3d reported = Eigen::Matrix3d::Constant(kStudyNaN);
  double reported_quantile = kZ95;
  //! The delta-method covariance of (Af, dGf, BF_sp); z intervals.
  bool has_delta = false;
  Eigen::Matrix3d delta = Eigen::Matrix3d::Constant(kStudyNaN);
  //! sigma_min / sigma_max of the pH residual's column-scaled Jacobian (Ceres forms) [-]
  double singular_value_ratio = kStudyNaN;
};

//! Fits `data` with `config`. AdaptPar and the Ceres fallback start from `start` (the
//! controller's current model). Throws std::invalid_argument on invalid weights.
StudyFit FitForStudy(const EstimationData& data,
                     const StudyConfig& config,
                     const StudyFitOptions& options,
                     const FictitiousAcid& start);

//! The base set point SSINV(setpoint) [L/min] at `acid` for `data` (AF and T_out), and
//! its gradient with respect to (Af, dGf). [W89 5.2; PMBC.BAS SSINV, listing denominator]
struct SetPoint {
  double bf_lpm = kStudyNaN;
  Eigen::Vector2d gradient = Eigen::Vector2d::Constant(kStudyNaN);
};
SetPoint SetPointAt(const FictitiousAcid& acid,
                    const EstimationData& data,
                    const StudyFitOptions& options);

//! How the pH-meter noise is drawn.
enum class NoiseKind {
  kRhinehart,  //!< the thesis's formula over a uniform [W89 App. C]: sd 0.99875 sd,
               //!< kurtosis 2.967, bounded at +-3.33 sd
  kBoxMuller,  //!< exactly Gaussian (both values of each pair used)
};
NoiseKind ParseNoiseKind(const std::string& name);  //!< rhinehart | box-muller
std::string ToString(NoiseKind kind);

//! Which readings the fits see.
enum class ReadingKind {
  //! The controller's: the 0.6/0.4 filter's stationary output, y = 0.6 n + 0.4 y over 40
  //! raw draws (0.4^40 < 1e-15), sd = meter sd 0.6 / sqrt(1 - 0.4^2) (0.0785584 for 0.12).
  //! The meters' lag is not emulated (steady state: the lag passes the true pH).
  kFiltered,
  kRaw,  //!< one raw draw per reading, sd = the meter sd
};
ReadingKind ParseReadingKind(const std::string& name);  //!< filtered | raw
std::string ToString(ReadingKind kind);

struct NoiseOptions {
  NoiseKind kind = NoiseKind::kRhinehart;
  ReadingKind readings = ReadingKind::kFiltered;
  double meter_sd = 0.12;  //!< raw pH-meter noise sd [pH] [SPEC 1.3]
};
std::optional<std::string> Validate(const NoiseOptions& o);

//! The nominal sd of the readings [pH]: meter sd, times 0.6 / sqrt(0.84) when filtered.
double ReadingSd(const NoiseOptions& o);

//! Draws reading errors [pH] from a stream the caller owns.
class ReadingNoise {
 public:
  ReadingNoise(const NoiseOptions& options, model::RandomStream& rng);
  double Next();

 private:
  double Raw();
  NoiseOptions o_;
  model::RandomStream& rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

//! Statistics of a sample of estimates against a reference, with Monte Carlo standard
//! errors (Morris, White and Crowther 2019, Table 6):
//!   bias = mean - ref,            MCSE = sd / sqrt(n)
//!   sd (n - 1),                   MCSE = sqrt(Var(s^2)) / (2 s),
//!                                 Var(s^2) = (m4 - s^4 (n - 3)/(n - 1)) / n (any kurtosis)
//!   RMSE = sqrt(mean (x - ref)^2), MCSE = MCSE(MSE) / (2 RMSE),
//!                                 MCSE(MSE) = sqrt(sum ((x - ref)^2 - MSE)^2 / (n (n - 1)))
struct SampleStats {
  int n = 0;
  double reference = kStudyNaN;
  double mean = kStudyNaN;
  double bias = kStudyNaN, bias_mcse = kStudyNaN;
  double sd = kStudyNaN, sd_mcse = kStudyNaN;
  double rmse = kStudyNaN, rmse_mcse = kStudyNaN;
};
SampleStats Summarize(std::span<const double> estimates, double reference);

//! A proportion (coverage) with its MCSE sqrt(p (1 - p) / n).
struct Proportion {
  int n = 0;
  int hits = 0;
  double p = kStudyNaN;
  double mcse = kStudyNaN;
};
Proportion MakeProportion(int hits, int n);

//! The Monte Carlo study at one wastewater and operating point.
struct MonteCarloOptions {
  TrueWastewater wastewater;
  OperatingPoint operating_point;
  NoiseOptions noise;
  std::vector<StudyConfig> configs = ThesisStudyConfigs();
  int replicates = 2000;
  //! Replicate k draws from Pcg64Random(seed, stream k): reproducible, and the first k
  //! replicates do not depend on how many there are. All configs see the same readings
  //! (common random numbers).
  std::uint64_t seed = 1;
  StudyFitOptions fit;  //!< fit.ph_sd is set to ReadingSd(noise) unless fit_sd_override
  std::optional<double> fit_sd_override;
  //! AdaptPar's start for the noise-free fit (the listing's afic, gfic); the noisy fits of
  //! every form start from that form's noise-free fit.
  FictitiousAcid initial_acid;
};
std::optional<std::string> Validate(const MonteCarloOptions& o);

//! One quantity (Af, dGf or BF_sp) of one config.
struct QuantityStudy {
  SampleStats stats;                   //!< over the usable fits, against the noise-free fit
  Proportion coverage_reported;        //!< 95 % intervals from the estimator's covariance
  Proportion coverage_delta;           //!< 95 % intervals from the delta method
  double rms_se_reported = kStudyNaN;  //!< sqrt(mean SE^2) of the reported SE
  double rms_se_delta = kStudyNaN;
};

struct ConfigStudy {
  StudyConfig config;
  StudyFit reference;  //!< the noise-free fit
  int fits = 0, converged = 0, on_bound = 0, rank_deficient = 0, failed = 0, used = 0;
  QuantityStudy af, dgf, bf_sp;
  Proportion joint_reported;  //!< (Af, dGf) inside the 95 % ellipse of the reported covariance
  Proportion joint_delta;
};

//! One replicate's fit, for a per-fit CSV.
struct ReplicateFit {
  int replicate = 0;
  std::size_t config = 0;               //!< index into MonteCarloOptions::configs
  std::array<double, kNumPoints> ph{};  //!< the noisy readings
  StudyFit fit;
};

struct MonteCarloResult {
  EstimationData truth;           //!< the noise-free readings
  double reading_sd = kStudyNaN;  //!< sd of the readings drawn [pH]
  double fit_sd = kStudyNaN;      //!< the pH residual's sd [pH]
  //! The base flow [L/min] that brings the true effluent to the setpoint at the given split
  //! (what a perfect model's SSINV would give); NaN when not reachable.
  double true_bf_for_setpoint = kStudyNaN;
  std::vector<ConfigStudy> configs;
};

//! Runs the study; `observer` (optional) sees every replicate's fit. Throws
//! std::invalid_argument when the options are invalid.
MonteCarloResult RunMonteCarlo(const MonteCarloOptions& options,
                               const std::function<void(const ReplicateFit&)>& observer = {});

//! One instant of a recorded closed-loop run where the estimator ran (adapted = 1).
struct ReplayInstant {
  double time_s = 0.0;
  EstimationData controller;  //!< the filtered readings, CalBase's e, filtered flows, split
  EstimationData true_ph;     //!< the true pH with the controller's e and flows
  EstimationData true_flows;  //!< the filtered readings with the steady-state e of the true flows
  EstimationData noise_free;  //!< the true pH with the steady-state e of the true flows
  FictitiousAcid previous;    //!< the controller's model before the fit
  FictitiousAcid after;       //!< the controller's model after it (the run CSV's)
};

//! noise_free readings of an instant: true pH [-] at the three points, and the base e_2 =
//! bc split BF/(AF + split BF), e_3 = bc BF/(AF + BF) of the true flows at steady state
//! (mixer residence times 0.34-0.45 s: about two passes), the true flows and split.
EstimationData NoiseFreeReadings(const std::array<double, kNumPoints>& true_ph,
                                 double wastewater_flow_lpm,
                                 double base_flow_lpm,
                                 double split,
                                 double base_concentration,
                                 double influent_temperature_k,
                                 double effluent_temperature_k);

//! The four fits of one instant with one config.
struct ReplayFit {
  StudyFit controller, true_ph, true_flows, noise_free;
};
ReplayFit FitReplayInstant(const ReplayInstant& instant,
                           const StudyConfig& config,
                           const StudyFitOptions& options);

//! The replay's summary for one config: the controller's fit (filtered readings) against the
//! noise-free fit, and the part of the difference the pH readings alone explain.
struct ReplaySummary {
  StudyConfig config;
  int instants = 0;
  int both_usable = 0;          //!< controller's and noise-free fits both usable
  int controller_unusable = 0;  //!< the controller's fit not usable, the noise-free one usable
  int noise_free_unusable = 0;  //!< the noise-free fit not usable
  //! Over instants where both are usable: rms and max of the differences, controller minus
  //! noise-free, of log(Af) [-], dGf [cal/mol], BF_sp [L/min]; and with the true pH only.
  double rms_dlog_af = kStudyNaN, max_dlog_af = kStudyNaN;
  double rms_ddgf = kStudyNaN, max_ddgf = kStudyNaN;
  double rms_dbf = kStudyNaN, max_dbf = kStudyNaN;
  double rms_dbf_true_ph = kStudyNaN;     //!< true pH + the controller's e and flows
  double rms_dbf_true_flows = kStudyNaN;  //!< filtered pH + the true flows' e and flows
  //! The same rms of dBF_sp split by how far the filtered readings are out of step with
  //! the true pH: max_i |pH_filt,i - pH_true,i| <= or > `out_of_step_ph`.
  int in_step = 0, out_of_step = 0;
  double rms_dbf_in_step = kStudyNaN, rms_dbf_out_of_step = kStudyNaN;
  //! The noise-free (Af, dGf) inside the controller fit's 95 % reported interval (Ceres forms)
  Proportion covered_af, covered_dgf;
};

//! Summaries per config from the fits of every instant (fits[i][c]: instant i, config c).
std::vector<ReplaySummary> SummarizeReplay(const std::vector<StudyConfig>& configs,
                                           const std::vector<ReplayInstant>& instants,
                                           const std::vector<std::vector<ReplayFit>>& fits,
                                           double out_of_step_ph);

//! max_i |pH_filt,i - pH_true,i| of an instant [pH].
double OutOfStep(const ReplayInstant& instant);

}  // namespace pmbc::estimation
