// Open-loop replay: recorded closed-loop inputs through an engine give back the run's pH
// when the engine is the run's; different engines are compared pointwise on these
// identical inputs.
#include "model/replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/random.hpp"

namespace pmbc::model {
namespace {

struct Recording {
  std::vector<MixerInputs> inputs;
  std::vector<std::array<double, 3>> ph;
  std::vector<double> ph_blend;
};

Recording Record(std::int64_t seed, EngineKind engine, bool blender = false) {
  control::ClosedLoopOptions o;
  o.engine = engine;
  o.plant.blender = blender;
  QBasicRandom rng(static_cast<double>(seed));
  Recording r;
  control::RunClosedLoop(o, rng, [&r](const control::PassRecord& p) {
    r.inputs.push_back(control::MixerInputsOf(p));
    r.ph.push_back(p.ph);
    r.ph_blend.push_back(p.ph_blend);
  });
  return r;
}

double MaxPhDiff(const Recording& rec, const ReplayResult& r) {
  double worst = 0.0;
  for (std::size_t i = 0; i < rec.ph.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(rec.ph[i][k] - r.passes[i].values.ph[k]));
    }
  }
  return worst;
}

// Issue 5: replay through the exact engine of an exact closed loop gives back its pH to
// 1e-12. It is bit for bit in fact (same engine, same initial state, same doubles).
constexpr double kRoundTripPhTol = 1e-12;

TEST(Replay, ExactClosedLoopReplayedThroughTheExactEngineGivesBackItsPh) {
  for (std::int64_t seed : {747, 137, 274, 3117}) {
    const Recording rec = Record(seed, EngineKind::kExact);
    const ReplayResult r = Replay(rec.inputs, EngineKind::kExact, PlantParams{});
    ASSERT_EQ(r.passes.size(), rec.inputs.size());
    EXPECT_LE(MaxPhDiff(rec, r), kRoundTripPhTol) << "seed " << seed;
  }
}

TEST(Replay, ExactClosedLoopWithABlenderReplaysItsBlenderPhToo) {
  const Recording rec = Record(747, EngineKind::kExact, /*blender=*/true);
  PlantParams p;
  p.blender = true;
  const ReplayResult r = Replay(rec.inputs, EngineKind::kExact, p);
  EXPECT_LE(MaxPhDiff(rec, r), kRoundTripPhTol);
  double worst = 0.0;
  for (std::size_t i = 0; i < rec.ph_blend.size(); ++i) {
    worst = std::max(worst, std::abs(rec.ph_blend[i] - r.passes[i].values.ph_blend));
  }
  EXPECT_LE(worst, kRoundTripPhTol);
}

TEST(Replay, ThesisClosedLoopReplayedThroughTheThesisEngineIsBitIdentical) {
  const Recording rec = Record(747, EngineKind::kThesis);
  const ReplayResult r = Replay(rec.inputs, EngineKind::kThesis, PlantParams{});
  EXPECT_EQ(MaxPhDiff(rec, r), 0.0);
}

TEST(Replay, ReturnsOnePassPerInputWithTheEnginesStateAfterIt) {
  const Recording rec = Record(747, EngineKind::kThesis);
  const std::vector<MixerInputs> first(rec.inputs.begin(), rec.inputs.begin() + 10);
  const std::unique_ptr<PlantEngine> engine = MakeEngine(EngineKind::kExact, PlantParams{});
  const ReplayResult r = Replay(first, *engine);
  ASSERT_EQ(r.passes.size(), 10u);
  EXPECT_EQ(r.stats.steps, 10);
  EXPECT_EQ(r.passes.back().state.mixers[1].composition.base,
            engine->state().mixers[1].composition.base);
  EXPECT_NE(r.passes[0].state.mixers[1].composition.base,
            r.passes[9].state.mixers[1].composition.base);
  EXPECT_TRUE(Replay({}, *engine).passes.empty());
}

