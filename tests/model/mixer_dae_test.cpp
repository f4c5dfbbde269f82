// The plant's DAE (mixer_dae.hpp): layout, residual at consistent states, the analytic
// Jacobian against central finite differences over pH 1-13 in every formulation, the
// consistent slopes and second derivatives, and the +1 of illegal states.
// [docs/engines.md section 5, IDA Eqs 1-7]
#include "model/mixer_dae.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "model/equilibrium.hpp"
#include "model/exact_mixer.hpp"
#include "model/random.hpp"

namespace pmbc::model {
namespace {

constexpr std::array<IdaFormulation, 3> kFormulations = {
    IdaFormulation::kPhLogRatio, IdaFormulation::kPhChargeBalance, IdaFormulation::kXDelta};

MixerInputs SomeInputs() {
  MixerInputs in;
  in.influent.composition = {.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.0};
  in.influent.dg_cal_per_mol = 5000.0;
  in.influent.temperature_k = 301.0;
  in.influent.flow_lpm = 2.0;
  in.base_flow_1_lpm = 0.66;
  in.base_flow_2_lpm = 0.44;
  return in;
}

// A state whose vessels span pH 1 to 13 (mixer 1 strongly acid, mixer 2 strongly basic,
// the blender near neutral), with each point's algebraic unknowns at their equilibrium.
std::vector<double> ConsistentState(const MixerDae& dae, const PlantState& s) {
  std::vector<double> y(dae.size(), 0.0);
  dae.SetState(s, y);
  for (std::size_t j = dae.first_point(); j < dae.first_point() + dae.points(); ++j) {
    const SpeciationResult r = SolveSpeciation(
        dae.PointComposition(j, y), dae.dg_cal_per_mol(), dae.PointTemperature(j, y));
    dae.SetAlgebraic(j, r, y);
  }
  return y;
}

PlantState WideState() {
  PlantState s;
  s.mixers[0].composition = {.weak_acid = 0.02, .strong_acid = 0.1, .salt = 0.001, .base = 0.0};
  s.mixers[0].temperature_k = 290.0;
  s.mixers[1].composition = {.weak_acid = 0.01, .strong_acid = 0.004, .salt = 0.002, .base = 0.12};
  s.mixers[1].temperature_k = 315.0;
  s.blender.composition = {.weak_acid = 0.03, .strong_acid = 0.004, .salt = 0.0005, .base = 0.0325};
  s.blender.temperature_k = 305.0;
  return s;
}

TEST(MixerDae, LayoutHasFiveDifferentialUnknownsPerVesselAndThePointsAfterThem) {
  const PlantParams p;
  PlantParams pb;
  pb.blender = true;
  EXPECT_EQ(MixerDae(p, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae).size(), 12u);
  EXPECT_EQ(MixerDae(pb, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae).size(), 18u);
  EXPECT_EQ(MixerDae(p, IdaFormulation::kXDelta, IdaAlgebra::kInDae).size(), 14u);
  EXPECT_EQ(MixerDae(pb, IdaFormulation::kXDelta, IdaAlgebra::kInDae).size(), 21u);
  const MixerDae ode(p, IdaFormulation::kPhLogRatio, IdaAlgebra::kAfterwards);
  EXPECT_EQ(ode.size(), 10u);
  EXPECT_EQ(ode.points(), 0u);
  const MixerDae d(pb, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae);
  EXPECT_EQ(d.Index(1, VesselComponent::kBase), 8u);
  EXPECT_FALSE(d.HasAlgebraic(0));  // the influent's pH is outside the DAE
  EXPECT_TRUE(d.HasAlgebraic(3));
  EXPECT_EQ(d.AlgebraicIndex(1), 15u);  // the midpoint's pH follows the 15 differential unknowns
  EXPECT_EQ(d.DiagonalBlocks().size(), 18u);
  std::vector<double> id(d.size());
  d.DifferentialId(id);
  EXPECT_EQ(std::count(id.begin(), id.end(), 1.0), 15);
  PlantParams no_volume;
  no_volume.mixer_volume_l = 0.0;
  EXPECT_THROW(MixerDae(no_volume, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae),
               std::invalid_argument);
}

TEST(MixerDae, ResidualVanishesAtTheEquilibriumWithTheBalancesSlopes) {
  // Consistent (y, y'): y_a from the robust speciation, y'_d from the balances. The pH rows
  // vanish to the speciation's tolerance: |r| <= 1e-12 in ln units (log ratio) and
  // 1e-13 mol/L (charge balance and x-delta, terms of 0.1 mol/L).
  for (bool blender : {false, true}) {
    PlantParams p;
    p.blender = blender;
    for (IdaFormulation f : kFormulations) {
      MixerDae dae(p, f, IdaAlgebra::kInDae);
      dae.SetInputs(SomeInputs());
      const std::vector<double> y = ConsistentState(dae, WideState());
      std::vector<double> yp(dae.size(), 0.0), r(dae.size(), 1.0);
      dae.DifferentialSlopes(y, yp);
      ASSERT_EQ(dae.Residual(0.0, y, yp, r), 0);
      for (std::size_t i = 0; i < dae.size(); ++i) {
        const double tol = i < dae.differential_size() ? 0.0 : 1e-12;
        EXPECT_LE(std::abs(r[i]), tol) << ToString(f) << " row " << i << " blender " << blender;
      }
      // The reported pH is the speciation's. x-delta forms [H+] = alpha + x + delta, which
      // cancels digits in base: its pH is good to 4 u (alpha + |x| + |delta|) / (H ln 10).
      for (std::size_t j = dae.first_point(); j < dae.first_point() + dae.points(); ++j) {
        const SpeciationResult sp = SolveSpeciation(
            dae.PointComposition(j, y), dae.dg_cal_per_mol(), dae.PointTemperature(j, y));
        double tol = 1e-10;
        if (f == IdaFormulation::kXDelta) {
          const double terms =
              dae.PointComposition(j, y).strong_acid + std::abs(sp.x) + std::abs(sp.delta);
          tol +=
              4.0 * std::numeric_limits<double>::epsilon() * terms / (sp.hydrogen * std::log(10.0));
        }
        EXPECT_NEAR(dae.Ph(j, y), sp.ph, tol) << ToString(f) << " point " << j;
      }
    }
  }
}

TEST(MixerDae, BalanceRowsAreTheExactMixersRatesAndSources) {
  // y'_d = f(y_d) against a forward Euler step of the exact solution over 1e-7 s: agreement
  // to the step's second-order term, 1e-7 * k^2 ~ 1e-6 relative.
  PlantParams p;
  p.blender = true;
  MixerDae dae(p, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae);
  const MixerInputs in = SomeInputs();
  dae.SetInputs(in);
  const PlantState s = WideState();
  std::vector<double> y(dae.size(), 7.0), yp(dae.size(), 0.0);
  dae.SetState(s, y);
  dae.DifferentialSlopes(y, yp);
  PlantParams tiny = p;
  tiny.dt_s = 1e-7;
  PlantState after = s;
  ExactMixerStep(after, in, tiny);
  std::vector<double> y1(dae.size(), 7.0);
  dae.SetState(after, y1);
  for (std::size_t i = 0; i < dae.differential_size(); ++i) {
    const double fd = (y1[i] - y[i]) / tiny.dt_s;
    EXPECT_NEAR(yp[i], fd, 1e-6 * std::max(std::abs(fd), 1e-3)) << "component " << i;
  }
}

// Central differences of the residual, step 1e-7 relative (pH: 1e-7 absolute).
std::vector<double> FiniteDifferenceJacobian(const MixerDae& dae,
                                             double cj,
                                             const std::vector<double>& y,
                                             const std::vector<double>& yp) {
  const std::size_t n = dae.size();
  std::vector<double> jac(n * n, 0.0), rp(n), rm(n);
  for (std::size_t k = 0; k < n; ++k) {
    double h = 1e-7 * std::max(std::abs(y[k]), k < dae.differential_size() ? 1e-3 : 1.0);
    if (dae.formulation() == IdaFormulation::kXDelta && k >= dae.differential_size()) {
      // x and delta: a quarter of the point's [H+], so that H = alpha + x + delta stays > 0;
      // f1 and f2 are quadratic in (x, delta), so the central difference is exact there.
      const std::size_t point =
          dae.first_point() + (k - dae.differential_size()) / dae.unknowns_per_point();
      h = 0.25 * std::pow(10.0, -dae.Ph(point, y));
    }
    std::vector<double> a = y, b = y, ap = yp, bp = yp;
    a[k] += h;
    b[k] -= h;
    ap[k] += cj * h;  // dF/dy + cj dF/dy': move y' with y as the BDF corrector does
    bp[k] -= cj * h;
    EXPECT_EQ(dae.Residual(0.0, a, ap, rp), 0);
    EXPECT_EQ(dae.Residual(0.0, b, bp, rm), 0);
    for (std::size_t i = 0; i < n; ++i) jac[i + k * n] = (rp[i] - rm[i]) / (2.0 * h);
  }
  return jac;
}

TEST(MixerDae, AnalyticJacobianMatchesFiniteDifferencesFromPh1To13InEveryFormulation) {
  // Central differences are accurate to about 1e-9 of an entry's scale (truncation h^2 plus
  // rounding u/h); the tolerance is 1e-6 of the larger of the entry and its row's largest
  // entry, well below any sign or factor error.
  constexpr double kRelTol = 1e-6;
  Pcg64Random rng(11);
  for (bool blender : {false, true}) {
    PlantParams p;
    p.blender = blender;
    for (IdaFormulation f : kFormulations) {
      MixerDae dae(p, f, IdaAlgebra::kInDae);
      for (int trial = 0; trial < 8; ++trial) {
        MixerInputs in = SomeInputs();
        in.influent.dg_cal_per_mol = 4000.0 + 4000.0 * rng.Uniform();
        in.influent.temperature_k = 280.0 + 45.0 * rng.Uniform();
        dae.SetInputs(in);
        PlantState s = WideState();
        // Random compositions, base from none to twice the acids: pH ~1.5 to ~13. For
        // x-delta only up to 0.8 of the strong acid (pH < 3): above it [H+] = alpha + x +
        // delta cancels digits so that no difference step both keeps H > 0 and resolves it.
        const double base_max = f == IdaFormulation::kXDelta ? 0.0 : 2.0;
        for (MixerState* m : {&s.mixers[0], &s.mixers[1], &s.blender}) {
          m->composition = {.weak_acid = 0.06 * rng.Uniform(),
                            .strong_acid = 0.03 * rng.Uniform(),
                            .salt = 0.005 * rng.Uniform(),
                            .base = 0.0};
          m->composition.base = f == IdaFormulation::kXDelta
                                    ? 0.8 * rng.Uniform() * m->composition.strong_acid
                                    : base_max * rng.Uniform() *
                                          (m->composition.weak_acid + m->composition.strong_acid);
          m->temperature_k = 280.0 + 45.0 * rng.Uniform();
        }
        const std::vector<double> y = ConsistentState(dae, s);
        std::vector<double> yp(dae.size(), 0.0);
        dae.DifferentialSlopes(y, yp);
        for (double cj : {0.0, 7.5, 3.0e4}) {
          const std::size_t n = dae.size();
          std::vector<double> jac(n * n, -1.0);
          ASSERT_EQ(dae.Jacobian(cj, y, jac), 0);
          const std::vector<double> fd = FiniteDifferenceJacobian(dae, cj, y, yp);
          for (std::size_t i = 0; i < n; ++i) {
            double row_scale = 0.0;
            for (std::size_t k = 0; k < n; ++k)
              row_scale = std::max(row_scale, std::abs(fd[i + k * n]));
            for (std::size_t k = 0; k < n; ++k) {
              const double a = jac[i + k * n], b = fd[i + k * n];
              EXPECT_NEAR(a, b, kRelTol * std::max(row_scale, std::abs(b)))
                  << ToString(f) << " blender " << blender << " trial " << trial << " cj " << cj
                  << " entry (" << i << ", " << k << ")";
            }
          }
        }
      }
    }
  }
}

TEST(MixerDae, AlgebraicSlopesAreTheTimeDerivativeOfTheEquilibriumPh) {
  // p'(0) of each vessel point against the one-sided second-order difference
  // (-3 p(0) + 4 p(h) - p(2h)) / (2h) of the speciation's pH along the exact trajectory,
  // h = 1e-5 s: truncation ~h^2 p'''; rounding ~1e-15 / h; tolerance 1e-6 of the slope + 1e-8.
  PlantParams p;
  p.blender = true;
  for (IdaFormulation f : {IdaFormulation::kPhLogRatio, IdaFormulation::kPhChargeBalance}) {
    MixerDae dae(p, f, IdaAlgebra::kInDae);
    const MixerInputs in = SomeInputs();
    dae.SetInputs(in);
    const PlantState s = WideState();
    std::vector<double> y = ConsistentState(dae, s);
    std::vector<double> yp(dae.size(), 0.0);
    dae.DifferentialSlopes(y, yp);
    ASSERT_EQ(dae.AlgebraicSlopes(y, yp), 0);
    PlantParams step = p;
    step.dt_s = 1e-5;
    PlantState s1 = s;
    ExactMixerStep(s1, in, step);
    PlantState s2 = s1;
    ExactMixerStep(s2, in, step);
    std::vector<double> y1(dae.size(), 0.0), y2(dae.size(), 0.0);
    dae.SetState(s1, y1);
    dae.SetState(s2, y2);
    for (std::size_t j = dae.first_point(); j < dae.first_point() + dae.points(); ++j) {
      auto ph = [&](const std::vector<double>& v) {
        return SolveSpeciation(
                   dae.PointComposition(j, v), dae.dg_cal_per_mol(), dae.PointTemperature(j, v))
            .ph;
      };
      const double fd = (-3.0 * ph(y) + 4.0 * ph(y1) - ph(y2)) / (2.0 * step.dt_s);
      const double slope = yp[dae.AlgebraicIndex(j)];
      EXPECT_NEAR(slope, fd, 1e-6 * std::abs(fd) + 1e-8) << ToString(f) << " point " << j;
    }
  }
}

TEST(MixerDae, SecondDerivativesOfTheBalancesAreExact) {
  // y''_d = (Q - K) y'_d for the linear balances: the difference of y'_d at (y + e y') and y,
  // divided by e, is the same up to rounding.
  PlantParams p;
  p.blender = true;
  MixerDae dae(p, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae);
  dae.SetInputs(SomeInputs());
  const std::vector<double> y = ConsistentState(dae, WideState());
  std::vector<double> yp(dae.size(), 0.0), ypp(dae.size(), 0.0);
  dae.DifferentialSlopes(y, yp);
  ASSERT_EQ(dae.AlgebraicSlopes(y, yp), 0);
  ASSERT_EQ(dae.SecondDerivatives(y, yp, ypp, 2e-5), 0);
  const double e = 1e-3;
  std::vector<double> ys = y, yps(dae.size(), 0.0);
  for (std::size_t i = 0; i < dae.differential_size(); ++i) ys[i] = y[i] + e * yp[i];
  dae.DifferentialSlopes(ys, yps);
  for (std::size_t i = 0; i < dae.differential_size(); ++i) {
    const double fd = (yps[i] - yp[i]) / e;
    EXPECT_NEAR(ypp[i], fd, 1e-9 * std::max(std::abs(fd), 1e-6)) << "component " << i;
  }
  for (std::size_t i = dae.differential_size(); i < dae.size(); ++i) {
    EXPECT_TRUE(std::isfinite(ypp[i])) << i;
  }
}

TEST(MixerDae, SecondDerivativesOfTheAlgebraicUnknownsAreTheSlopeOfTheirSlopes) {
  // y''_a (a forward difference of y'_a over dt_fd = 2e-5 s, the engine's 1e-4 of the sample)
  // against the one-sided second-order difference (-3 y'_a(0) + 4 y'_a(h) - y'_a(2h)) / (2h)
  // of y'_a (AlgebraicSlopes, checked above) at consistent states along the exact trajectory,
  // h = 1e-4 s: its truncation ~h^2 y'''' ~ 1e-7 of y'' (tau ~ 0.4 s), rounding ~1e-9. The
  // forward difference is first order, ~dt_fd y''' / 2: measured 1.4e-5 to 8.6e-5 of y'' in
  // the pH forms, 1e-6 at most in x-delta. The bound, 3e-4 of each |y''| (+1e-12 for a
  // y'' that is 0), breaks for a wrong formula.
  constexpr double kRelTol = 3e-4;
  constexpr double kAbsTol = 1e-12;
  constexpr double kDtFd = 2e-5;
  constexpr double kH = 1e-4;
  PlantParams p;
  p.blender = true;
  for (IdaFormulation f : kFormulations) {
    MixerDae dae(p, f, IdaAlgebra::kInDae);
    const MixerInputs in = SomeInputs();
    dae.SetInputs(in);
    PlantParams step = p;
    step.dt_s = kH;
    std::array<PlantState, 3> s{WideState(), {}, {}};
    for (std::size_t k = 1; k < 3; ++k) {
      s[k] = s[k - 1];
      ExactMixerStep(s[k], in, step);
    }
    std::array<std::vector<double>, 3> yp;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::vector<double> y = ConsistentState(dae, s[k]);
      yp[k].assign(dae.size(), 0.0);
      dae.DifferentialSlopes(y, yp[k]);
      ASSERT_EQ(dae.AlgebraicSlopes(y, yp[k]), 0) << ToString(f);
    }
    const std::vector<double> y0 = ConsistentState(dae, s[0]);
    std::vector<double> ypp(dae.size(), 0.0);
    ASSERT_EQ(dae.SecondDerivatives(y0, yp[0], ypp, kDtFd), 0) << ToString(f);
    double worst = 0.0;
    for (std::size_t i = dae.differential_size(); i < dae.size(); ++i) {
      const double fd = (-3.0 * yp[0][i] + 4.0 * yp[1][i] - yp[2][i]) / (2.0 * kH);
      if (fd != 0.0) worst = std::max(worst, std::abs(ypp[i] - fd) / std::abs(fd));
      EXPECT_NEAR(ypp[i], fd, kRelTol * std::abs(fd) + kAbsTol)
          << ToString(f) << " component " << i;
    }
    std::cout << ToString(f) << ": max |y''_a - fd| / |fd| = " << worst << "\n";
  }
}

TEST(MixerDae, IllegalStatesAreRecoverableErrorsNotNan) {
  const PlantParams p;
  for (IdaFormulation f : kFormulations) {
    MixerDae dae(p, f, IdaAlgebra::kInDae);
    dae.SetInputs(SomeInputs());
    const std::vector<double> good = ConsistentState(dae, ListingInitialState());
    std::vector<double> yp(dae.size(), 0.0), r(dae.size()), jac(dae.size() * dae.size());
    ASSERT_EQ(dae.Residual(0.0, good, yp, r), 0);
    std::vector<double> bad = good;
    bad[dae.AlgebraicIndex(2)] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(dae.Residual(0.0, bad, yp, r), 1) << ToString(f);
    EXPECT_EQ(dae.Jacobian(1.0, bad, jac), 1) << ToString(f);
    bad = good;
    bad[dae.Index(1, VesselComponent::kTemperature)] = -1.0;
    EXPECT_EQ(dae.Residual(0.0, bad, yp, r), 1) << ToString(f);
    if (f == IdaFormulation::kXDelta) {
      // [H+] = alpha + x + delta <= 0: the false roots of f1, f2 are illegal.
      bad = good;
      bad[dae.AlgebraicIndex(1) + 1] = -1.0;
      EXPECT_EQ(dae.Residual(0.0, bad, yp, r), 1);
    } else {
      // A pH whose [H+] underflows is illegal.
      bad = good;
      bad[dae.AlgebraicIndex(1)] = 400.0;
      EXPECT_EQ(dae.Residual(0.0, bad, yp, r), 1) << ToString(f);
    }
  }
}

TEST(MixerDae, LogRatioResidualHasTheChargeBalancesSignAndRoot) {
  // ln(P/N) and P - N share their sign at every pH, so they share the one root.
  const PlantParams p;
  MixerDae lr(p, IdaFormulation::kPhLogRatio, IdaAlgebra::kInDae);
  MixerDae cb(p, IdaFormulation::kPhChargeBalance, IdaAlgebra::kInDae);
  lr.SetInputs(SomeInputs());
  cb.SetInputs(SomeInputs());
  std::vector<double> y(lr.size(), 0.0), yp(lr.size(), 0.0), r1(lr.size()), r2(lr.size());
  lr.SetState(WideState(), y);
  for (double ph = 0.5; ph < 14.0; ph += 0.25) {
    for (std::size_t j = 1; j <= lr.points(); ++j) y[lr.AlgebraicIndex(j)] = ph;
    ASSERT_EQ(lr.Residual(0.0, y, yp, r1), 0);
    ASSERT_EQ(cb.Residual(0.0, y, yp, r2), 0);
    for (std::size_t j = 1; j <= lr.points(); ++j) {
      const std::size_t a = lr.AlgebraicIndex(j);
      EXPECT_EQ(std::signbit(r1[a]), std::signbit(r2[a])) << "pH " << ph << " point " << j;
    }
  }
}

}  // namespace
}  // namespace pmbc::model
