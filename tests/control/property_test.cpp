// Property tests: random valid scenarios (compositions, flows, temperatures, set points across
// their ranges) run to the end on the exact and ida engines and on the thesis engine with the
// robust equilibrium, with the charge balance held at every sample; the thesis Newton may fail
// on random compositions, but it reports it and never hangs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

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
  o.influent = u < 1.0 / 3   ? model::RegulatorySchedule()
               : u < 2.0 / 3 ? model::StepSchedule()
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

// Runs random scenario k on `engine` (with `options`) and checks, at every sample, that the run's
// pH at each mixer satisfies the charge balance of that mixer's state within `balance_rel_tol`
// of the balance's largest term. The states come from replaying the run's own inputs on a fresh
// engine of the same kind, which must give the run's pH bit for bit. Returns the largest
// relative imbalance seen.
double CheckRandomScenario(int k,
                           model::EngineKind engine,
                           const model::EngineOptions& options,
                           double duration_s,
                           double balance_rel_tol) {
  SCOPED_TRACE("scenario " + std::to_string(k));
  ClosedLoopOptions o = RandomScenario(static_cast<std::uint64_t>(k));
  o.engine = engine;
  o.engine_options = options;
  o.duration_s = duration_s;
  model::Pcg64Random rng(static_cast<std::uint64_t>(k));
  std::vector<model::MixerInputs> inputs;
  std::vector<std::array<double, 3>> ph;
  const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
    inputs.push_back({.influent = r.influent,
                      .base_flow_1_lpm = r.base_flow_1_lpm,
                      .base_flow_2_lpm = r.base_flow_2_lpm});
    ph.push_back(r.ph);
  });
  EXPECT_EQ(static_cast<int>(inputs.size()), s.passes);
  EXPECT_EQ(s.passes, PassCount(o));  // to the end: a failure would have thrown
  const model::ReplayResult rep =
      model::Replay(inputs, engine, o.plant, model::ListingInitialState(), options);
  double worst = 0.0;
  for (std::size_t i = 0; i < rep.passes.size(); ++i) {
    const double g = inputs[i].influent.dg_cal_per_mol;
    for (int m = 0; m < 2; ++m) {
      const model::MixerState& v = rep.passes[i].state.mixers[static_cast<std::size_t>(m)];
      const double p = rep.passes[i].values.ph[static_cast<std::size_t>(m + 1)];
      EXPECT_TRUE(std::isfinite(p));
      EXPECT_EQ(p, ph[i][static_cast<std::size_t>(m + 1)]);  // replay is the closed loop's plant
      const double ka = model::DissociationConstant(g, v.temperature_k);
      const double kw = model::WaterIonProduct(v.temperature_k);
      const double h = std::pow(10.0, -p);
      const double scale = h + v.composition.base + v.composition.strong_acid + kw / h +
                           v.composition.weak_acid + v.composition.salt;
      const double imbalance = std::abs(model::ChargeBalance(v.composition, ka, kw, h)) / scale;
      worst = std::max(worst, imbalance);
      if (!(imbalance <= balance_rel_tol)) {
        ADD_FAILURE() << "pass " << i << ", mixer " << m + 1 << ": |F| / scale = " << imbalance;
        return worst;
      }
    }
  }
  return worst;
}

// |F(h)| within the rounding of its own terms (and of 10^-pH): the exact and the thesis
// engines' robust speciation stops at the rounding error of F [-].
constexpr double kBalanceRelTol = 1e-12;

TEST(Properties, RandomScenariosRunToTheEndOnTheExactEngineWithTheChargeBalanceHeld) {
  for (int k = 0; k < kScenarios; ++k) {
    CheckRandomScenario(k, model::EngineKind::kExact, {}, 300.0, kBalanceRelTol);
  }
}

TEST(Properties, RandomScenariosRunToTheEndOnTheThesisEngineWithTheRobustEquilibrium) {
  model::EngineOptions robust;
  robust.thesis_equilibrium = model::ThesisEquilibrium::kRobust;
  for (int k = 0; k < kScenarios; ++k) {
    CheckRandomScenario(k, model::EngineKind::kThesis, robust, 300.0, kBalanceRelTol);
  }
}

TEST(Properties, RandomScenariosRunToTheEndOnTheIdaEngineWithTheChargeBalanceHeld) {
  // IDA's pH is its corrector's, accepted within the pH's absolute error weight
  // 1 / (rtol / ln 10 + atol_ph): |d pH| <= 1e-5 / ln 10 + 1e-8, so [H+] within
  // 1e-5 + ln(10) 1e-8 = 1.0023e-5 relative, and |F| / scale <= |dh| / h (each term of F
  // changes by at most its size times |dh| / h).
  constexpr double kIdaBalanceRelTol = 1.0023e-5;
  // IDA costs about 12 times the exact engine: half the scenarios, of 150 s each (750 passes).
  double worst = 0.0;
  for (int k = 0; k < kScenarios; k += 2) {
    worst = std::max(worst,
                     CheckRandomScenario(k, model::EngineKind::kIda, {}, 150.0, kIdaBalanceRelTol));
  }
  std::cout << "ida: largest |F| / scale over " << kScenarios / 2 << " random scenarios: " << worst
            << "\n";
}

TEST(Properties, TheThesisNewtonOnRandomScenariosReportsFailuresAndNeverHangs) {
  // The Newton may reach its cap on a random composition: the run then ends with the failure
  // (its point, time and state) after the passes before it; it never hangs, and a pH that is
  // not finite never reaches the records.
  int failed_runs = 0;
  for (int k = 0; k < kScenarios; ++k) {
    SCOPED_TRACE("scenario " + std::to_string(k));
    const ClosedLoopOptions o = RandomScenario(static_cast<std::uint64_t>(k));
    model::Pcg64Random rng(static_cast<std::uint64_t>(k));
    bool nonfinite = false;
    int rows = 0;
    try {
      const ClosedLoopSummary s = RunClosedLoop(o, rng, [&](const PassRecord& r) {
        ++rows;
        for (double p : r.ph) nonfinite = nonfinite || !std::isfinite(p);
      });
      EXPECT_EQ(rows, s.passes);
      EXPECT_EQ(s.passes, PassCount(o));
      EXPECT_EQ(s.engine.not_converged, 0);
    } catch (const ClosedLoopFailure& e) {
      ++failed_runs;
      EXPECT_EQ(rows, e.summary().passes);
      EXPECT_LT(rows, PassCount(o));
      EXPECT_EQ(e.info().sample, rows);
      EXPECT_NEAR(e.info().time_s, 0.2 * (rows + 1), 1e-9);
      EXPECT_EQ(e.info().flag_name, model::kFailNewtonCap) << e.what();
      EXPECT_EQ(e.summary().engine.not_converged, 1);
    }
    EXPECT_FALSE(nonfinite);
  }
  std::cout << "thesis Newton: " << failed_runs << " of " << kScenarios
            << " random scenarios ended at the Newton's cap (reported, not asserted)\n";
}

}  // namespace
}  // namespace pmbc::control