TEST(Replay, ThesisAndExactEnginesDifferPointwiseOnIdenticalInputsByTheEulerError) {
  // On the same inputs (the exact engine's step run, seed 747) the engines differ by the
  // Euler error of the mixers: at the effluent a median 0.006 pH and a 99th percentile
  // 0.13 pH when written, but 3.5 pH for a moment after the 400 s upset, where the
  // titration curve is steepest (docs/engines.md). Bounds with room on both sides:
  constexpr double kMedianMin = 1e-3, kMedianMax = 0.05;  // [pH]
  constexpr double kP99Max = 0.5;                         // [pH]
  // The influent has no mixer: only the solvers differ. The thesis Newton stops when
  // |ddelta| <= 1e-14, and delta is 1e-12 at pH 2.4, so x is left 1e-8 short (2.4e-8 pH).
  constexpr double kInfluentMax = 1e-7;  // [pH]
  const Recording rec = Record(747, EngineKind::kExact);
  const ReplayResult exact = Replay(rec.inputs, EngineKind::kExact, PlantParams{});
  const ReplayResult thesis = Replay(rec.inputs, EngineKind::kThesis, PlantParams{});
  std::vector<double> d_out;
  double worst_in = 0.0;
  for (std::size_t i = 0; i < exact.passes.size(); ++i) {
    worst_in =
        std::max(worst_in, std::abs(exact.passes[i].values.ph[0] - thesis.passes[i].values.ph[0]));
    d_out.push_back(std::abs(exact.passes[i].values.ph[2] - thesis.passes[i].values.ph[2]));
  }
  std::sort(d_out.begin(), d_out.end());
  const double median = d_out[d_out.size() / 2];
  const double p99 = d_out[d_out.size() * 99 / 100];
  EXPECT_LE(worst_in, kInfluentMax);
  EXPECT_GE(median, kMedianMin);
  EXPECT_LE(median, kMedianMax);
  EXPECT_LE(p99, kP99Max);
}

TEST(Replay, EachFromASourceStepsAsFromASpan) {
  const Recording rec = Record(747, EngineKind::kThesis);
  const std::vector<MixerInputs> first(rec.inputs.begin(), rec.inputs.begin() + 50);
  const ReplayResult whole = Replay(first, EngineKind::kExact, PlantParams{});
  const std::unique_ptr<PlantEngine> engine = MakeEngine(EngineKind::kExact, PlantParams{});
  std::size_t k = 0;
  const ReplaySource next = [&](MixerInputs& in) {
    if (k == first.size()) return false;
    in = first[k++];
    return true;
  };
  std::vector<double> ph_out;
  const EngineStats stats = ReplayEach(next, *engine, [&](std::size_t i, const ReplayPass& p) {
    EXPECT_EQ(i, ph_out.size());
    ph_out.push_back(p.values.ph[2]);
  });
  ASSERT_EQ(ph_out.size(), whole.passes.size());
  for (std::size_t i = 0; i < ph_out.size(); ++i)
    EXPECT_EQ(ph_out[i], whole.passes[i].values.ph[2]);
  EXPECT_EQ(stats.steps, whole.stats.steps);
}

TEST(Replay, EachPassesOnWhatItsSourceThrows) {
  const std::unique_ptr<PlantEngine> engine = MakeEngine(EngineKind::kExact, PlantParams{});
  int given = 0;
  std::size_t seen = 0;
  const ReplaySource next = [&](MixerInputs& in) {
    if (given == 3) throw std::runtime_error("row 4 is bad");
    in = MixerInputs{};
    in.influent.flow_lpm = 2.0;
    in.influent.temperature_k = 298.0;
    ++given;
    return true;
  };
  EXPECT_THROW(ReplayEach(next, *engine, [&](std::size_t, const ReplayPass&) { ++seen; }),
               std::runtime_error);
  EXPECT_EQ(seen, 3u);
}

}  // namespace
}  // namespace pmbc::model
