// Numerical faults and physical-domain violations in a closed loop: a run that fails ends with
// ClosedLoopFailure (the passes before it, the plant's time and state); the violations the
// listing clips (or lets through) are counted in the summary, pass by pass, never silent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/random.hpp"
#include "model/water.hpp"

namespace pmbc::control {
namespace {

struct Trace {
  ClosedLoopSummary summary;
  std::vector<PassRecord> passes;
};

Trace RunTrace(const ClosedLoopOptions& o, int seed = 747) {
  model::QBasicRandom rng(static_cast<double>(seed));
  Trace t;
  t.summary = RunClosedLoop(o, rng, [&](const PassRecord& r) { t.passes.push_back(r); });
  return t;
}

// The failure a run must end with, and the records of the passes before it.
struct FailedTrace {
  model::EngineFailureInfo info;
  ClosedLoopSummary summary;
  std::vector<PassRecord> passes;
};

FailedTrace RunToFailure(const ClosedLoopOptions& o, int seed = 747) {
  model::QBasicRandom rng(static_cast<double>(seed));
  FailedTrace t;
  try {
    (void)RunClosedLoop(o, rng, [&](const PassRecord& r) { t.passes.push_back(r); });
    ADD_FAILURE() << "the run did not fail";
  } catch (const ClosedLoopFailure& e) {
    t.info = e.info();
    t.summary = e.summary();
  }
  return t;
}

int CountIf(const std::vector<PassRecord>& v, bool (*pred)(const PassRecord&)) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), pred));
}

TEST(ClosedLoopFaults, TheThesisNewtonsCapEndsTheRunWithThePassesBeforeIt) {
  ClosedLoopOptions o;
  // 21 passes are enough until 286 s of seed 747 and not at that pass (24 suffice throughout).
  o.engine_options.thesis_newton.max_passes = 21;
  const FailedTrace t = RunToFailure(o);
  EXPECT_EQ(t.info.flag_name, model::kFailNewtonCap);
  EXPECT_EQ(t.info.call, "ThesisSpeciation");
  EXPECT_EQ(t.info.sample, 1429);
  EXPECT_NEAR(t.info.time_s, 286.0, 1e-9);
  EXPECT_EQ(t.summary.passes, 1429);
  EXPECT_EQ(static_cast<int>(t.passes.size()), t.summary.passes);
  EXPECT_EQ(t.summary.engine.not_converged, 1);                 // counted, and the run ends at it
  EXPECT_EQ(t.summary.fits.Total(), t.summary.adaptpar_calls);  // the partial totals are kept
  EXPECT_GT(t.summary.adaptpar_calls, 0);
  // The passes before it are those of the run with the default cap, bit for bit.
  const Trace full = RunTrace(ClosedLoopOptions{});
  for (std::size_t i = 0; i < t.passes.size(); ++i) ASSERT_EQ(t.passes[i].ph, full.passes[i].ph);
  EXPECT_EQ(full.summary.engine.not_converged, 0);
}

TEST(ClosedLoopFaults, ASetPointThatIsNotFiniteEndsTheRun) {
  // exp(-dGf / RT) overflows for dGf = -1e6 cal/mol: SSINV's Ka 10^p / (Ka 10^p + 1) is
  // inf / inf at the first control instant (t = 0.2 s, pass 1).
  ClosedLoopOptions o;
  o.controller.initial_acid.dgf = -1e6;
  const FailedTrace t = RunToFailure(o);
  EXPECT_EQ(t.info.flag_name, model::kFailNonFiniteSetpoint);
  EXPECT_EQ(t.info.call, "Sprvsr");
  EXPECT_EQ(t.info.engine, "thesis");
  EXPECT_EQ(t.info.sample, 1);
  EXPECT_NEAR(t.info.time_s, 0.4, 1e-12);
  EXPECT_EQ(t.summary.passes, 1);
  EXPECT_EQ(t.passes.size(), 1u);
  EXPECT_TRUE(std::isfinite(t.info.ph[2]));  // the plant's pass completed
  EXPECT_NE(t.info.message.find("dGf -1e+06 cal/mol"), std::string::npos) << t.info.message;
}

