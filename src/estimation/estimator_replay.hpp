// The replay study: refits of the instants of a recorded closed-loop run where the estimator
// ran, against the noise-free fit at each instant, and their summary. No file IO.
// [docs/estimation.md section 10]
#pragma once

#include <array>
#include <vector>

#include "estimation/estimator_monte_carlo.hpp"

namespace pmbc::estimation {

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

//! The fits of every instant with every config (fits[i][c]: instant i, config c), and per
//! config how many of the controller fits reproduce the run's model (ReplayInstant::after)
//! exactly.
struct ReplayFits {
  std::vector<std::vector<ReplayFit>> fits;
  std::vector<int> matches;
};
ReplayFits FitReplay(const std::vector<ReplayInstant>& instants,
                     const std::vector<StudyConfig>& configs,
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
