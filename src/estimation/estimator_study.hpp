// Studies of how well the fictitious acid's two parameters are identified from three
// readings: the true readings of a multicomponent wastewater, the estimators under study and
// the pH-meter noise. The Monte Carlo statistics are in estimator_monte_carlo.hpp, the refits
// along a recorded closed-loop run in estimator_replay.hpp. No file IO. [W89 5.1, 5.3, 6.2,
// 6.8; SPEC 2.1-2.3; docs/estimation.md section 10]
//
// The "truth" of a study is the noise-free fit: the wastewater is multicomponent (weak acid,
// strong acid, salt, dG) and the fictitious acid only a model of it, so each estimator form
// and weight set has its own noise-free answer (the fit to the noise-free pH at the three
// points). Bias, spread and coverage are measured against it. When the wastewater is one
// weak acid (no strong acid, no salt) the model is right and the noise-free fit is the acid.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "model/composition.hpp"
#include "model/influent.hpp"
#include "model/instruments.hpp"
#include "model/random.hpp"

namespace pmbc::estimation {

inline constexpr double kStudyNaN = std::numeric_limits<double>::quiet_NaN();

//! The true wastewater: the plant's chemistry (SPEC 1.1). Defaults: the thesis's base
//! wastewater (regulatory scenario, step scenario's first composition). [SPEC 1.5]
struct TrueWastewater {
  //! weak acid, strong acid, salt [mol/L]; `base` is ignored (the titrant is added by the flows)
  model::Composition composition = model::kBaseCaseComposition;
  double dg_cal_per_mol = model::kBaseCaseDgCalPerMol;  //!< weak acid's dG [cal/mol]
  double temperature_k = model::kBaseCaseTemperatureK;  //!< influent temperature [K]
};

//! Flows, split and titrant of a steady operating point. Defaults: the thesis's start
//! (AF 2 L/min, BF 1.11 L/min, 60/40, 0.1 M base at 298 K). [SPEC 1.2, 1.5]
struct OperatingPoint {
  double wastewater_flow_lpm = model::kBaseCaseFlowLpm;  //!< AF [L/min]
  double base_flow_lpm = 1.11;                           //!< BF [L/min]
  double split = 0.6;                                    //!< BF1 / BF [-]
  double base_concentration = 0.1;                       //!< bc [mol/L]
  double base_temperature_k = 298.0;                     //!< Tb [K]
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
  kInverted,  //!< Ceres, the thesis's inverted residual (StudyFitOptions::covariance)
  kPh,        //!< Ceres, the pH residual (StudyFitOptions::covariance)
};
//! The forms' names: the thesis estimator's, and the Ceres forms by their residual's.
inline constexpr NameTable<StudyForm> kStudyFormNames{
    {{StudyForm::kThesis, kThesisEstimatorName},
     {StudyForm::kInverted, kResidualNames.Name(ResidualKind::kInvertedEquilibrium)},
     {StudyForm::kPh, kResidualNames.Name(ResidualKind::kPh)}}};

//! thesis | inverted | ph; throws std::invalid_argument naming the choices.
inline StudyForm ParseStudyForm(const std::string& name) {
  return kStudyFormNames.Parse(name, "estimator form");
}
inline std::string ToString(StudyForm form) { return std::string(kStudyFormNames.Name(form)); }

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
  double ph_sd = kFilteredPhSd;     //!< sd of the readings fitted [pH] (the pH residual's scale)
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
  //! The Ceres forms' reported covariance: the library's default (the readings' sd
  //! propagated through each residual), z intervals; kResidualVariance gets t(1) (s^2 from three
  //! points; with fewer it has no degree of freedom and no covariance).
  CovarianceScaling covariance = EstimatorOptions{}.covariance_scaling;
};

//! The z and t quantiles of two-sided 95 % intervals: z for a known residual variance (the
//! propagated covariance, the delta method), t with 1 degree of freedom for s^2 from three
//! points (CovarianceScaling::kResidualVariance).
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

//! (Af, dGf, BF_sp) of a fit: the order of `reported` and `delta`.
inline Eigen::Vector3d FitValues(const StudyFit& f) { return {f.acid.af, f.acid.dgf, f.bf_sp_lpm}; }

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
inline constexpr NameTable<NoiseKind> kNoiseNames{
    {{NoiseKind::kRhinehart, "rhinehart"}, {NoiseKind::kBoxMuller, "box-muller"}}};
inline NoiseKind ParseNoiseKind(const std::string& name) {  //!< rhinehart | box-muller
  return kNoiseNames.Parse(name, "noise");
}
inline std::string ToString(NoiseKind kind) { return std::string(kNoiseNames.Name(kind)); }

//! Which readings the fits see.
enum class ReadingKind {
  //! The controller's: the 0.6/0.4 filter's stationary output, y = 0.6 n + 0.4 y over 40
  //! raw draws (0.4^40 < 1e-15), sd = meter sd 0.6 / sqrt(1 - 0.4^2) (0.0785584 for 0.12).
  //! The meters' lag is not emulated (steady state: the lag passes the true pH).
  kFiltered,
  kRaw,  //!< one raw draw per reading, sd = the meter sd
};
inline constexpr NameTable<ReadingKind> kReadingNames{
    {{ReadingKind::kFiltered, "filtered"}, {ReadingKind::kRaw, "raw"}}};
inline ReadingKind ParseReadingKind(const std::string& name) {  //!< filtered | raw
  return kReadingNames.Parse(name, "readings");
}
inline std::string ToString(ReadingKind kind) { return std::string(kReadingNames.Name(kind)); }

struct NoiseOptions {
  NoiseKind kind = NoiseKind::kRhinehart;
  ReadingKind readings = ReadingKind::kFiltered;
  double meter_sd = model::kPhMeterSd;  //!< raw pH-meter noise sd [pH] [SPEC 1.3]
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

}  // namespace pmbc::estimation
