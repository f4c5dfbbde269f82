// The Monte Carlo study of the estimators at one wastewater and operating point: sample
// statistics with their Monte Carlo standard errors, coverage proportions, and the study's
// options and results. No file IO. [W89 6.8; docs/estimation.md section 10]
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "estimation/estimator_study.hpp"

namespace pmbc::estimation {

//! The accuracy of an estimator over Monte Carlo replicates: its estimates against a
//! reference, with Monte Carlo standard errors (Morris, White and Crowther 2019, Table 6).
//! Not a sample description with a t interval: that is batch::SampleStats (batch/stats.hpp),
//! the one such type of the project, which this layer (below batch) cannot use.
//!   bias = mean - ref,            MCSE = sd / sqrt(n)
//!   sd (n - 1),                   MCSE = sqrt(Var(s^2)) / (2 s),
//!                                 Var(s^2) = (m4 - s^4 (n - 3)/(n - 1)) / n (any kurtosis)
//!   RMSE = sqrt(mean (x - ref)^2), MCSE = MCSE(MSE) / (2 RMSE),
//!                                 MCSE(MSE) = sqrt(sum ((x - ref)^2 - MSE)^2 / (n (n - 1)))
struct EstimatorAccuracy {
  int n = 0;
  double reference = kStudyNaN;
  double mean = kStudyNaN;
  double bias = kStudyNaN, bias_mcse = kStudyNaN;
  double sd = kStudyNaN, sd_mcse = kStudyNaN;
  double rmse = kStudyNaN, rmse_mcse = kStudyNaN;
};
EstimatorAccuracy Summarize(std::span<const double> estimates, double reference);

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
  EstimatorAccuracy stats;             //!< over the usable fits, against the noise-free fit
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

}  // namespace pmbc::estimation
