// The `thesis` engine: PMBC.BAS's DataGen, i.e. explicit Euler for the mixer balances
// at dt = 0.2 s and the thesis's 2x2 Newton at the three points after each step.
// Kept faithful as the baseline that the other engines are compared against.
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
  //! (1, the default, is the listing's DataGen bit for bit). Throws std::invalid_argument
  //! when n < 1.
  explicit ThesisEngine(const PlantParams& params,
                        const PlantState& initial = ListingInitialState(),
                        int euler_substeps = 1);

  //! One pass of DataGen: influent point, then mixer 1, then mixer 2 (which uses mixer 1's
  //! values already updated in this pass), each followed by its Newton solve. With
  //! substeps, the n Euler steps come first and the Newton solves once, at the end.
  PointValues Step(const MixerInputs& in) override;

  const PlantState& state() const override { return state_; }
  const EngineStats& stats() const override { return stats_; }
  std::string name() const override { return "thesis"; }
  int euler_substeps() const { return euler_substeps_; }

 private:
  void Count(const ThesisSpeciationResult& r);

  PlantParams params_;
  PlantParams substep_params_;  //!< params_ with dt_s / euler_substeps_
  int euler_substeps_ = 1;
  PlantState state_;
  //! x, delta of each point (and the blender) from the previous pass (x = .1D-4, del = 0D0
  //! at start).
  std::array<ThesisNewtonState, 4> newton_{};
  EngineStats stats_;
};

}  // namespace pmbc::model
