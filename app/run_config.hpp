// The settings of one closed-loop run as the command line gives them, and their checked
// translation into ClosedLoopOptions. Shared by `pmbc run` and later batch commands.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "control/closed_loop.hpp"
#include "model/random.hpp"

namespace pmbc::app {

//! Settings of a run as given (strings parsed in MakeRunSetup, with errors naming the flag).
struct RunConfig {
  //! A numeric setting not given (its default applies).
  static constexpr double kNotGiven = std::numeric_limits<double>::quiet_NaN();

  std::string scenario = "step";      //!< regulatory | step | ramp
  std::string engine = "thesis";      //!< thesis
  std::int64_t seed = 747;            //!< RANDOMIZE (747)
  std::string rng = "qbasic";         //!< qbasic | pcg64
  std::string split_mode = "fixed";   //!< fixed | computed
  double fixed_split = 0.6;           //!< [-]
  double initial_split = 0.75;        //!< computed split's start [-]
  std::string weights = "0.333333,0.333333,0.333333";
  double k2 = 0.014;                  //!< K2 intercept [1/s]; slope stays 0.002
  double setpoint = 7.0;              //!< [pH]
  double mid_target = 5.0;            //!< [pH]
  double duration_s = 1800.0;         //!< [s]
  std::string ramp_reading = "table"; //!< table | text | table-ocr
  bool ratio_between_instants = false;
  std::string ssinv_denominator = "listing";  //!< listing | correct
  double sv_threshold = static_cast<double>(0.175f);
  double split_filter = 0.6;
  std::string estimator = "thesis";    //!< thesis | ceres
  // Ceres estimator only ("" and NaN: not given, the default; an error with thesis):
  std::string residual;               //!< inverted (default) | ph
  std::string loss;                   //!< trivial (default) | huber | cauchy
  double loss_scale = kNotGiven;      //!< robust loss scale a, residual units (default 1)
  double ph_sd = kNotGiven;           //!< sd of the readings fitted [pH] (default 0.0785584)
  std::string ceres_start;            //!< closed-form (default) | previous
  std::string csv_path;
  std::string summary_path;
  bool timing = false;
};

//! The parsed run.
struct RunSetup {
  control::ClosedLoopOptions options;
  model::RandomKind rng = model::RandomKind::kQBasic;
};

//! Registers the run's flags (all but the output paths) on `sub`.
void AddRunConfigOptions(CLI::App& sub, RunConfig& cfg);

//! Checks every setting and builds the run; throws InputError naming the flag.
RunSetup MakeRunSetup(const RunConfig& cfg);

//! The JSON summary: measures, counters and every setting (no wall-clock time).
nlohmann::ordered_json SummaryJson(const RunConfig& cfg,
                                   const RunSetup& setup,
                                   const control::ClosedLoopSummary& s);

}  // namespace pmbc::app
