// The closed loop on the ida engine (the plant as one DAE in SUNDIALS IDA): the same
// instruments, controller and random draws as the other engines. Compared by summary
// measures only (a trigger flipped by one unit in the last place sends two closed loops
// apart; pointwise comparisons are in tests/model/ida_engine_test.cpp, on replayed inputs).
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

TEST(IdaClosedLoop, StepScenarioRunsToTheEndOverTheThesisSeedsLikeTheExactEngine) {
  // A sanity range per seed (a lost loop gives several thousand) and the mean within 1e-3
  // relative of the exact engine's (was a quarter before issue 21). The ida engine replays the
  // exact one to 6.6e-4 pH at its default rtol (ida_engine_test), so the runs agree closely.
  constexpr double kIaeMin = 200.0, kIaeMax = 1500.0;  // [pH s]
  constexpr double kLevelTol = 1e-3;  // they agree to about 3e-5 (docs/engines.md 5.6)
  double ida = 0.0, exact = 0.0;
  for (std::int64_t seed : {747, 137, 274, 3117}) {
    const ClosedLoopSummary s = RunSummary(seed, model::EngineKind::kIda);
    const ClosedLoopSummary e = RunSummary(seed, model::EngineKind::kExact);
    std::cout << "ida engine, step, seed " << seed << ": IAE " << s.iae << " (exact " << e.iae
              << "), " << s.parameterization_episodes << " episodes, " << s.engine.ida_steps
              << " IDA steps\n";
    EXPECT_EQ(s.passes, 8999);
    EXPECT_EQ(s.engine.steps, 8999);
    EXPECT_EQ(s.engine.ida_restarts, 8999);
    EXPECT_EQ(s.engine.not_converged, 0);
    EXPECT_GE(s.iae, kIaeMin);
    EXPECT_LE(s.iae, kIaeMax);
    EXPECT_GT(s.plant_time_s, 0.0);
    ida += s.iae / 4.0;
    exact += e.iae / 4.0;
  }
  EXPECT_NEAR(ida / exact, 1.0, kLevelTol);
}

TEST(IdaClosedLoop, EveryScenarioRunsToTheEnd) {
  struct Case {
    std::string name;
    ClosedLoopOptions options;
  };
  ClosedLoopOptions regulatory, ramp, blender, computed, pi, setpoint5;
  regulatory.influent = model::RegulatorySchedule();
  ramp.influent = model::RampSchedule();
  blender.plant.blender = true;
  computed.controller.split.mode = SplitMode::kComputed;
  pi.controller_kind = ControllerKind::kPi;
  setpoint5.controller.setpoint_ph = 5.0;
  setpoint5.pi.setpoint_ph = 5.0;
  for (const Case& c : {Case{"regulatory", regulatory},
                        Case{"ramp", ramp},
                        Case{"step + blender", blender},
                        Case{"step, computed split", computed},
                        Case{"step, PI", pi},
                        Case{"step, set point 5", setpoint5}}) {
    const ClosedLoopSummary s = RunSummary(747, model::EngineKind::kIda, c.options);
    std::cout << "ida engine, " << c.name << ", seed 747: IAE " << s.iae << "\n";
    EXPECT_EQ(s.passes, 8999) << c.name;
    EXPECT_TRUE(std::isfinite(s.iae)) << c.name;
    EXPECT_TRUE(std::isfinite(s.iae_true)) << c.name;
    if (c.options.plant.blender) {
      EXPECT_TRUE(std::isfinite(s.blend_iae_true)) << c.name;
    }
  }
}

TEST(IdaClosedLoop, AnEngineFailureReportsThePassesBeforeIt) {
  // The test hook fails the residual from t = 2.1 s: passes 0-9 complete (the observer saw
  // each), pass 10 (2.0-2.2 s) fails.
  ClosedLoopOptions o;
  o.engine = model::EngineKind::kIda;
  o.engine_options.ida.fail_at_s = 2.1;
  model::QBasicRandom rng(747.0);
  int observed = 0;
  try {
    RunClosedLoop(o, rng, [&observed](const PassRecord&) { ++observed; });
    FAIL() << "the closed loop did not fail";
  } catch (const ClosedLoopFailure& f) {
    EXPECT_EQ(observed, 10);
    EXPECT_EQ(f.summary().passes, 10);
    EXPECT_EQ(f.summary().engine.steps, 10);
    EXPECT_EQ(f.info().sample, 10);
    EXPECT_EQ(f.info().flag_name, "IDA_RES_FAIL");
    EXPECT_GE(f.info().time_s, 2.0);
    EXPECT_LT(f.info().time_s, 2.2);
  }
}

TEST(IdaClosedLoop, IdaOptionsAreRejectedForTheOtherEngines) {
  ClosedLoopOptions o;
  o.engine = model::EngineKind::kExact;
  o.engine_options.ida.rtol = 1e-6;
  EXPECT_NE(Validate(o), std::nullopt);
  o.engine = model::EngineKind::kIda;
  EXPECT_EQ(Validate(o), std::nullopt);
  o.engine_options.ida.max_order = 0;
  EXPECT_NE(Validate(o), std::nullopt);
}

}  // namespace
}  // namespace pmbc::control
