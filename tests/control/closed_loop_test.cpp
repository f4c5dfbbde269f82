// The thesis program's closed loop, base case, step scenario: the story of section 6.2
// and the level of Table 6.4, over the thesis's seeds.
#include "control/closed_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "closed_loop_test_util.hpp"
#include "model/random.hpp"

namespace pmbc::control {
namespace {

using closed_loop_test::RegainedAt;
using closed_loop_test::RunTrace;
using closed_loop_test::Trace;

class StepStory : public ::testing::TestWithParam<std::int64_t> {};

TEST_P(StepStory, EffluentRisesAbove11After400sAndIsRegainedBefore600s) {
  const Trace t = RunTrace(GetParam());
  ASSERT_EQ(t.time.size(), 8999u);
  double peak = 0.0, peak_time = 0.0;
  for (std::size_t i = 0; i < t.time.size(); ++i) {
    if (t.time[i] >= 400.0 && t.time[i] <= 600.0 && t.ph_out[i] > peak) {
      peak = t.ph_out[i];
      peak_time = t.time[i];
    }
  }
  EXPECT_GT(peak, 11.0) << "seed " << GetParam();
  const auto back = RegainedAt(t, peak_time, 600.0);
  EXPECT_TRUE(back.has_value()) << "seed " << GetParam() << ": not back in 7 +- 0.5 before 600 s";
}

TEST_P(StepStory, EffluentFallsBelow5p2After1200sAndIsRegainedBefore1450s) {
  const Trace t = RunTrace(GetParam());
  double low = 14.0, low_time = 0.0;
  for (std::size_t i = 0; i < t.time.size(); ++i) {
    if (t.time[i] >= 1200.0 && t.time[i] <= 1450.0 && t.ph_out[i] < low) {
      low = t.ph_out[i];
      low_time = t.time[i];
    }
  }
  EXPECT_LT(low, 5.2) << "seed " << GetParam();
  const auto back = RegainedAt(t, low_time, 1450.0);
  EXPECT_TRUE(back.has_value()) << "seed " << GetParam() << ": not back in 7 +- 0.5 before 1450 s";
}

INSTANTIATE_TEST_SUITE_P(ThesisSeeds, StepStory, ::testing::Values(137, 747, 274, 3117));

TEST(ClosedLoop, MeanIaeOverTheThesisSeedsIsNearTable64) {
  constexpr double kTable64Mean = 586.1;  // [W89 Table 6.4] base case, no errors
  constexpr double kLevelTol = 0.25;      // level only: the thesis's random stream is unknown
  double sum = 0.0;
  for (std::int64_t seed : {137, 747, 274, 3117}) {
    const double iae = RunTrace(seed).summary.iae;
    std::cout << "seed " << seed << ": IAE " << iae << "\n";
    sum += iae;
  }
  const double mean = sum / 4.0;
  std::cout << "mean IAE " << mean << " (Table 6.4: 586.1)\n";
  EXPECT_NEAR(mean / kTable64Mean, 1.0, kLevelTol);
}

TEST(ClosedLoop, SameSeedGivesBitIdenticalRuns) {
  std::vector<std::uint64_t> a, b;
  for (auto* out : {&a, &b}) {
    model::QBasicRandom rng(747.0);
    RunClosedLoop({}, rng, [out](const PassRecord& r) {
      for (double v : {r.ph[0],
                       r.ph[1],
                       r.ph[2],
                       r.ph_measured[2],
                       r.base_flow_lpm,
                       r.split,
                       r.af_fict,
                       r.dg_fict,
                       r.iae,
                       r.sv}) {
        out->push_back(std::bit_cast<std::uint64_t>(v));
      }
    });
  }
  EXPECT_EQ(a, b);
}

TEST(ClosedLoop, ComputedSplitRunsToTheEndWithFiniteValues) {
  ClosedLoopOptions o;
  o.controller.split.mode = SplitMode::kComputed;
  for (std::int64_t seed : {137, 747, 274, 3117}) {
    model::QBasicRandom rng(static_cast<double>(seed));
    int rows = 0;
    bool finite = true;
    double split_min = 1.0, split_max = 0.0;
    const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
      ++rows;
      finite = finite && std::isfinite(r.ph[2]) && std::isfinite(r.split) &&
               std::isfinite(r.af_fict) && std::isfinite(r.base_flow_lpm);
      split_min = std::min(split_min, r.split);
      split_max = std::max(split_max, r.split);
    });
    std::cout << "computed split, seed " << seed << ": IAE " << s.iae << ", split " << split_min
              << " to " << split_max << "\n";
    EXPECT_EQ(rows, 8999);
    EXPECT_TRUE(finite) << "seed " << seed;
    EXPECT_GE(split_min, 0.6);  // the filtered split stays inside the clip [0.6, 0.8]
    EXPECT_LE(split_max, 0.8);
  }
}

TEST(ClosedLoop, FixedSplitStaysConstant) {
  ClosedLoopOptions o;
  o.controller.split.fixed = 0.75;
  model::QBasicRandom rng(747.0);
  bool constant = true;
  RunClosedLoop(o, rng, [&](const PassRecord& r) { constant = constant && r.split == 0.75; });
  EXPECT_TRUE(constant);
}

