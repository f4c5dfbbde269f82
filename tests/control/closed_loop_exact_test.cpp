// The closed loop on the exact engine: the same instruments, controller and random draws as
// the thesis engine, only the mixers differ. Engines are compared here by summary measures
// only: in a closed loop one unit in the last place can flip a trigger and send two runs
// apart, so pointwise comparisons belong to replayed inputs (tests/model/replay_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>

#include "closed_loop_test_util.hpp"
#include "control/closed_loop.hpp"
#include "model/influent.hpp"
#include "model/random.hpp"

namespace pmbc::control {
namespace {

using closed_loop_test::RunSummary;

class ExactStep : public ::testing::TestWithParam<std::int64_t> {};

TEST_P(ExactStep, RunsToTheEndWithASaneIaeAndEveryPhSolveConverged) {
  // A sanity range, not a figure: the thesis engine gives 426-664 over these seeds; a
  // lost loop (pH pinned far from 7 for most of 1600 s) would give several thousand.
  constexpr double kIaeMin = 200.0, kIaeMax = 1500.0;  // [pH s]
  // Warm-started safeguarded Newton: about 3.5 iterations per solve in the step scenario.
  constexpr double kMaxIterationsPerSolve = 6.0;
  const ClosedLoopSummary s = RunSummary(GetParam(), model::EngineKind::kExact);
  std::cout << "exact engine, step, seed " << GetParam() << ": IAE " << s.iae << ", true IAE "
            << s.iae_true << ", " << s.parameterization_episodes << " episodes\n";
  EXPECT_EQ(s.passes, 8999);
  EXPECT_EQ(s.engine.steps, 8999);
  EXPECT_GE(s.iae, kIaeMin);
  EXPECT_LE(s.iae, kIaeMax);
  EXPECT_EQ(s.engine.not_converged, 0);
  EXPECT_EQ(s.engine.newton_iterations, 0);  // the thesis Newton is not used
  EXPECT_LE(static_cast<double>(s.engine.speciation_iterations) / (3.0 * 8999.0),
            kMaxIterationsPerSolve);
}

INSTANTIATE_TEST_SUITE_P(ThesisSeeds, ExactStep, ::testing::Values(747, 137, 274, 3117));

TEST(ExactClosedLoop, MeanIaeOverTheThesisSeedsIsWithinAQuarterOfTheThesisEngines) {
  // Summary measure across engines: the mean over the four seeds (thesis 545.7, exact
  // 570.5 when written). The same level rule as Table 6.4's test.
  constexpr double kLevelTol = 0.25;
  double thesis = 0.0, exact = 0.0;
  for (std::int64_t seed : {747, 137, 274, 3117}) {
    thesis += RunSummary(seed, model::EngineKind::kThesis).iae / 4.0;
    exact += RunSummary(seed, model::EngineKind::kExact).iae / 4.0;
  }
  std::cout << "mean IAE: thesis " << thesis << ", exact " << exact << "\n";
  EXPECT_NEAR(exact / thesis, 1.0, kLevelTol);
}

TEST(ExactClosedLoop, EveryScenarioRunsToTheEnd) {
  struct Case {
    std::string name;
    ClosedLoopOptions options;
  };
  ClosedLoopOptions regulatory, ramp, blender, computed;
  regulatory.influent = model::RegulatorySchedule();
  ramp.influent = model::RampSchedule();
  blender.plant.blender = true;
  computed.controller.split.mode = SplitMode::kComputed;
  for (const Case& c : {Case{"regulatory", regulatory},
                        Case{"ramp", ramp},
                        Case{"step + blender", blender},
                        Case{"step, computed split", computed}}) {
    const ClosedLoopSummary s = RunSummary(747, model::EngineKind::kExact, c.options);
    std::cout << "exact engine, " << c.name << ", seed 747: IAE " << s.iae << "\n";
    EXPECT_EQ(s.passes, 8999) << c.name;
    EXPECT_TRUE(std::isfinite(s.iae)) << c.name;
    EXPECT_EQ(s.engine.not_converged, 0) << c.name;
    if (c.options.plant.blender) {
      EXPECT_TRUE(std::isfinite(s.blend_iae_true)) << c.name;
    }
  }
}

TEST(ExactClosedLoop, ThesisEngineRunIsUnchangedByTheExactEnginesArrival) {
  // The thesis engine's step run, seed 747, as before issue 5 (IAE printed 593.3).
  const ClosedLoopSummary s = RunSummary(747, model::EngineKind::kThesis);
  EXPECT_NEAR(s.iae, 593.3, 0.05);
}

}  // namespace
}  // namespace pmbc::control
