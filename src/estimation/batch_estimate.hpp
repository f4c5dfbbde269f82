// The batch regression of `pmbc estimate`: groups of logged readings (a point log's rows or a
// run CSV's passes), one fit of a group with the thesis's AdaptPar or Ceres, and its verdict
// (estimate, not identifiable, no estimate) with standard errors and profile intervals. No
// file IO. [docs/cli.md, docs/estimation.md]
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "estimation/estimator_ceres.hpp"
#include "estimation/fictitious_acid.hpp"
#include "estimation/identifiability.hpp"

namespace pmbc::estimation {

inline constexpr double kBatchNaN = std::numeric_limits<double>::quiet_NaN();

// One reading and where it came from.
struct LoggedReading {
  int line = 0;
  double time_s = kBatchNaN;
  Observation obs;
};

// A set of readings fitted together.
struct ReadingGroup {
  std::vector<LoggedReading> readings;
  // A run CSV row alone: the controller's data, its model before and after the pass.
  std::optional<EstimationData> run_data;
  FictitiousAcid start;
  std::optional<FictitiousAcid> controller_after;
};

//! How the groups are fitted.
struct BatchFitOptions {
  bool thesis = false;                       //!< AdaptPar (a run CSV's passes only), else Ceres
  EstimatorOptions ceres;                    //!< the Ceres fit (weights and ph_sd included)
  std::array<double, kNumPoints> weights{};  //!< AdaptPar's weights of in, mid, out
  double ph_sd = 0.0;                        //!< the readings' sd [pH]: the identifiability verdict
};

// One fit and its verdict.
struct BatchOutcome {
  double from_s = kBatchNaN, to_s = kBatchNaN;
  int readings = 0;
  std::string result;      // estimate | not_identifiable | no_estimate
  std::string fit_status;  // the estimator's status
  FictitiousAcid acid;
  double af_se = kBatchNaN, dgf_se = kBatchNaN, corr = kBatchNaN, cost = kBatchNaN,
         temperature_k = kBatchNaN;
  int iterations = 0;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Constant(kBatchNaN);
  Identifiability id;
  std::optional<FictitiousAcid> controller;
  std::string reason;
  double base_max = 0.0;
};

//! Fits one group: the identifiability verdict (pH residual, profile likelihood), then
//! AdaptPar (a run CSV's pass, from the controller's model before it) or Ceres.
BatchOutcome FitGroup(const ReadingGroup& g, const BatchFitOptions& s);

}  // namespace pmbc::estimation
