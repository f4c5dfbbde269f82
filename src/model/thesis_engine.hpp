// The `thesis` engine: PMBC.BAS's DataGen, i.e. explicit Euler for the mixer balances
// at dt = 0.2 s and the thesis's 2x2 Newton at the three points after each step.
// Kept faithful as the baseline that the other engines are compared against.
// Option: the robust speciation (equilibrium.hpp) in place of the Newton, with the same Euler.
#pragma once

#include <array>
#include <string>

#include "model/equilibrium_thesis.hpp"
#include "model/mixer.hpp"
#include "model/plant_engine.hpp"

namespace pmbc::model {

class ThesisEngine final : public PlantEngine {
 public:
  //! `euler_substeps` n >= 1: the mixers take n explicit Euler steps of dt / n per sample
  //! (1, the default, is the listing's DataGen bit for bit). `equilibrium`: the thesis Newton
  //! (the default, with `newton`'s cap) or the robust speciation. Throws
  //! std::invalid_argument when n < 1 or the Newton's cap < 1.
  explicit ThesisEngine(const PlantParams& params,
                        const PlantState& initial = ListingInitialState(),
                        int euler_substeps = 1,
                        ThesisEquilibrium equilibrium = ThesisEquilibrium::kNewton,
                        const ThesisNewtonOptions& newton = {});

  const PlantState& state() const override { return state_; }
  const EngineStats& stats() const override { return stats_; }
  std::string name() const override { return "thesis"; }
  int euler_substeps() const { return euler_substeps_; }
  ThesisEquilibrium equilibrium() const { return equilibrium_; }

 private:
  //! One pass of DataGen: influent point, then mixer 1, then mixer 2 (which uses mixer 1's
  //! values already updated in this pass), each followed by its equilibrium solve. With
  //! substeps, the n Euler steps come first and the equilibrium is solved once, at the end.
  //! Fails (kFailZeroFlow) when AF + BF1 = 0, which DataGen divides by; kFailNonFiniteState
  //! when the Euler step leaves a state that is not finite (it is unstable for dt > 2 tau);
  //! kFailNewtonCap when a Newton solve reaches its cap; the robust solver's refusal or cap.
  PointValues Advance(const MixerInputs& in) override;
  //! The pH of `point` (0 influent, 1 midpoint, 2 effluent, 3 blender) by the chosen solver.
  double Solve(const Composition& c,
               double dg,
               double temperature_k,
               std::size_t point,
               const std::array<double, 4>& ph_so_far);
  //! The thesis Newton's result `r` at `point` counted in the stats, and its pH; fails
  //! (kFailNewtonCap) when it did not converge. Solve's and Advance's three-point path.
  double NewtonPh(const ThesisSpeciationResult& r,
                  const Composition& c,
                  double dg,
                  double temperature_k,
                  std::size_t point,
                  const std::array<double, 4>& ph_so_far);

  PlantParams params_;
  PlantParams substep_params_;  //!< params_ with dt_s / euler_substeps_
  int euler_substeps_ = 1;
  ThesisEquilibrium equilibrium_ = ThesisEquilibrium::kNewton;
  ThesisNewtonOptions newton_options_;
  PlantState state_;
  //! x, delta of each point (and the blender) from the previous pass (x = .1D-4, del = 0D0
  //! at start).
  std::array<ThesisNewtonState, 4> newton_{};
  //! kRobust: each point's pH of the previous pass; NaN = none yet [pH].
  std::array<double, 4> ph_guess_;
  EngineStats stats_;
};

}  // namespace pmbc::model
