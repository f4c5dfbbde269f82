// Property tests: random valid scenarios (compositions, flows, temperatures, set points across
// their ranges) run to the end; on the exact engine the charge balance holds at every sample;
// the thesis Newton may fail on random compositions, but it reports it and never hangs.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "control/closed_loop.hpp"
#include "model/equilibrium.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::control {
namespace {

// A uniform number in [lo, hi) from the stream.
double Between(model::Pcg64Random& r, double lo, double hi) { return lo + (hi - lo) * r.Uniform(); }

model::InfluentLevel RandomLevel(model::Pcg64Random& r) {
  return {.weak_acid = Between(r, 0.005, 0.1),
          .strong_acid = Between(r, 0.0, 0.02),
          .salt = Between(r, 0.0, 0.01),
          .dg_cal_per_mol = Between(r, 4000.0, 8000.0)};
}

ClosedLoopOptions RandomScenario(std::uint64_t seed) {
  model::Pcg64Random r(seed, 99);
  ClosedLoopOptions o;
  const double u = r.Uniform();
  o.influent = u < 1.0 / 3 ? model::RegulatorySchedule() : u < 2.0 / 3 ? model::StepSchedule()
                                                                       : model::RampSchedule();
  for (auto& level : o.influent.levels) level = RandomLevel(r);
  o.influent.step_times_s = {100.0, 200.0};
  o.influent.ramp_start_s = 10.0;
  o.influent.ramp_end_s = 250.0;
  o.influent.flow_lpm = Between(r, 1.0, 3.0);
  o.influent.temperature_k = Between(r, 280.0, 320.0);
  o.controller.setpoint_ph = Between(r, 5.0, 9.0);
  o.controller.split.fixed = Between(r, 0.6, 0.85);
  o.duration_s = 300.0;
  return o;
}

constexpr int kScenarios = 24;

TEST(Properties, RandomScenariosRunToTheEndOnTheExactEngineWithTheChargeBalanceHeld) {
  for (int k = 0; k < kScenarios; ++k) {
    SCOPED_TRACE("scenario " + std::to_string(k));
    ClosedLoopOptions o = RandomScenario(static_cast<std::uint64_t>(k));
    o.engine = model::EngineKind::kExact;
    model::Pcg64Random rng(static_cast<std::uint64_t>(k));
    std::vector<model::MixerInputs> inputs;
    std::vector<std::array<double, 3>> ph;
    const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
      inputs.push_back({.influent = r.influent,
                        .base_flow_1_lpm = r.base_flow_1_lpm,
                        .base_flow_2_lpm = r.base_flow_2_lpm});
      ph.push_back(r.ph);
    });
    ASSERT_EQ(static_cast<int>(inputs.size()), s.passes);
    // The same inputs replayed give the same states; check the equilibrium of each vessel.
    const model::ReplayResult rep = model::Replay(inputs, model::EngineKind::kExact, o.plant);
    for (std::size_t i = 0; i < rep.passes.size(); ++i) {
      const double g = inputs[i].influent.dg_cal_per_mol;
      for (int m = 0; m < 2; ++m) {
        const model::MixerState& v = rep.passes[i].state.mixers[static_cast<std::size_t>(m)];
        const double p = rep.passes[i].values.ph[static_cast<std::size_t>(m + 1)];
        ASSERT_TRUE(std::isfinite(p));
        ASSERT_EQ(p, ph[i][static_cast<std::size_t>(m + 1)]);  // replay is the closed loop's plant
        const double ka = model::DissociationConstant(g, v.temperature_k);
        const double kw = model::WaterIonProduct(v.temperature_k);
        const double h = std::pow(10.0, -p);
        // |F(h)| within the rounding of its own terms (and of 10^-pH) [mol/L].
        const double scale = h + v.composition.base + v.composition.strong_acid + kw / h +
                             v.composition.weak_acid + v.composition.salt;
        constexpr double kBalanceRelTol = 1e-12;
        ASSERT_LE(std::abs(model::ChargeBalance(v.composition, ka, kw, h)), kBalanceRelTol * scale)
            << "pass " << i << ", mixer " << m + 1;
      }
    }
  }
}

TEST(Properties, TheThesisNewtonOnRandomScenariosReportsFailuresAndNeverHangs) {
  int runs_with_failures = 0;
  for (int k = 0; k < kScenarios; ++k) {
    SCOPED_TRACE("scenario " + std::to_string(k));
    const ClosedLoopOptions o = RandomScenario(static_cast<std::uint64_t>(k));
    model::Pcg64Random rng(static_cast<std::uint64_t>(k));
    bool nonfinite = false;
    int rows = 0;
    const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
      ++rows;
      for (double p : r.ph) nonfinite = nonfinite || !std::isfinite(p);
    });
    EXPECT_EQ(rows, s.passes);  // it ends
    // A non-finite pH only where the Newton said it did not converge.
    if (nonfinite) {
      EXPECT_GT(s.engine.not_converged, 0);
    }
    if (s.engine.not_converged > 0) ++runs_with_failures;
  }
  std::cout << "thesis Newton: " << runs_with_failures << " of " << kScenarios
            << " random scenarios had solves that hit the cap (reported, not asserted)\n";
}

}  // namespace
}  // namespace pmbc::control