TEST(ClosedLoopFaults, AFlowDrivenBelowZeroByItsDriftIsClippedAtZeroAndCounted) {
  // A 0.05 L/min wastewater flow with a drift 400 times the thesis's: seed 137 takes it below
  // zero within 20 s (before the clip, the exact engine refused the negative flow).
  ClosedLoopOptions o;
  o.engine = model::EngineKind::kExact;
  o.influent.flow_lpm = 0.05;
  o.disturbances.b2_flow = 0.1;
  o.duration_s = 300.0;
  const Trace t = RunTrace(o, 137);
  EXPECT_EQ(t.summary.passes, PassCount(o));
  EXPECT_GT(t.summary.influent_flow_clips, 0);
  EXPECT_EQ(t.summary.influent_flow_clips,
            CountIf(t.passes, [](const PassRecord& r) { return r.influent.flow_lpm == 0.0; }));
  EXPECT_EQ(CountIf(t.passes, [](const PassRecord& r) { return r.influent.flow_lpm < 0.0; }), 0);
  EXPECT_EQ(RunTrace(ClosedLoopOptions{}).summary.influent_flow_clips, 0);
}

TEST(ClosedLoopFaults, AWastewaterFlowReadingDrivenToZeroByABiasIsCountedAndTheSetPointClipped) {
  ClosedLoopOptions o;
  o.instruments.af_bias_lpm = -2.5;  // the meter reads about -0.5 L/min
  o.duration_s = 300.0;
  const Trace t = RunTrace(o);
  EXPECT_EQ(t.summary.passes, PassCount(o));
  EXPECT_GT(t.summary.wastewater_flow_readings_nonpositive, 0);
  EXPECT_EQ(
      t.summary.wastewater_flow_readings_nonpositive,
      CountIf(t.passes, [](const PassRecord& r) { return !(r.wastewater_flow_filt_lpm > 0.0); }));
  // SSINV's base flow, proportional to the reading, is negative: clipped to 0, as the listing.
  EXPECT_GT(t.summary.setpoint_clips, 0);
  EXPECT_EQ(CountIf(t.passes, [](const PassRecord& r) { return r.base_flow_sp_lpm < 0.0; }), 0);
  EXPECT_EQ(RunTrace(ClosedLoopOptions{}).summary.wastewater_flow_readings_nonpositive, 0);
}

TEST(ClosedLoopFaults, TheRatioActionClipsTheSetPointBetweenInstantsToo) {
  // With the meter reading near zero, ratio = BF_sp / AF changes sign between instants: the text's
  // ratio action asked the valve for a negative base flow (which the plant now refuses).
  ClosedLoopOptions o;
  o.instruments.af_bias_lpm = -2.0;
  o.controller.ratio_between_instants = true;
  o.duration_s = 300.0;
  const Trace t = RunTrace(o);
  EXPECT_EQ(t.summary.passes, PassCount(o));
  EXPECT_EQ(CountIf(t.passes, [](const PassRecord& r) { return r.base_flow_sp_lpm < 0.0; }), 0);
  EXPECT_EQ(CountIf(t.passes, [](const PassRecord& r) { return r.base_flow_1_lpm < 0.0; }), 0);
  EXPECT_GT(
      CountIf(t.passes,
              [](const PassRecord& r) { return !r.control_instant && r.base_flow_sp_lpm == 0.0; }),
      0);
  EXPECT_GT(t.summary.setpoint_clips,
            CountIf(t.passes, [](const PassRecord& r) { return r.control_instant; }) / 100);
}

TEST(ClosedLoopFaults, ANegativeBaseEstimateFromABaseFlowMeterBiasIsCounted) {
  ClosedLoopOptions o;
  o.instruments.bf_bias_lpm = -0.5;  // reads a negative base flow once the valve closes
  o.duration_s = 300.0;
  const Trace t = RunTrace(o);
  EXPECT_EQ(t.summary.passes, PassCount(o));
  EXPECT_GT(t.summary.base_estimates_negative, 0);
  EXPECT_EQ(t.summary.base_estimates_negative, CountIf(t.passes, [](const PassRecord& r) {
              return r.e_mid_est < 0.0 || r.e_out_est < 0.0;
            }));
  EXPECT_EQ(RunTrace(ClosedLoopOptions{}).summary.base_estimates_negative, 0);
}

