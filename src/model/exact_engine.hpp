// The `exact` engine: the mixers advanced by the exact exponential solution of their
// balances for inputs held constant over the sample (exact_mixer.hpp), and the
// equilibrium at each point by the robust speciation (equilibrium.hpp). The accuracy
// reference of the other engines: between samples its only error is rounding.
// [SPEC 1.2; docs/engines.md]
#pragma once

#include <array>
#include <limits>
#include <string>

#include "model/equilibrium.hpp"
#include "model/mixer.hpp"
#include "model/plant_engine.hpp"

namespace pmbc::model {

class ExactEngine final : public PlantEngine {
 public:
  //! Throws std::invalid_argument on a non-positive volume or sample period.
  explicit ExactEngine(const PlantParams& params,
                       const PlantState& initial = ListingInitialState());

  const PlantState& state() const override { return state_; }
  const EngineStats& stats() const override { return stats_; }
  std::string name() const override { return "exact"; }

 private:
  //! Advances the mixers (and blender) exactly over dt with `in` held constant, then
  //! solves the equilibrium at the influent, midpoint, effluent (and blender) with this
  //! pass's dG and each point's temperature, warm-started from the previous pass's pH.
  //! Fails when a state is not finite, or a speciation refuses its input or reaches its cap.
  PointValues Advance(const MixerInputs& in) override;
  double Solve(const Composition& c,
               double dg,
               double temperature_k,
               std::size_t point,
               const std::array<double, 4>& ph_so_far);

  PlantParams params_;
  PlantState state_;
  //! Each point's (and the blender's) pH of the previous pass; NaN = none yet [pH].
  std::array<double, 4> ph_guess_;
  EngineStats stats_;
};

}  // namespace pmbc::model
