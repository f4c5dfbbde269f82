// Tests of the titration curve and its process gain. [W89 Fig. 2.3]
#include "model/titration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <vector>

#include "model/equilibrium.hpp"

namespace pmbc::model {
namespace {

// The thesis's base wastewater [SPEC 1.5, regulatory scenario]: weak acid 0.05, strong acid
// 0.0055, salt 0.005 mol/L, dG 5000 cal/mol, at 298 K.
constexpr Composition kThesisWastewater{
    .weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.0};
constexpr double kDg = 5000.0;  // cal/mol
constexpr double kT = 298.0;    // K

TEST(TitrationCurve, PhIncreasesWithBaseForTheThesisWastewater) {
  const std::vector<TitrationPoint> curve =
      TitrationCurve(kThesisWastewater, kDg, kT, {.base_min = 0.0, .base_max = 0.1, .points = 401});
  ASSERT_EQ(curve.size(), 401u);
  EXPECT_EQ(curve.front().base, 0.0);
  EXPECT_DOUBLE_EQ(curve.back().base, 0.1);
  for (std::size_t i = 1; i < curve.size(); ++i) {
    EXPECT_GT(curve[i].base, curve[i - 1].base);
    EXPECT_GT(curve[i].ph, curve[i - 1].ph) << "at base " << curve[i].base << " mol/L";
    EXPECT_GT(curve[i].gain, 0.0);
  }
  // From the wastewater's own pH (~2.4) past the equivalence point (base = alpha + beta
  // = 0.0555 mol/L) to strongly basic.
  EXPECT_LT(curve.front().ph, 3.0);
  EXPECT_GT(curve.back().ph, 12.0);
}

TEST(TitrationCurve, FirstPointIsTheWastewaterAndTheBaseFieldIsIgnored) {
  Composition with_base = kThesisWastewater;
  with_base.base = 0.07;  // ignored: the curve sets eps itself
  const std::vector<TitrationPoint> curve = TitrationCurve(with_base, kDg, kT, {.points = 11});
  constexpr double kSameSolverTol = 1e-12;  // the same solver, another start
  EXPECT_NEAR(curve.front().ph, SolveSpeciation(kThesisWastewater, kDg, kT).ph, kSameSolverTol);
  // Each point is the equilibrium at its base, whatever the warm start.
  constexpr double kPhTol = 1e-9;  // the robust solver's accuracy [SPEC 1.1 brief]
  for (const TitrationPoint& p : curve) {
    Composition c = kThesisWastewater;
    c.base = p.base;
    EXPECT_NEAR(p.ph, SolveSpeciation(c, kDg, kT).ph, kPhTol) << "base " << p.base;
  }
}

TEST(TitrationCurve, GainEqualsFiniteDifferenceOfPhInBase) {
  const std::vector<TitrationPoint> curve =
      TitrationCurve(kThesisWastewater, kDg, kT, {.base_min = 0.0, .base_max = 0.1, .points = 201});
  // Central difference with a step of 1e-8 mol/L: the truncation error (db / w)^2, with w
  // >= 1e-5 mol/L the narrowest feature of the curve (its equivalence point), is <= 1e-6
  // of the gain; the rounding error of the two pHs (~1e-15 / 2e-8 = 5e-8 pH per mol/L) is
  // < 1e-8 of the smallest gain (~7 pH per mol/L).
  constexpr double kDb = 1e-8;          // mol/L
  constexpr double kGainRelTol = 1e-5;  // see above, with a margin of 10
  double worst = 0.0;
  double max_gain = 0.0;
  double base_at_max_gain = 0.0;
  for (const TitrationPoint& p : curve) {
    if (p.base < kDb) continue;  // the difference needs base - db >= 0
    Composition lo = kThesisWastewater;
    Composition hi = kThesisWastewater;
    lo.base = p.base - kDb;
    hi.base = p.base + kDb;
    const double fd =
        (SolveSpeciation(hi, kDg, kT).ph - SolveSpeciation(lo, kDg, kT).ph) / (2.0 * kDb);
    const double rel = std::abs(fd - p.gain) / p.gain;
    EXPECT_LE(rel, kGainRelTol) << "base " << p.base << " pH " << p.ph << " gain " << p.gain
                                << " fd " << fd;
    worst = std::max(worst, rel);
    if (p.gain > max_gain) {
      max_gain = p.gain;
      base_at_max_gain = p.base;
    }
  }
  std::cout << "[TitrationCurve] worst |gain - fd| / gain " << worst << "; max gain " << max_gain
            << " pH per mol/L at base " << base_at_max_gain << " mol/L\n";
  // The steepest point of the grid is the grid point nearest the equivalence point
  // alpha + beta = 0.0555 mol/L.
  constexpr double kGridSpacing = 5e-4;  // mol/L: 0.1 / 200
  EXPECT_NEAR(base_at_max_gain, 0.0555, kGridSpacing);
}

TEST(TitrationCurve, GainOfUnbufferedStrongAcidAtNeutralityIsKnown) {
  // Strong acid with strong base, no weak acid or salt, at the equivalence point:
  // h = sqrt(Kw), dF/dh = 2, so dpH/deps = 1 / (ln 10 * 2 sqrt(Kw)).
  const Composition acid{.strong_acid = 0.01};
  const std::vector<TitrationPoint> curve =
      TitrationCurve(acid, kDg, kT, {.base_min = 0.0, .base_max = 0.02, .points = 3});
  ASSERT_EQ(curve[1].base, 0.01);
  const double sqrt_kw = std::pow(10.0, -curve[1].ph);
  constexpr double kLn10 = 2.302585092994045684;
  const double expected = 1.0 / (kLn10 * 2.0 * sqrt_kw);
  // Unbuffered neutrality is ill-conditioned: F's rounding, u (alpha + eps) ~ 4e-18 mol/L,
  // over dF/dpH = ln(10) 2 sqrt(Kw) ~ 4.6e-7 mol/L moves the pH by up to ~1e-11 and h and
  // the gain by ~2e-11 relative (1.3e-12 observed).
  constexpr double kRelTol = 1e-9;
  EXPECT_NEAR(curve[1].gain / expected, 1.0, kRelTol);
  constexpr double kHalfPkw298 = 0.5 * 13.99616128;  // pKw(298 K) = 13.99616128 by the fit
  constexpr double kPkwDigitsTol = 1e-8;             // the digits of kHalfPkw298
  EXPECT_NEAR(curve[1].ph, kHalfPkw298, kPkwDigitsTol);
}

TEST(TitrationCurve, ThrowsOnBadOptions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW((void)TitrationCurve(kThesisWastewater, kDg, kT, {.points = 2}));
  for (int points : {1, 0, -3}) {
    EXPECT_THROW((void)TitrationCurve(kThesisWastewater, kDg, kT, {.points = points}),
                 std::invalid_argument)
        << "points " << points;
  }
  for (double base_min : {-1e-6, nan, 0.1, 0.2}) {
    EXPECT_THROW(
        (void)TitrationCurve(kThesisWastewater, kDg, kT, {.base_min = base_min, .base_max = 0.1}),
        std::invalid_argument)
        << "base_min " << base_min;
  }
  for (double base_max : {0.0, -0.1, nan, inf}) {
    EXPECT_THROW(
        (void)TitrationCurve(kThesisWastewater, kDg, kT, {.base_min = 0.0, .base_max = base_max}),
        std::invalid_argument)
        << "base_max " << base_max;
  }
}

TEST(TitrationCurve, ThrowsOnBadChemistry) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double t : {0.0, -298.0, nan, inf}) {
    EXPECT_THROW((void)TitrationCurve(kThesisWastewater, kDg, t), std::invalid_argument)
        << "T " << t;
  }
  for (double dg : {nan, inf, -inf}) {
    EXPECT_THROW((void)TitrationCurve(kThesisWastewater, dg, kT), std::invalid_argument)
        << "dG " << dg;
  }
  Composition negative = kThesisWastewater;
  negative.salt = -0.001;
  EXPECT_THROW((void)TitrationCurve(negative, kDg, kT), std::invalid_argument);
}

}  // namespace
}  // namespace pmbc::model
