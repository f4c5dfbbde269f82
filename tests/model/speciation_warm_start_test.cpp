// SolveSpeciation from a warm start, as the exact engine calls it every pass: a Newton
// step that rounds to the current pH ends the solve (it used to bisect away from it).
#include <gtest/gtest.h>

#include <cmath>

#include "model/equilibrium.hpp"

namespace pmbc::model {
namespace {

TEST(SolveSpeciation, WarmStartNearTheRootConvergesInAFewNewtonSteps) {
  // Quadratic convergence from 0.01 pH away: 1e-2 -> 1e-4 -> 1e-8 -> 1e-16, plus the step
  // that confirms it. Before the fix the influent case below took 42 iterations.
  constexpr int kMaxIterationsFromNearby = 6;
  constexpr double kPhOffset = 0.01;  // [pH]
  const Composition influent{.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.0};
  for (double base = 0.0; base <= 0.08; base += 0.005) {
    Composition c = influent;
    c.base = base;
    const SpeciationResult cold = SolveSpeciation(c, 5000.0, 298.0);
    ASSERT_EQ(cold.status, SpeciationStatus::kConverged);
    for (double offset : {-kPhOffset, kPhOffset, 0.0}) {
      SpeciationOptions o;
      o.ph_guess = cold.ph + offset;
      const SpeciationResult warm = SolveSpeciation(c, 5000.0, 298.0, o);
      EXPECT_EQ(warm.status, SpeciationStatus::kConverged);
      EXPECT_LE(warm.iterations, kMaxIterationsFromNearby) << "base " << base << " pH " << cold.ph;
      // Near the equivalence point the pH is conditioned to about 1e-12 by the rounding
      // of the charge balance (its terms, 0.05 mol/L, cancel to 1e-8): [docs/engines.md]
      EXPECT_NEAR(warm.ph, cold.ph, 1e-11) << "base " << base;
    }
  }
}

}  // namespace
}  // namespace pmbc::model