TEST(ClosedLoop, DurationGivesRoundOfDOverDtMinusOnePasses) {
  ClosedLoopOptions o;
  o.duration_s = 100.0;
  EXPECT_EQ(PassCount(o), 499);
  o.duration_s = 1800.0;
  EXPECT_EQ(PassCount(o), 8999);
  model::QBasicRandom rng(747.0);
  o.duration_s = 10.0;
  int rows = 0;
  double last_time = -1.0;
  RunClosedLoop(o, rng, [&](const PassRecord& r) {
    ++rows;
    last_time = r.time_s;
  });
  EXPECT_EQ(rows, 49);
  EXPECT_DOUBLE_EQ(last_time, 9.6);
}

TEST(ClosedLoop, ControlInstantsAreAtTimeAboveCtltime) {
  // time > ctltime with ctltime = 0, 1, 2, ...: instants at t = 0.2, 1.2, 2.2 ... s.
  ClosedLoopOptions o;
  o.duration_s = 5.0;
  model::QBasicRandom rng(747.0);
  std::vector<double> instants;
  RunClosedLoop(o, rng, [&](const PassRecord& r) {
    if (r.control_instant) instants.push_back(r.time_s);
  });
  ASSERT_EQ(instants.size(), 5u);
  for (std::size_t k = 0; k < instants.size(); ++k) {
    EXPECT_NEAR(instants[k], 0.2 + static_cast<double>(k), 1e-12);
  }
}

TEST(ClosedLoop, InvalidOptionsAreRejected) {
  ClosedLoopOptions o;
  o.controller.split.fixed = 1.5;
  model::QBasicRandom rng(747.0);
  EXPECT_THROW(RunClosedLoop(o, rng), std::invalid_argument);
  o = {};
  o.duration_s = 0.0;
  EXPECT_THROW(RunClosedLoop(o, rng), std::invalid_argument);
}

}  // namespace
}  // namespace pmbc::control

namespace pmbc::control {
namespace {

TEST(ClosedLoop, SummaryExtremesAndZeroSetpointTimeMatchThePasses) {
  ClosedLoopOptions o;
  o.plant.blender = true;
  o.instruments.ph_bias = {0.0, 0.0, 0.67};  // loses the step: Af < 0, the set point clipped to 0
  double max = -1.0, min = 15.0, bmax = -1.0, bmin = 15.0, af_min = 1.0, zero_s = 0.0;
  model::QBasicRandom rng(747.0);
  const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
    max = std::max(max, r.ph[2]);
    min = std::min(min, r.ph[2]);
    bmax = std::max(bmax, r.ph_blend);
    bmin = std::min(bmin, r.ph_blend);
    af_min = std::min(af_min, r.af_fict);
    if (r.base_flow_sp_lpm == 0.0) zero_s += o.plant.dt_s;
  });
  EXPECT_EQ(s.ph_out_max, max);
  EXPECT_EQ(s.ph_out_min, min);
  EXPECT_EQ(s.blend_ph_max, bmax);
  EXPECT_EQ(s.blend_ph_min, bmin);
  EXPECT_EQ(s.af_fict_min, af_min);
  EXPECT_LT(s.af_fict_min, 0.0);
  EXPECT_EQ(s.time_setpoint_zero_s, zero_s);
  EXPECT_GT(s.time_setpoint_zero_s, 0.0);
  EXPECT_LT(s.blend_ph_max, s.ph_out_max);  // the blender damps the excursion (W89 6.4)
  EXPECT_GT(s.blend_ph_min, s.ph_out_min);
}

TEST(ClosedLoop, WithoutABlenderItsExtremesAreNaN) {
  model::QBasicRandom rng(747.0);
  const ClosedLoopSummary s = RunClosedLoop(ClosedLoopOptions{}, rng);
  EXPECT_TRUE(std::isnan(s.blend_ph_max));
  EXPECT_TRUE(std::isnan(s.blend_ph_min));
  EXPECT_GT(s.ph_out_max, 11.0);  // W89 6.2: near 12.3 after the 400 s upset
  EXPECT_LT(s.ph_out_min, 5.2);   // near 4.5 after the 1200 s upset
}

// The bias's scope: with "control-law" the filtered readings AdaptPar fits carry no bias;
// with "readings" (the default) they carry 0.6 of it after the first pass's filter.
TEST(ClosedLoop, ControlLawBiasScopeLeavesTheFilteredReadingsUnbiased) {
  auto first_pass = [](double bias, model::PhBiasScope scope) {
    ClosedLoopOptions o;
    o.duration_s = 0.4;  // one pass
    o.instruments.ph_bias = {0.0, 0.0, bias};
    o.instruments.ph_bias_scope = scope;
    model::QBasicRandom rng(747.0);
    PassRecord first;
    RunClosedLoop(o, rng, [&first](const PassRecord& r) { first = r; });
    return first;
  };
  const PassRecord none = first_pass(0.0, model::PhBiasScope::kReadings);
  const PassRecord law = first_pass(0.67, model::PhBiasScope::kControlLaw);
  const PassRecord all = first_pass(0.67, model::PhBiasScope::kReadings);
  constexpr double kRoundTol = 1e-15;  // (x + b) - b rounds once
  EXPECT_NEAR(law.ph_filtered[2], none.ph_filtered[2], kRoundTol * 8.0);
  EXPECT_NEAR(all.ph_filtered[2] - none.ph_filtered[2], 0.6 * 0.67, 1e-12);
  EXPECT_EQ(law.ph_measured[2], all.ph_measured[2]);  // the control law reads the bias either way
  // A zero bias leaves every scope's run bit-identical.
  const PassRecord zero_law = first_pass(0.0, model::PhBiasScope::kControlLaw);
  EXPECT_EQ(zero_law.ph_filtered, none.ph_filtered);
}

}  // namespace
}  // namespace pmbc::control