TEST(ClosedLoopFaults, PhReadingsOutsideZeroToFourteenFromABiasAreCountedAndTheTargetClipped) {
  ClosedLoopOptions o;
  o.instruments.ph_bias = {0.0, 0.0, -7.5};  // the effluent reads below 0 near pH 7
  o.duration_s = 300.0;
  const Trace low = RunTrace(o);
  EXPECT_EQ(low.summary.passes, PassCount(o));
  EXPECT_GT(low.summary.readings_ph_outside_0_14, 0);
  EXPECT_EQ(low.summary.readings_ph_outside_0_14, CountIf(low.passes, [](const PassRecord& r) {
              return std::any_of(r.ph_measured.begin(), r.ph_measured.end(), [](double p) {
                return !(p >= 0.0 && p <= 14.0);
              });
            }));
  o.instruments.ph_bias = {0.0, 0.0, 7.5};  // reads above 7.5: GMC asks for pH_ss < 0
  const Trace high = RunTrace(o);
  EXPECT_GT(high.summary.target_clips, 0);
  EXPECT_EQ(high.summary.target_clips, CountIf(high.passes, [](const PassRecord& r) {
              return r.control_instant && (r.ph_ss_target == 0.0 || r.ph_ss_target == 14.0);
            }));
  const Trace base = RunTrace(ClosedLoopOptions{});
  EXPECT_EQ(base.summary.readings_ph_outside_0_14, 0);
  EXPECT_EQ(base.summary.target_clips, 0);
}

TEST(ClosedLoopFaults, TemperaturesOutsideKwsFitAreExtrapolatedAndCounted) {
  for (model::EngineKind engine : {model::EngineKind::kThesis, model::EngineKind::kExact}) {
    SCOPED_TRACE(model::ToString(engine));
    ClosedLoopOptions o;
    o.engine = engine;
    o.influent.temperature_k = 338.0;  // the mixers follow it above 333 K
    o.duration_s = 300.0;
    const Trace t = RunTrace(o);
    EXPECT_EQ(t.summary.passes, PassCount(o));
    EXPECT_GT(t.summary.samples_temperature_outside_fit, 0);
    EXPECT_EQ(t.summary.samples_temperature_outside_fit, CountIf(t.passes, [](const PassRecord& r) {
                return !model::InsideWaterFitRange(r.influent.temperature_k) ||
                       !model::InsideWaterFitRange(r.t_mid_k) ||
                       !model::InsideWaterFitRange(r.t_out_k);
              }));
    EXPECT_TRUE(std::all_of(t.passes.begin(), t.passes.end(), [](const PassRecord& r) {
      return std::isfinite(r.ph[2]);
    }));
  }
}

TEST(ClosedLoopFaults, ACeresFitThatFailsIsCountedAndThePreviousModelKept) {
  // One Ceres iteration from the model in force, with no tolerance to stop on, cannot converge:
  // the fit fails (NO_CONVERGENCE), and the controller keeps its (Af, dGf), as the thesis's
  // controller runs on its model between fits. An outcome to count, not a run failure.
  ClosedLoopOptions o;
  o.controller.estimator_kind = EstimatorKind::kCeres;
  o.controller.ceres.start = estimation::StartKind::kGiven;
  o.controller.ceres.max_iterations = 1;
  o.controller.ceres.function_tolerance = 0.0;
  o.controller.ceres.gradient_tolerance = 0.0;
  o.controller.ceres.parameter_tolerance = 0.0;
  o.duration_s = 600.0;
  const Trace t = RunTrace(o);
  EXPECT_EQ(t.summary.passes, PassCount(o));
  const FitCounts& f = t.summary.fits;
  EXPECT_GT(f.failed, 0);
  EXPECT_EQ(f.kept_previous, f.failed + f.on_bound + f.rank_deficient);
  // A pass whose fit was not used leaves the model as the pass before had it.
  int kept = 0;
  for (std::size_t i = 1; i < t.passes.size(); ++i) {
    if (t.passes[i].adapted && t.passes[i].af_fict == t.passes[i - 1].af_fict &&
        t.passes[i].dg_fict == t.passes[i - 1].dg_fict) {
      ++kept;
    }
  }
  EXPECT_GE(kept, f.failed);
}

}  // namespace
}  // namespace pmbc::control
