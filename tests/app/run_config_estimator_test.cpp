// The estimator flags of `pmbc run`: parsing into SupervisorOptions, input errors (exit 2),
// and the summary's fit counts.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "cli_error.hpp"
#include "run_config.hpp"
#include "scenario/run_summary.hpp"

namespace pmbc::app {
namespace {

// A RunConfig with the given value flags, as CLI11 would fill it.
RunConfig Flags(std::initializer_list<std::pair<const char*, const char*>> flags) {
  RunConfig c;
  for (const auto& [flag, value] : flags) {
    c.flags.values[flag] = value;
    c.flags.given.insert(flag);
  }
  return c;
}

TEST(RunConfigEstimator, DefaultIsTheThesisEstimator) {
  const RunSetup s = MakeRunSetup(RunConfig{});
  EXPECT_EQ(s.options().controller.estimator_kind, control::EstimatorKind::kThesis);
}

TEST(RunConfigEstimator, CeresFlagsReachTheEstimatorOptions) {
  const RunConfig c = Flags({{"--estimator", "ceres"},
                             {"--residual", "ph"},
                             {"--loss", "cauchy"},
                             {"--loss-scale", "2.5"},
                             {"--ph-sd", "0.12"},
                             {"--ceres-start", "previous"},
                             {"--weights", "0.25,0.25,0.5"}});
  const RunSetup s = MakeRunSetup(c);
  const estimation::EstimatorOptions& e = s.options().controller.ceres;
  EXPECT_EQ(s.options().controller.estimator_kind, control::EstimatorKind::kCeres);
  EXPECT_EQ(e.residual, estimation::ResidualKind::kPh);
  EXPECT_EQ(e.loss, estimation::LossKind::kCauchy);
  EXPECT_EQ(e.loss_scale, 2.5);
  EXPECT_EQ(e.ph_sd, 0.12);
  EXPECT_EQ(e.start, estimation::StartKind::kGiven);
  EXPECT_EQ(e.weights[2], 0.5);
}

TEST(RunConfigEstimator, CeresDefaultsAreTheEstimatorOptionsDefaults) {
  const RunSetup s = MakeRunSetup(Flags({{"--estimator", "ceres"}}));
  const estimation::EstimatorOptions& e = s.options().controller.ceres;
  const estimation::EstimatorOptions d;
  EXPECT_EQ(e.residual, d.residual);
  EXPECT_EQ(e.loss, d.loss);
  EXPECT_EQ(e.loss_scale, d.loss_scale);
  EXPECT_EQ(e.ph_sd, d.ph_sd);
  EXPECT_EQ(e.start, d.start);
}

TEST(RunConfigEstimator, BadValuesAreInputErrors) {
  EXPECT_THROW(MakeRunSetup(Flags({{"--estimator", "kalman"}})), io::InputError);
  EXPECT_THROW(MakeRunSetup(Flags({{"--estimator", "ceres"}, {"--residual", "pH"}})),
               io::InputError);
  EXPECT_THROW(MakeRunSetup(Flags({{"--estimator", "ceres"}, {"--loss", "l1"}})), io::InputError);
  EXPECT_THROW(MakeRunSetup(Flags({{"--estimator", "ceres"}, {"--loss-scale", "0"}})),
               io::InputError);
  EXPECT_THROW(MakeRunSetup(Flags({{"--estimator", "ceres"}, {"--ph-sd", "-0.1"}})),
               io::InputError);
  EXPECT_THROW(MakeRunSetup(Flags({{"--estimator", "ceres"}, {"--ceres-start", "warm"}})),
               io::InputError);
}

TEST(RunConfigEstimator, CeresFlagsWithTheThesisEstimatorAreInputErrors) {
  EXPECT_THROW(MakeRunSetup(Flags({{"--residual", "ph"}})),
               io::InputError);  // estimator stays thesis
  EXPECT_THROW(MakeRunSetup(Flags({{"--ph-sd", "0.1"}})), io::InputError);
}

TEST(RunConfigEstimator, SummaryCountsFitsByOutcome) {
  const RunConfig c = Flags({{"--estimator", "ceres"}});
  const RunSetup s = MakeRunSetup(c);
  control::ClosedLoopSummary sum;
  sum.fits = {.converged = 7, .on_bound = 2, .rank_deficient = 1, .failed = 3, .kept_previous = 6};
  const nlohmann::ordered_json j = scenario::SummaryJson(c.scenario, s.scenario, sum);
  EXPECT_EQ(j["estimator"], "ceres");
  EXPECT_EQ(j["fits"]["total"], 13);
  EXPECT_EQ(j["fits"]["converged"], 7);
  EXPECT_EQ(j["fits"]["on_bound"], 2);
  EXPECT_EQ(j["fits"]["rank_deficient"], 1);
  EXPECT_EQ(j["fits"]["failed"], 3);
  EXPECT_EQ(j["fits"]["kept_previous"], 6);
  EXPECT_EQ(j["settings"]["estimator"]["kind"], "ceres");
  EXPECT_EQ(j["settings"]["estimator"]["residual"], "inverted");
}

int ExitCode(const std::string& args) {
  const std::string cmd = std::string(PMBC_EXE) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RunConfigEstimator, CommandLineInputErrorsExitWith2) {
  EXPECT_EQ(ExitCode("run --duration 2 --residual ph"), kExitUsage);
  EXPECT_EQ(ExitCode("run --duration 2 --estimator ceres --loss l1"), kExitUsage);
  EXPECT_EQ(ExitCode("run --duration 2 --estimator nope"), kExitUsage);
  EXPECT_EQ(ExitCode("run --duration 2 --estimator ceres --residual ph --loss huber"), kExitOk);
}

}  // namespace
}  // namespace pmbc::app
